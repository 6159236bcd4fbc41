# SPDX-License-Identifier: Apache-2.0
"""The estimator's compiled helpers against their definitions written out in Python: the arm
write-back (angles clamped to the strokes, a rate into a stop zeroed) and the state check
(property-based over the boundaries)."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

from tipover_monitor.model import kalman as KF

STROKES = np.array([[-0.6, 1.1], [-2.6, -0.5]])
angle = st.floats(-4.0, 4.0, allow_nan=False)
rate = st.floats(-3.0, 3.0, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(angle, rate, angle, rate)
def test_write_arm_clamps_to_the_strokes(q4, qd4, q5, qd5):
    js = np.array([[q4, qd4, 0.0], [q5, qd5, 0.0]])
    x = np.zeros(18)
    x[3:5] = STROKES.mean(axis=1)                           # the model's arm inside the strokes
    KF.write_arm(js, x, STROKES)
    for j, (q, qd) in enumerate(((q4, qd4), (q5, qd5))):
        assert (x[3 + j], x[8 + j]) == _clamped(q, qd, *STROKES[j])
    assert not np.any(np.delete(x, [3, 4, 8, 9]))          # nothing else written


def _clamped(q, qd, lo, hi):
    """write_arm's clamp to the stroke, written out: the angle within [lo, hi], a rate that
    goes on beyond the stop zeroed."""
    into_stop = (q < lo and qd < 0.0) or (q > hi and qd > 0.0)
    return min(max(q, lo), hi), 0.0 if into_stop else qd


@settings(max_examples=300, deadline=None)
@given(st.sampled_from([0, 1]), st.booleans(), st.booleans(), st.floats(-0.01, 0.01),
       st.one_of(st.just(0.0), st.floats(1e-4, 0.05)), rate, rate)
def test_write_arm_leaves_a_joint_in_its_stop_to_the_model(j, upper, model_in_stop, off, depth,
                                                         qd, qd_model):
    """A joint the tracker holds at or beyond a stop (``off`` <= 0: at or beyond its edge)
    while the model's joint is in that stop, its edge included (``depth`` 0), keeps the model's
    angle and rate (its stop spring carries the pressures); a model joint short of the stop, or
    a tracker inside the stroke, is written as before (clamped to the stroke)."""
    lo, hi = STROKES[j]
    sign, edge = (1.0, hi) if upper else (-1.0, lo)
    q_trk = edge - sign * off
    x = np.zeros(18)
    x[3:5] = STROKES.mean(axis=1)
    x[3 + j] = edge + sign * (depth if model_in_stop else -(depth + 1e-4))
    x[8 + j] = qd_model
    before = x.copy()
    js = np.zeros((2, 3))
    js[j] = (q_trk, qd, 0.0)
    js[1 - j] = (float(np.mean(STROKES[1 - j])), 0.0, 0.0)
    KF.write_arm(js, x, STROKES)
    at_stop = q_trk >= hi if upper else q_trk <= lo
    if model_in_stop and at_stop:
        assert (x[3 + j], x[8 + j]) == (before[3 + j], before[8 + j])
    else:
        assert (x[3 + j], x[8 + j]) == _clamped(q_trk, qd, lo, hi)
    assert (x[4 - j], x[9 - j]) == (js[1 - j, 0], 0.0)          # the other joint as tracked


@pytest.mark.parametrize('upper', [False, True])
def test_write_arm_does_not_pin_a_joint_to_the_edge_of_its_stop(upper):
    """A tracker beyond a stop whose model joint is short of it clamps the joint to the edge;
    at the next samples the joint, now at the edge, is the model's: it goes into the stop under
    what pushes it there. (With a strict "beyond the edge" the clamp put it exactly on the edge
    and every later sample clamped it there again, the stop spring relaxed under the relief
    pressure: seen on campaign trial standard 00034, a perfect twin, after the stick's stop
    impact.)"""
    lo, hi = STROKES[1]
    sign, edge = (1.0, hi) if upper else (-1.0, lo)
    js = np.array([[float(np.mean(STROKES[0])), 0.0, 0.0], [edge + sign * 0.01, 0.0, 0.0]])
    x = np.zeros(18)
    x[3:5] = STROKES.mean(axis=1)
    x[4] = edge - sign * 0.002                              # the model's stick short of the stop
    KF.write_arm(js, x, STROKES)
    assert x[4] == edge and x[9] == 0.0                     # clamped to the edge
    x[4], x[9] = edge, sign * 0.05                          # exactly on the edge, moving in
    KF.write_arm(js, x, STROKES)
    assert (x[4], x[9]) == (edge, sign * 0.05)


finite = st.floats(-10.0, 10.0, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(st.lists(finite, min_size=18, max_size=18), st.sampled_from([None, 'nan', 'inf']),
       st.integers(0, 17))
def test_state_problem_matches_its_definition(xs, bad, where):
    x = np.array(xs)
    Pc = np.eye(9)
    if bad == 'nan':
        Pc[where % 9, where % 9] = math.nan
    elif bad == 'inf':
        x[where] = math.inf
    got = KF.state_problem(x, Pc, 2.0, 0.6, 1.5)
    if bad is not None:
        want = 1
    elif max(abs(x[5]), abs(x[6]), abs(x[7])) > 2.0:
        want = 2
    elif abs(x[2]) > 0.6 or not 0.0 < x[1] < 1.5:
        want = 3
    else:
        want = 0
    assert got == want



@pytest.fixture(scope='module')
def machine():
    from tipover_monitor.model import load_machine

    return load_machine(payload=5000.0)


STROKES_215B = np.array([[-0.3, 0.94], [-2.6, -0.6]])   # inside the 215B's cylinder strokes


@settings(max_examples=200, deadline=None)
@given(st.floats(0.0, 0.9), st.floats(-2.4, -1.0), st.floats(-0.02, 0.02),
       st.lists(st.floats(-0.5, 0.5), min_size=5, max_size=5),
       st.floats(-0.8, 0.8), st.floats(-0.8, 0.8))
def test_write_arm_conserving_keeps_the_base_momentum(machine, q4, q5, q3, qd, qd4, qd5):
    """The arm is written as ``write_arm`` writes it, only the base rates change besides, and
    the base rows of M qd (M from eq. 5's trace formulation, ``dynamics_reference``, at the
    written pose) are what they were with the model's arm rates."""
    from tipover_monitor.model.dynamics_reference import mass_matrix

    x = np.zeros(18)
    x[0:5] = (0.01, 0.97, q3, q4, q5)
    x[5:10] = qd
    x[10:18] = np.arange(8) + 1.0
    js = np.array([[q4 + 0.001, qd4, 0.0], [q5 - 0.001, qd5, 0.0]])
    want = x.copy()
    KF.write_arm(js, want, STROKES_215B)
    got = x.copy()
    KF.write_arm_conserving(js, got, STROKES_215B, machine.P)
    assert np.array_equal(got[[0, 1, 2, 3, 4, 8, 9]], want[[0, 1, 2, 3, 4, 8, 9]])
    assert np.array_equal(got[10:], x[10:])
    M = mass_matrix(got[0:5], machine.params)
    p_model = (M @ np.r_[x[5:8], x[8:10]])[:3]       # the model's arm rates, at the new pose
    p_got = (M @ got[5:10])[:3]
    assert np.allclose(p_got, p_model, rtol=1e-9, atol=1e-9 * np.abs(M).max())
    if np.abs(want[8:10] - x[8:10]).max() > 1e-6:    # (below, the change is lost in 0.5)
        assert not np.array_equal(got[5:8], x[5:8])   # the base took the difference
