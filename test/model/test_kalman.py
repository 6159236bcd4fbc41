# SPDX-License-Identifier: Apache-2.0
"""The estimator's compiled helpers against their definitions written out in Python: the arm
write-back (angles clamped to the strokes, a rate into a stop zeroed) and the state check
(property-based over the boundaries)."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np

from tipover_monitor.model import kalman as KF

STROKES = np.array([[-0.6, 1.1], [-2.6, -0.5]])
angle = st.floats(-4.0, 4.0, allow_nan=False)
rate = st.floats(-3.0, 3.0, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(angle, rate, angle, rate)
def test_write_arm_clamps_to_the_strokes(q4, qd4, q5, qd5):
    js = np.array([[q4, qd4, 0.0], [q5, qd5, 0.0]])
    x = np.zeros(18)
    KF.write_arm(js, x, STROKES)
    for j, (q, qd) in enumerate(((q4, qd4), (q5, qd5))):
        lo, hi = STROKES[j]
        want_q = min(max(q, lo), hi)
        into_stop = (q < lo and qd < 0.0) or (q > hi and qd > 0.0)   # beyond, moving on
        want_qd = 0.0 if into_stop else qd
        assert x[3 + j] == want_q
        assert x[8 + j] == want_qd
    assert not np.any(np.delete(x, [3, 4, 8, 9]))          # nothing else written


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
