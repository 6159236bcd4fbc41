# SPDX-License-Identifier: Apache-2.0
"""The rest re-lock: a model left balanced on one edge while the machine stands still on both
is settled anew (``monitor/rest_relock.py``); a base that turns, rings or carries a moving arm
is left to the filter, and nothing non-finite ever comes out."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

from tipover_monitor.model.ground import FN_F, FN_R, N_GA, ground_forces, load_margin
from tipover_monitor.monitor.estimator import StateEstimator
from tipover_monitor.monitor.estimator_config import EstimatorConfig
from tipover_monitor.monitor.rest_relock import REST_ANGLE, REST_WINDOW, RestWatch
from tipover_monitor.monitor.samples import HydraulicSample, ImuSample, JointSample

G = 9.81
CFG = EstimatorConfig(streams=('joints', 'imu', 'hydraulics'), imu_position=(0.0, 0.0))
FAR_OUT = (0.3128, -1.06)     # the pick-and-place end pose: 5000 kg held far out, margin ~0.08


def _noise(k: int) -> float:
    """A deterministic sensor noise of ~1e-3 m/s^2 (a sensor at rest is never exactly
    constant; a window of identical readings is a frozen sensor, which never re-locks)."""
    return 1e-3 * math.sin(1.7 * k) * math.cos(0.37 * k)


def _watch(n: float, rate=0.0, fx=-0.1, fz=G, arm=(0.0, 0.0), on_edge=True, dt=0.005,
           noise=True):
    w = RestWatch()
    got = []
    for k in range(int(round(n / dt))):
        r = rate(k * dt) if callable(rate) else rate
        e = _noise(k) if noise else 0.0
        got.append(w.observe(k * dt, r, fx + e, fz - e, arm, on_edge))
    return w, got


def test_a_still_base_on_an_edge_is_reported_after_one_window():
    _, got = _watch(REST_WINDOW + 0.05)
    first = next(i for i, g in enumerate(got) if g is not None)
    assert first * 0.005 == pytest.approx(REST_WINDOW, abs=0.02)
    assert got[first] == pytest.approx((-0.1, G), abs=2e-4)


def test_a_frozen_imu_is_not_rest():
    """Identical readings, sample after sample, are a frozen or latched sensor: a machine that
    may be tipping must not be settled on its word."""
    _, got = _watch(3.0, noise=False)
    assert all(g is None for g in got)


@pytest.mark.parametrize('kw', [
    {'on_edge': False},                                   # the model bears on both edges
    {'rate': 4.0 * REST_ANGLE / REST_WINDOW},             # the base turns (tipping on, or down)
    {'rate': lambda t: 0.02 * math.sin(2 * math.pi * 1.5 * t)},  # rocking, zero mean rate
    {'arm': (0.05, 0.0)},                                 # the boom moves
    {'rate': math.nan},
])
def test_no_report_while_the_base_turns_rings_or_the_arm_moves(kw):
    _, got = _watch(3.0, **kw)
    assert all(g is None for g in got)


def test_a_ringing_skid_is_not_rest():
    """An accelerometer mean that moves between the window's halves (a skid oscillation after
    a landing) would bias the slope: no report until it has died out."""
    w = RestWatch()
    out = []
    for k in range(600):
        t = k * 0.005
        a = 0.2 * math.exp(-t / 0.3) * math.sin(2 * math.pi * 0.8 * t)
        out.append((t, w.observe(t, 0.0, -0.1 + a + _noise(k), G, (0.0, 0.0), True)))
    got = [(t, g) for t, g in out if g is not None]
    assert got and got[0][0] > 1.0
    assert all(abs(g[0] + 0.1) < 0.01 for _, g in got)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.floats(allow_nan=True, allow_infinity=True, width=32),
                          st.floats(-50, 50), st.floats(-50, 50), st.booleans()),
                min_size=1, max_size=300))
def test_any_input_gives_none_or_a_finite_mean_of_what_it_saw(rows):
    w = RestWatch()
    seen: list[tuple[float, float]] = []
    for k, (rate, fx, fz, edge) in enumerate(rows):
        g = w.observe(k * 0.005, rate, fx, fz, (0.0, 0.0), edge)
        seen = seen + [(fx, fz)] if edge and math.isfinite(rate) else []
        if g is not None:
            assert all(map(math.isfinite, g))
            assert min(f[0] for f in seen) - 1e-9 <= g[0] <= max(f[0] for f in seen) + 1e-9
            assert len(seen) * 0.005 >= 0.98 * REST_WINDOW
            seen = []


# --- the estimator ------------------------------------------------------------------------
@pytest.fixture(scope='module')
def machine():
    from tipover_monitor.model import load_machine

    return load_machine(payload=5000.0)


def _stuck_estimator(machine, truth):
    """An estimator at rest on ``truth``, then put on the front edge (rear 10 mm up, pitched
    4 mrad more). Where CI's pick-and-place once left it (4.5 mm, 2 mrad) the model now falls
    back by itself within 0.4 s: the estimator keeps the base's momentum when it writes the
    arm tracker's rates (``kalman.write_arm_conserving``)."""
    est = StateEstimator(machine, 5000.0, CFG)
    for k in range(20):
        for s in _samples(truth, k * 0.01):
            est.add(s, k * 0.01 + 0.001)
    est.x[1] += 10e-3
    est.x[2] -= 4e-3
    est.s[0] += 10e-3
    est.s[1] -= 4e-3
    est.s[7] -= 3.4e-3
    from tipover_monitor.model import base_observer as BO

    BO.set_slope(est.P, est.slope)
    return est


def _samples(x, t, rate=0.0, frozen=False):
    tilt = float(x[2])
    e = 0.0 if frozen else _noise(int(round(t * 100)))
    return [JointSample(t, (float(x[3]), float(x[4])), (0.0, 0.0)),
            ImuSample(t, (0.0, rate, 0.0), (G * math.sin(tilt) + e, 0.0, G * math.cos(tilt) - e),
                      (0.0, math.sin(-tilt / 2), 0.0, math.cos(-tilt / 2))),
            HydraulicSample(t, tuple(float(v) for v in x[14:18]))]  # type: ignore[arg-type]


def _margin(est):
    fn = np.empty(N_GA)
    x = est.x
    ground_forces(x[0:5], x[5:10], x[10], x[11], est.P, fn)
    return load_margin(fn[FN_R], fn[FN_F])


def test_a_model_left_on_an_edge_of_a_still_machine_is_settled_again(machine):
    from tipover_monitor.model.equilibrium import rest_state

    truth = rest_state(machine, *FAR_OUT)
    est = _stuck_estimator(machine, truth)
    t0 = 0.2
    margins = []
    for k in range(300):                      # 3 s of a machine standing still
        t = t0 + k * 0.01
        for s in _samples(truth, t):
            est.add(s, t + 0.001)
        margins.append((t, _margin(est)))
    m_true = 0.0
    fn = np.empty(N_GA)
    ground_forces(truth[0:5], truth[5:10], truth[10], truth[11], machine.P, fn)
    m_true = load_margin(fn[FN_R], fn[FN_F])
    stuck = [t for t, m in margins if m < 0.01]
    print(f'true margin {m_true:.3f}; estimate on the edge for {len(stuck) * 0.01:.2f} s, '
          f'then {margins[-1][1]:.3f}; re-locks {est.rest.n_relocks}')
    assert m_true > 0.05 and margins[0][1] < 0.01          # it starts stuck
    assert est.rest.n_relocks >= 1
    assert max(stuck) < t0 + REST_WINDOW + 0.3
    assert margins[-1][1] == pytest.approx(m_true, abs=0.02)
    assert abs(est.slope) < 5e-4


def test_a_frozen_imu_never_settles_a_model_on_an_edge(machine):
    from tipover_monitor.model.equilibrium import rest_state

    truth = rest_state(machine, *FAR_OUT)
    est = _stuck_estimator(machine, truth)
    for k in range(150):
        t = 0.2 + k * 0.01
        for s in _samples(truth, t, frozen=True):
            est.add(s, t + 0.001)
    assert est.rest.n_relocks == 0


def test_a_turning_base_is_left_to_the_filter(machine):
    """The same stuck model while the gyro reads the base turning (a machine tipping on over
    its edge turns): no re-lock."""
    from tipover_monitor.model.equilibrium import rest_state

    truth = rest_state(machine, *FAR_OUT)
    est = _stuck_estimator(machine, truth)
    for k in range(150):
        t = 0.2 + k * 0.01
        for s in _samples(truth, t, rate=-0.02):
            est.add(s, t + 0.001)
    assert est.rest.n_relocks == 0
