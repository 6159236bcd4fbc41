# SPDX-License-Identifier: Apache-2.0
"""The ROS-free closed loop: deterministic, reproduces the demo's live DDS numbers, and the
new limits in it (upright, no lift, motion kept where nothing is near lifting, no rocking
above the no-limiter run's)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tipover_monitor.campaign.trial import true_margin
from tipover_monitor.harness.loop import ClosedLoop, LoopTiming, run_closed_loop
from tipover_monitor.harness.sources import perfect_samples
from tipover_monitor.monitor.codes import STALE
from tipover_monitor.monitor.limit_search import LimitSearchConfig

from .scenario_set import SCENARIOS

ABRUPT = str(SCENARIOS / 'boom_up_abrupt_stop.yaml')


def test_runs_are_deterministic():
    a = run_closed_loop(ABRUPT, limiter=True)
    b = run_closed_loop(ABRUPT, limiter=True)
    assert np.array_equal(a.lift_rear, b.lift_rear) and np.array_equal(a.u_applied, b.u_applied)
    assert np.array_equal(a.limits, b.limits) and np.array_equal(a.risk_level, b.risk_level)


def test_the_sample_source_is_replaceable():
    """A source without odometry: the predictor (streams joints, odom, hydraulics) goes STALE
    and the limiter falls back to its fail-safe cap."""
    def no_odom(x, t):
        return [s for s in perfect_samples(x, t) if type(s).__name__ != 'OdomSample']

    r = ClosedLoop(ABRUPT, limiter=True, samples=no_odom,
                   timing=LoopTiming(lead_in=0.5, tail=0.0)).run()
    assert set(r.risk_level[r.risk_t > 0.5]) == {STALE}
    assert np.abs(r.u_applied).max() <= 0.2 + 1e-9


def test_operator_abrupt_stop_is_shaped_and_nothing_lifts():
    """Full-speed boom up with 6200 kg released in 50 ms: without the limiter the rear edge
    lifts ~0.55 s after the release; with it nothing lifts and half the motion or more is kept
    (the boom up itself is capped at half speed: a full-speed one would have no safe stop), and
    the release is shaped (soft stop) unless the stop from the capped speed keeps the true
    margin above the safe one. (``test_search`` holds the soft stop from full speed.)"""
    free = run_closed_loop(ABRUPT, limiter=False)
    lim = run_closed_loop(ABRUPT, limiter=True)
    assert free.max_rear_lift > 0.002
    assert free.first_lift() > 1.1 + 0.4                      # after the release at 1.1 s
    assert lim.upright and lim.max_rear_lift <= 0.0
    # 0.57 measured since the limits do not loosen after a prediction of WARNING or worse
    # (limits.relax_until; 0.66 before, 0.81 while the payload estimate took ~3 s to become
    # valid and the model held the 3000 kg prior, a lighter machine, and let through more)
    assert lim.motion_delivered() >= 0.5
    shaped = np.abs(lim.u_applied[:, 0]) > np.abs(lim.u_operator[:, 0]) + 1e-6
    # shaped until 2026-12-17 (true min margin 0.13); since the estimator holds the arm at rest
    # by its cylinders (monitor/arm_hold.py) the stop from half speed is judged admissible and
    # passes as the operator gives it: true min margin 0.09, nothing lifts
    margin = true_margin(lim.fn_rear, lim.fn_front)
    assert shaped.any() or margin.min() >= LimitSearchConfig().safe_margin


@pytest.mark.slow
def test_reproduces_the_demo_over_dds():
    """Live DDS demo: pick-and-place lifts the rear edge ~30 mm, warned ~2.8 s ahead; the
    aggressive run overturns without the limiter, warned ~1.5 s ahead."""
    p = run_closed_loop('pick_and_place')
    assert 0.025 <= p.max_rear_lift <= 0.036 and p.upright
    assert 2.5 <= p.warning_lead() <= 3.1
    a = run_closed_loop('aggressive')
    assert not a.upright
    assert 1.2 <= a.warning_lead() <= 1.8


@pytest.mark.slow
@pytest.mark.parametrize('scenario, calmer', [
    ('aggressive', True), ('pick_and_place', False),
    (str(SCENARIOS / 'fast_extension.yaml'), True),
    (str(SCENARIOS / 'slow_creep.yaml'), False),
    (str(SCENARIOS / 'full_speed_reversal.yaml'), True),
    (str(SCENARIOS / 'boom_up_stick_out.yaml'), True)])
def test_limiter_keeps_the_machine_upright_without_lift_or_rocking(scenario, calmer):
    """Each lifts an edge unlimited; limited, none lifts more than 5 mm (none lifts at all
    here) and the base rocks less after the intervention than unlimited, except on the slow
    creep and pick-and-place, where the limiter's stop-and-go near the static limit rocks it
    more (12 vs 9 kN, 15 vs 14 kN, docs/limits.md)."""
    free = run_closed_loop(scenario, limiter=False)
    lim = run_closed_loop(scenario, limiter=True)
    assert free.max_rear_lift > 0.02
    assert lim.upright and lim.max_rear_lift <= 0.0 and lim.max_front_lift <= 0.0
    t_cut = lim.first_intervention()
    assert math.isfinite(t_cut)
    if calmer:
        assert lim.fn_oscillation(t_cut) <= free.fn_oscillation(t_cut)


@pytest.mark.slow
def test_motion_that_restores_stability_is_hardly_cut():
    """Bringing a 3000 kg load in (true min margin 0.26): 95 % kept; only its start is held
    at the restore floor for ~0.5 s (from rest, jumping to half speed and braking would not
    keep the margin in the heavier ensemble model)."""
    r = run_closed_loop(str(SCENARIOS / 'retract_safe.yaml'), limiter=True)
    assert r.upright and r.motion_delivered() >= 0.94
