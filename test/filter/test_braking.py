# SPDX-License-Identifier: Apache-2.0
"""The braking profile: the command table every limit-search rollout assumes is what the
limiter produces when it steps at its command rate (the same profile by construction)."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

from tipover_monitor.monitor import braking as BR
from tipover_monitor.monitor.codes import SOFT_START_ALL
from tipover_monitor.monitor.limiter import CommandLimiter, LimiterConfig
from tipover_monitor.monitor.limits import Limits

command = st.floats(-1.0, 1.0).map(lambda v: 0.0 if abs(v) < 1e-3 else v)


def table_at(ut: np.ndarray, uv: np.ndarray, t: float) -> np.ndarray:
    return np.array([np.interp(t, ut, uv[:, a]) for a in (0, 1)])


@settings(max_examples=200, deadline=None)
@given(st.tuples(command, command), st.tuples(st.floats(0.0, 1.0), st.floats(0.0, 1.0)),
       st.floats(0.02, 0.3), st.sampled_from([0.5, 1.0, 2.0, 4.0, 8.0]), st.booleans())
def test_candidate_table_is_the_limiter_stepping_the_profile(u0, frac, hold, rate, soft):
    """The limiter with the candidate as its limit until ``hold``, then a limit of zero,
    stepping every 1 ms from u0, follows the table (after its first step): its cuts, its
    braking, and (``soft``) the soft start of its rises in every direction."""
    u0 = np.array(u0)
    cand = np.clip(2.0 * np.array(frac) - 1.0, -1, 1)       # any direction: reversals too
    ut, uv = np.zeros(BR.N_PTS), np.zeros((BR.N_PTS, 2))
    rise = BR.RISE_RATE if soft else math.inf
    t_rest = BR.candidate_table(u0, cand, hold, rate, ut, uv, rise)
    assert np.all(np.diff(ut) > 0)
    lim = CommandLimiter(LimiterConfig(cut_rate=1.0))
    dt = 1e-3
    applied = u0.copy()
    lim.applied = list(u0)
    lim.t_last = 0.0
    worst = 0.0
    raw = tuple(np.where(cand != 0, np.sign(cand), np.sign(u0)))   # the operator pushes on
    for k in range(1, int((t_rest + 0.2) / dt)):
        t = k * dt
        c = cand if t <= hold else np.zeros(2)
        box = Limits([min(0.0, c[0]), min(0.0, c[1])], [max(0.0, c[0]), max(0.0, c[1])],
                     brake_rate=rate, soft_start=SOFT_START_ALL if soft else 0,
                     rise_rate=BR.RISE_RATE)
        lim.on_limits(box, None, t)
        applied = np.array(lim.apply((float(raw[0]), float(raw[1])), t)[0])
        worst = max(worst, float(np.abs(applied - table_at(ut, uv, t)).max()))
    assert worst <= (rate + (rise if soft else 0.0)) * dt + 1e-9   # a step's lag at the turn
    assert np.all(applied == 0.0)                           # at rest by t_rest


@given(st.floats(-1, 1), st.floats(-1, 1), st.floats(0.0, 0.5))
def test_brake_step_rises_at_once_and_falls_at_the_rate(applied, target, step):
    out = BR.brake_step(applied, target, step)
    if BR.rises(applied, target):
        assert out == target
    else:
        assert abs(out - applied) <= step + 1e-12
        assert min(applied, target) - 1e-12 <= out <= max(applied, target) + 1e-12


def test_stop_table_reaches_rest_at_the_rate():
    ut, uv = np.zeros(BR.N_PTS), np.zeros((BR.N_PTS, 2))
    t_rest = BR.stop_table(np.array([-0.5, 0.8]), 2.0, ut, uv)
    assert t_rest == pytest.approx(0.4)
    assert table_at(ut, uv, 0.25) == pytest.approx([0.0, 0.3])
    assert table_at(ut, uv, 0.4) == pytest.approx([0.0, 0.0])


def test_candidate_above_the_command_is_taken_at_once_then_braked():
    ut, uv = np.zeros(BR.N_PTS), np.zeros((BR.N_PTS, 2))
    t_rest = BR.candidate_table(np.array([0.2, 0.0]), np.array([0.6, 0.0]), 0.1, 2.0, ut, uv)
    assert t_rest == pytest.approx(0.4)
    assert table_at(ut, uv, 0.0)[0] == pytest.approx(0.6)
    assert table_at(ut, uv, 0.1)[0] == pytest.approx(0.6)
    assert table_at(ut, uv, 0.25)[0] == pytest.approx(0.3)
    # soft: the rise from 0.2 for the hold, then braked from where it got
    t_rest = BR.candidate_table(np.array([0.2, 0.0]), np.array([0.6, 0.0]), 0.1, 2.0, ut, uv,
                                BR.RISE_RATE)
    top = 0.2 + 0.1 * BR.RISE_RATE
    assert table_at(ut, uv, 0.1)[0] == pytest.approx(top)
    assert t_rest == pytest.approx(0.1 + top / 2.0)

@given(st.floats(-1, 1), st.floats(-1, 1), st.floats(0.0, 0.5))
def test_soft_start_limits_only_the_rise_beyond_what_was_applied(applied, out, rise):
    got = BR.soft_start(applied, out, rise)
    base = applied if applied * out > 0.0 else 0.0
    if abs(out) <= abs(base):
        assert got == out                       # a fall (or no change) is left alone
    else:
        assert abs(got - base) <= rise + 1e-12  # the rise from what was applied (0 after a
        assert got * out >= 0.0                 # reversal), towards out and not past it
        assert abs(got) <= abs(out) + 1e-12


def test_a_soft_start_ramps_at_its_rate_then_brakes():
    ut, uv = np.zeros(BR.N_PTS), np.zeros((BR.N_PTS, 2))
    BR.candidate_table(np.zeros(2), np.array([0.0, -0.5]), 0.5, 2.0, ut, uv, BR.RISE_RATE)
    assert table_at(ut, uv, 0.2)[1] == pytest.approx(-0.2 * BR.RISE_RATE)
    assert table_at(ut, uv, 0.5)[1] == pytest.approx(-0.5 * BR.RISE_RATE)   # then braked
    assert table_at(ut, uv, 0.5 + 0.25 * BR.RISE_RATE / 2.0)[1] == pytest.approx(
        -0.25 * BR.RISE_RATE)
    BR.candidate_table(np.array([0.0, 0.3]), np.array([0.0, -0.5]), 2.0, 2.0, ut, uv, 0.5)
    assert table_at(ut, uv, 0.01)[1] == pytest.approx(-0.005)  # reversed: from zero, soft
    assert table_at(ut, uv, 1.5)[1] == pytest.approx(-0.5)     # reached before the hold ends
    BR.candidate_table(np.zeros(2), np.array([0.0, -0.5]), 0.5, 2.0, ut, uv)
    assert table_at(ut, uv, 0.01)[1] == pytest.approx(-0.5)    # no soft start: at once


@settings(max_examples=50, deadline=None)
@given(st.tuples(command, command),
       st.lists(st.tuples(command, command, st.sampled_from([0.25, 1.0, 4.0, 20.0]),
                          st.booleans()), min_size=1, max_size=6),
       st.floats(0.0, 0.3))
def test_the_batch_of_tables_is_each_table(u0, rows, hold):
    """The limit search builds its candidates' tables in one compiled call: row by row the
    table :func:`candidate_table` gives alone (the same bits), and its rest time."""
    u_now = np.array(u0)
    cands = np.array([(a, b) for a, b, _, _ in rows], dtype=float)
    rates = np.array([r for _, _, r, _ in rows], dtype=float)
    rises = np.array([BR.RISE_RATE if s else math.inf for *_, s in rows])
    n = len(rows)
    uts, uvs, t_rest = np.empty((n, BR.N_PTS)), np.empty((n, BR.N_PTS, 2)), np.empty(n)
    BR.candidate_tables(u_now, cands, hold, rates, rises, uts, uvs, t_rest)
    for i in range(n):
        ut, uv = np.zeros(BR.N_PTS), np.zeros((BR.N_PTS, 2))
        assert t_rest[i] == BR.candidate_table(u_now, cands[i], hold, rates[i], ut, uv,
                                               rises[i])
        assert np.array_equal(uts[i], ut) and np.array_equal(uvs[i], uv)
        assert np.all(np.diff(ut) > 0) and t_rest[i] in ut
