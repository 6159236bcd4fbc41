# SPDX-License-Identifier: Apache-2.0
"""A joint at rest held by its cylinder's lock or its end stop (``monitor/arm_hold.py``): the
held state balances the gravity torque (checked against the model's own pressure-to-torque
map and stop spring), only joints at rest are held, and an estimator fed a machine standing
with its boom at relief in its stop, read a few mrad short of it, keeps its margin where the
truth is (without the hold the modelled skid runs away)."""

from __future__ import annotations

import dataclasses
import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

from tipover_monitor.model import packing as K
from tipover_monitor.model.equilibrium import rest_state, stroke_position
from tipover_monitor.model.estimation import joint_torques_from_pressures
from tipover_monitor.model.ground import FN_F, FN_R, N_GA, ground_forces, load_margin
from tipover_monitor.model.hydraulics import cylinder_length
from tipover_monitor.monitor import arm_hold as AH
from tipover_monitor.monitor.estimator import StateEstimator
from tipover_monitor.monitor.estimator_config import EstimatorConfig
from tipover_monitor.monitor.gate import stroke_limits
from tipover_monitor.monitor.samples import HydraulicSample, ImuSample, JointSample

G = 9.81
CFG = EstimatorConfig(streams=('joints', 'imu', 'hydraulics'), imu_position=(0.0, 0.0))


@pytest.fixture(scope='module')
def machine():
    from tipover_monitor.model import load_machine

    return load_machine(payload=3000.0)


@pytest.fixture(scope='module')
def strokes(machine):
    return np.array(stroke_limits(machine), dtype=float)


def _state(machine, q4, q5, pressures):
    x = np.zeros(18)
    x[3], x[4] = q4, q5
    x[14:18] = pressures
    return x


def _js(q4, q5, qd4=0.0, qd5=0.0):
    return np.array([[q4, qd4, 0.0], [q5, qd5, 0.0]])


@settings(max_examples=60, deadline=None)
@given(f4=st.floats(0.02, 0.98), f5=st.floats(0.02, 0.98),
       p=st.lists(st.floats(0.0, 3.5e7), min_size=4, max_size=4),
       lock=st.sampled_from([(0,), (1,), (0, 1)]))
def test_a_locked_joint_holds_its_gravity_torque(machine, strokes, f4, f5, p, lock):
    """LOCK: whatever the chambers read, the pressures written balance G (eq. 7) at the pose,
    by the model's own pressure-to-torque map (where the loaded chamber alone would go below
    zero the other takes the rest); nothing negative; a joint not locked keeps what was
    read; the angles, inside the strokes, are not moved."""
    q4 = strokes[0, 0] + f4 * (strokes[0, 1] - strokes[0, 0])
    q5 = strokes[1, 0] + f5 * (strokes[1, 1] - strokes[1, 0])
    x = np.zeros(18)
    x[3], x[4] = q4, q5
    x[14:18] = p
    before = x.copy()
    AH.hold(machine.P, x, [(j, AH.LOCK) for j in lock], strokes)
    tau = joint_torques_from_pressures(machine, x[0:5], np.zeros(5), x[14:18])
    grav = machine.gravity(x[0:5])[3:5]
    assert np.all(x[14:18] >= 0.0)
    for j in range(2):
        chambers = [14 + 2 * j, 15 + 2 * j]
        if j in lock:
            assert tau[j] == pytest.approx(grav[j], rel=1e-9, abs=1e-3)
        else:
            assert all(x[i] == before[i] for i in chambers)
    assert x[3] == q4 and x[4] == q5


def test_a_joint_held_in_its_stop_is_deflected_to_carry_the_excess(machine, strokes):
    """STOP_HI on the boom at relief: the joint is put beyond the stop's edge by as much as
    the stop spring must give to balance the pressures against gravity."""
    hi = strokes[0, 1]
    x = _state(machine, hi - 0.003, -2.0, [2.4e7, 3e5, 5e6, 2e6])
    AH.hold(machine.P, x, [(0, AH.STOP_HI)], strokes)
    y, stroke = stroke_position(machine, 3, float(x[3]))
    assert y > stroke                                  # in the stop
    off = K.CYL_BOOM
    f_p = x[14] * machine.P[off + K.AH] - x[15] * machine.P[off + K.AR]
    dl = cylinder_length(float(x[3]), machine.P, off)[1]
    f_stop = -machine.P[off + K.KSTOP] * (y - stroke)
    tau = (f_p + f_stop) * dl
    grav = machine.gravity(x[0:5])[3]
    assert tau == pytest.approx(grav, rel=1e-6)
    assert list(x[14:18]) == [2.4e7, 3e5, 5e6, 2e6]  # the open valve's pressures are kept


def test_which_joints_are_held(machine, strokes):
    hi = strokes[0, 1]
    x = _state(machine, hi - 0.002, -2.0, [2.4e7, 3e5, 5e6, 2e6])
    hold = dict(hold_rate=0.02, stop_zone=0.006)
    # both valves closed, at rest: both locked
    assert AH.held_joints(machine.P, x, _js(hi - 0.002, -2.0), strokes, **hold) == [
        (0, AH.LOCK), (1, AH.LOCK)]
    # moving: not held, and a held joint is let go beyond RELEASE x the rate only
    assert AH.held_joints(machine.P, x, _js(hi - 0.002, -2.0, 0.04, 0.1), strokes, **hold) == []
    assert AH.held_joints(machine.P, x, _js(hi - 0.002, -2.0, 0.04, 0.1), strokes, **hold,
                          was_held=[True, True]) == [(0, AH.LOCK)]
    # the boom valve open: held in its stop while its pressures push it there ...
    x[12] = 0.3
    assert AH.held_joints(machine.P, x, _js(hi - 0.002, -2.0), strokes, **hold) == [
        (0, AH.STOP_HI), (1, AH.LOCK)]
    # ... not when they pull it out (a start away from the stop), nor beyond the zone
    pulled = x.copy()
    pulled[14], pulled[15] = 3e5, 2.0e7
    assert AH.held_joints(machine.P, pulled, _js(hi - 0.002, -2.0), strokes, **hold) == [
        (1, AH.LOCK)]
    assert AH.held_joints(machine.P, x, _js(hi - 0.01, -2.0), strokes, **hold) == [(1, AH.LOCK)]
    assert AH.held_joints(machine.P, x, _js(hi - 0.002, -2.0), strokes, hold_rate=0.0,
                          stop_zone=0.006) == []


# --- the estimator: a machine standing with its boom at relief in its stop -----------------
def _margin(est):
    fn = np.empty(N_GA)
    x = est.x
    ground_forces(x[0:5], x[5:10], x[10], x[11], est.P, fn)
    return load_margin(fn[FN_R], fn[FN_F])


def _known_payload(est, mass):
    """The estimate valid at ``mass`` (the machine worked before it came to rest: at this
    pose, with the boom's cylinder in its stop, only the stick's torque informs the payload,
    and with the 3 s forgetting its sums settle at a sixth of what outweighs the prior)."""
    w = 11.0 * est.payload.prior_weight
    est.payload.sxx, est.payload.sxy = w, w * mass
    assert est.payload.valid and est.payload.estimate == pytest.approx(mass)
    est.payload.known = True


def _feed(est, t, q, tilt, p, e=0.0):
    """One sample of each stream at ``t``, received 1 ms later: the arm angles ``q``, an IMU
    at rest on ``tilt`` (``e`` added to its x axis), the chamber pressures ``p``."""
    est.add(JointSample(t, q, None), t + 0.001)
    est.add(ImuSample(t, (0.0, 0.0, 0.0), (G * math.sin(tilt) + e, 0.0, G * math.cos(tilt)),
                      (0.0, math.sin(-tilt / 2), 0.0, math.cos(-tilt / 2))), t + 0.001)
    est.add(HydraulicSample(t, tuple(p)), t + 0.001)  # type: ignore[arg-type]


def _run(machine, strokes, cfg, seconds=3.0):
    """Samples of a still machine, its boom 1 mrad into the model's stop, read 3 mrad short
    of the stop's edge (a residual offset of the angle sensor), its head chamber at 24 MPa
    (the stop carries what gravity does not), valves closed; the IMU reads gravity; the
    payload estimate valid."""
    hi = strokes[0, 1]
    truth = rest_state(machine, hi - 0.0005, -2.2)
    fn = np.empty(N_GA)
    ground_forces(truth[0:5], truth[5:10], truth[10], truth[11], machine.P, fn)
    m_true = load_margin(fn[FN_R], fn[FN_F])
    tilt = float(truth[2])
    p = [2.4e7, float(truth[15]), float(truth[16]), float(truth[17])]
    est = StateEstimator(machine, 3000.0, cfg)
    _known_payload(est, 3000.0)
    margins = []
    for k in range(int(seconds * 100)):
        _feed(est, k * 0.01, (hi - 0.003, float(truth[4])), tilt, p, 1e-3 * math.sin(1.7 * k))
        if est.x is not None:
            margins.append(_margin(est))
    return m_true, np.array(margins), est


def test_a_boom_at_relief_in_its_stop_keeps_the_margin(machine, strokes):
    """After the start (0.2 s: the tracker's first samples) the held estimate stays within
    0.02 of the true margin; read as the pressures say, the model's boom is driven at the
    stop it does not touch and the margin falls ~0.1 below the truth for a second (the
    campaign's plants, with their softer friction and noisy sensors, ran the skid away)."""
    m_true, margins, est = _run(machine, strokes, CFG)
    _, bare, est0 = _run(machine, strokes, dataclasses.replace(CFG, hold_rate=0.0))
    err, err0 = np.abs(margins[20:] - m_true).max(), np.abs(bare[20:] - m_true).max()
    print(f'true margin {m_true:.3f}; after 0.2 s, with the hold max error {err:.3f} (held '
          f'samples {est.hold.n_samples}); without {err0:.3f}')
    assert err < 0.02 and est.n_skid_resets == 0 and est.n_lost == 0
    assert est.hold.n_samples > 0 and est0.hold.n_samples == 0
    assert err0 > 0.05                                  # the defect it fixes


def test_the_hold_waits_for_the_payload_estimate():
    """At the start the model carries the prior's payload (3000 kg for a true 5000 here): a
    lock balancing that model's gravity put up to 12 kN on the wrong edge in the estimation
    report. The hold starts once the estimate is valid, not before."""
    from tipover_monitor.model import load_machine

    truth_m, model = load_machine(payload=5000.0), load_machine(payload=3000.0)
    truth = rest_state(truth_m, 0.9, -2.4)
    tilt = float(truth[2])
    est = StateEstimator(model, 3000.0, CFG)
    first_valid = first_held = math.inf
    for k in range(200):
        t = k * 0.01
        _feed(est, t, (float(truth[3]), float(truth[4])), tilt, [float(v) for v in truth[14:18]])
        if est.payload.valid and first_valid == math.inf:
            first_valid = t
        if est.hold.n_samples and first_held == math.inf:
            first_held = t
    print(f'payload valid at {first_valid:.2f} s ({est.payload.estimate:.0f} kg), first held '
          f'sample at {first_held:.2f} s')
    assert 0.1 < first_valid < 1.5 and first_valid <= first_held < first_valid + 0.1
    assert est.payload.estimate == pytest.approx(5000.0, rel=0.05)


def test_a_valid_payload_estimate_stays_known_where_the_data_say_little(machine, strokes):
    """``PayloadEstimator.known`` latches: valid at the seed's start pose within a second, then
    10 s at a pose whose boom cylinder sits in its stop (only the stick's torque informs the
    payload): the forgetting takes ``valid`` back, ``known`` and the estimate stand."""
    from tipover_monitor.model.estimation import PayloadEstimator

    est = PayloadEstimator(machine, prior=3000.0)

    def feed(x, seconds):
        tau = joint_torques_from_pressures(machine, x[0:5], x[5:10], x[14:18])
        for _ in range(int(seconds * 50)):
            est.update(x[0:5], x[5:10], np.zeros(5), tau, 0.02)

    feed(rest_state(machine, 0.9, -2.4), 1.0)
    assert est.valid and est.known
    first = est.estimate
    feed(rest_state(machine, strokes[0, 1] - 0.0005, -2.2), 10.0)
    print(f'estimate {first:.0f} -> {est.estimate:.0f} kg, info {est.sxx:.0f} '
          f'(valid above {10 * est.prior_weight:.0f})')
    assert not est.valid and est.known
    assert est.estimate == pytest.approx(3000.0, rel=0.03)


def test_a_new_state_is_held_without_the_landing_wait(machine, strokes):
    """A state lost while the model was off an edge, then initialized anew (statically on its
    springs): the hold starts at once, not after ``SETTLED`` (the wait for a landing's bounce:
    after a loss it had let the relief pressures of an arm resting in its stops throw each new
    state off its edges within 0.5 s, 8 losses in a row in standard 00592)."""
    hi = strokes[0, 1]
    truth = rest_state(machine, hi - 0.0005, -2.2)
    tilt = float(truth[2])
    p = (2.4e7, float(truth[15]), float(truth[16]), float(truth[17]))
    est = StateEstimator(machine, 3000.0, CFG)
    _known_payload(est, 3000.0)
    held_at, n0 = [], 0
    for k in range(200):
        t = k * 0.01
        if k == 100:                  # the model was on an edge when the state was lost
            est.hold._bearing_since = math.inf
            est._lose('test')
            n0 = est.hold.n_samples
        _feed(est, t, (hi - 0.003, float(truth[4])), tilt, p)
        if k >= 100 and est.hold.n_samples > n0:
            held_at.append(t)
    print(f'state lost at 1.00 s; held again from {held_at[0] if held_at else math.nan:.2f} s')
    assert est.n_lost == 1 and held_at and held_at[0] < 1.0 + AH.SETTLED / 2
