# SPDX-License-Identifier: Apache-2.0
"""The example limiter's logic: limits checked against their contract, fail-safe that never
loosens, an output that never exceeds or reverses the operator's command (property-based)."""

from __future__ import annotations

import math
from types import SimpleNamespace as NS  # noqa: N814

from hypothesis import given, settings
from hypothesis import strategies as st
import pytest

from tipover_monitor.conversions.outcomes import limits_from_msg, limits_problem
from tipover_monitor.monitor.codes import DANGER, SAFE, STALE, UNKNOWN
from tipover_monitor.monitor.limiter import CommandLimiter, LimiterConfig, soft_limit
from tipover_monitor.monitor.limits import Limits


def msg(bmin=-1.0, bmax=1.0, smin=-1.0, smax=1.0, level=SAFE):
    return NS(boom_min=bmin, boom_max=bmax, stick_min=smin, stick_max=smax, level=level,
              boom_reason='', stick_reason='')


def feed(lim: CommandLimiter, m, now: float) -> None:
    problem = limits_problem(m)
    lim.on_limits(None if problem else limits_from_msg(m), problem, now)


@pytest.mark.parametrize('m, what', [
    (msg(bmin=math.nan), 'not finite'),
    (msg(smax=math.inf), 'not finite'),
    (msg(bmin=0.5, bmax=-0.5), 'min <= 0 <= max'),       # inverted bounds reversed commands
    (msg(bmax=1.5), 'min <= 0 <= max <= 1'),
    (msg(level=STALE), 'not a known risk'),                # STALE with free bounds
    (msg(level=UNKNOWN), 'not a known risk'),
    (msg(level=17), 'not a known risk'),
])
def test_limits_contract(m, what):
    assert what in limits_problem(m)


def test_invalid_limits_fail_safe_intersected_with_the_last_valid():
    """Before: NaN bounds passed the full command, inverted bounds reversed it (boom +1 in,
    -0.5 out), STALE with free bounds passed everything."""
    lim = CommandLimiter(LimiterConfig(fail_safe_limit=0.2, cut_rate=1000.0))
    feed(lim, msg(bmax=0.0, level=DANGER), 0.0)                # boom up cut to 0
    out, _ = lim.apply((1.0, 1.0), 0.0)
    assert out == (0.0, 1.0)
    for bad in (msg(bmin=math.nan), msg(bmin=0.5, bmax=-0.5), msg(level=STALE)):
        feed(lim, bad, 0.1)
        out, cur = lim.apply((1.0, -1.0), 0.1)
        assert out[0] == 0.0                                   # stays shut
        assert out[1] == pytest.approx(-0.2)                   # the fail-safe cap
        assert cur.reasons[1].startswith('fail-safe')
    feed(lim, msg(), 0.2)                                      # valid again: free
    assert lim.apply((1.0, -1.0), 0.2)[0] == (1.0, -1.0)


def test_stale_limits_fail_safe_never_reopens():
    lim = CommandLimiter(LimiterConfig(limits_timeout=0.5, fail_safe_limit=0.2, cut_rate=1e3))
    assert lim.apply((0.5, 0.5), 0.0)[0] == (0.2, 0.2)         # no limits yet
    feed(lim, msg(bmax=0.0, smin=-0.1, level=DANGER), 0.0)
    out, cur = lim.apply((1.0, -1.0), 0.7)                     # stale now
    assert out == (0.0, pytest.approx(-0.1))
    assert 'old' in cur.reasons[0]


limit_bound = st.one_of(st.floats(-2.0, 2.0), st.sampled_from([math.nan, math.inf, -math.inf]))
command = st.floats(-1.0, 1.0)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(limit_bound, limit_bound, limit_bound, limit_bound,
                          st.sampled_from([0, 1, 2, 3, 4, 254, 255, 9]), command, command,
                          st.floats(0.0, 0.3)), min_size=1, max_size=30))
def test_output_never_exceeds_nor_reverses_the_operator(steps):
    lim = CommandLimiter(LimiterConfig(cut_rate=3.0))
    t = 0.0
    for b0, b1, s0, s1, level, ub, us, dt in steps:
        t += dt
        feed(lim, msg(b0, b1, s0, s1, level), t)
        (ob, os_), cur = lim.apply((ub, us), t)
        for raw, out in ((ub, ob), (us, os_)):
            assert math.isfinite(out)
            assert abs(out) <= abs(raw) + 1e-12
            assert out * raw >= 0.0
        for a in (0, 1):
            assert -1.0 <= cur.lo[a] <= 0.0 <= cur.hi[a] <= 1.0


@given(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1), st.floats(0, 1))
def test_soft_limit_stays_between_zero_and_the_operator(applied, target, raw, max_cut):
    out = soft_limit(applied, target, raw, max_cut)
    assert min(0.0, raw) - 1e-12 <= out <= max(0.0, raw) + 1e-12


def test_soft_limit_ramps_a_cut_command_down():
    # flowing at 0.8, the limit drops to 0.2: at most 0.1 per call
    assert soft_limit(0.8, 0.2, 1.0, 0.1) == pytest.approx(0.7)
    # the operator lets go below the ramp: follow the operator
    assert soft_limit(0.8, 0.2, 0.3, 0.1) == pytest.approx(0.3)
    # no cut: the operator's command as it is
    assert soft_limit(0.8, 0.5, 0.5, 0.1) == 0.5


def test_limits_clip_and_copy():
    lim = Limits([-0.5, -1.0], [1.0, 0.25], ['a', 'b'])
    assert lim.clip((-1.0, 1.0)) == (-0.5, 0.25)
    c = lim.copy()
    c.lo[0] = 0.0
    assert lim.lo[0] == -0.5


def test_cut_falls_at_the_limits_brake_rate():
    """The predictor's braking profile, not the limiter's own cut_rate, shapes a cut."""
    lim = CommandLimiter(LimiterConfig(cut_rate=100.0))
    feed(lim, msg(), 0.0)
    assert lim.apply((0.8, 0.0), 0.0)[0] == (0.8, 0.0)
    m = msg(bmax=0.2, level=DANGER)
    m.brake_rate = 2.0
    feed(lim, m, 0.0)
    outs = [lim.apply((0.8, 0.0), 0.02 * k)[0][0] for k in range(1, 20)]
    assert outs[0] == pytest.approx(0.76) and outs[9] == pytest.approx(0.4)
    assert outs[-1] == pytest.approx(0.2)


def _soft(rate=2.0, enabled=True):
    lim = CommandLimiter(LimiterConfig(soft_stop=enabled))
    m = msg(level=DANGER)
    m.brake_rate, m.soft_stop = rate, True
    feed(lim, m, 0.0)
    return lim


def test_soft_stop_shapes_the_operators_release_and_reversal():
    """Letting go at full boom up: the output falls at the brake rate instead of at once; a
    reversal goes through zero at the rate first. Off in the settings: no shaping."""
    lim = _soft()
    lim.apply((1.0, 0.0), 0.0)
    outs = [lim.apply((0.0, 0.0), 0.05 * k)[0][0] for k in range(1, 12)]
    assert outs[0] == pytest.approx(0.9) and outs[4] == pytest.approx(0.5)
    assert outs[-1] == 0.0
    lim = _soft()
    lim.apply((0.6, 0.0), 0.0)
    outs = [lim.apply((-1.0, 0.0), 0.1 * k)[0][0] for k in range(1, 8)]
    assert outs[:3] == pytest.approx([0.4, 0.2, 0.0])
    assert outs[3] == -1.0                     # then the new direction, as a start from rest
    lim = _soft(enabled=False)
    lim.apply((1.0, 0.0), 0.0)
    assert lim.apply((0.0, 0.0), 0.05)[0][0] == 0.0


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(command, command, st.floats(0.0, 0.1)), min_size=1, max_size=40),
       st.floats(0.2, 10.0))
def test_soft_stop_output_never_beyond_what_was_applied_nor_faster_than_the_rate(steps, rate):
    """With a soft stop the output may stay above a falling operator command, but it never
    exceeds what the operator asks when rising nor what was applied before, and it never
    falls faster than the brake rate."""
    lim = _soft(rate)
    m = msg(level=DANGER)
    m.brake_rate, m.soft_stop = rate, True
    t, prev = 0.0, (0.0, 0.0)
    for ub, us, dt in steps:
        t += dt
        feed(lim, m, t)                                  # fresh, free limits: only shaping
        out, _ = lim.apply((ub, us), t)
        for a, raw in enumerate((ub, us)):
            p, o = prev[a], out[a]
            assert math.isfinite(o)
            if abs(o - raw) > 1e-12:                     # shaped
                assert abs(o - p) <= rate * dt + 1e-9
                assert min(p, raw) - 1e-12 <= o <= max(p, raw) + 1e-12
        prev = out


def test_soft_start_ramps_only_the_marked_direction():
    """Stick-in marked for the soft start at 0.5/s (free bounds): a full stick-in from rest
    rises at 0.5/s, a stick-out and the boom rise at once; a reversal from stick-out to
    stick-in drops to zero at once (the operator's fall) and rises from there at the rate."""
    from tipover_monitor.monitor.codes import SOFT_START_STICK_IN

    lim = CommandLimiter(LimiterConfig())
    m = msg(level=DANGER)
    m.soft_start, m.rise_rate = SOFT_START_STICK_IN, 0.5
    feed(lim, m, 0.0)
    lim.apply((0.0, 0.0), 0.0)
    outs = [lim.apply((1.0, -1.0), 0.1 * k)[0] for k in range(1, 5)]
    assert [o[0] for o in outs] == [1.0] * 4                        # boom: not marked
    assert [o[1] for o in outs] == pytest.approx([-0.05, -0.1, -0.15, -0.2])
    lim = CommandLimiter(LimiterConfig())
    feed(lim, m, 0.0)
    lim.apply((0.0, 0.0), 0.0)
    assert lim.apply((0.0, 0.8), 0.1)[0][1] == 0.8                  # stick out: at once
    assert lim.apply((0.0, -1.0), 0.2)[0][1] == pytest.approx(-0.05)   # reversed: from 0


@pytest.mark.parametrize('bits, rate, what', [(16, 0.5, 'soft_start'), (255, 0.5, 'soft_start'),
                                              (1, math.nan, 'rise_rate'),
                                              (1, -1.0, 'rise_rate')])
def test_soft_start_contract(bits, rate, what):
    m = msg(level=DANGER)
    m.soft_start, m.rise_rate = bits, rate
    assert what in limits_problem(m)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(command, command, st.floats(0.0, 0.1)), min_size=1, max_size=40),
       st.integers(0, 15), st.floats(0.1, 5.0))
def test_soft_start_never_exceeds_nor_reverses_and_rises_at_most_at_its_rate(steps, bits, rate):
    from tipover_monitor.monitor.codes import soft_start_bit

    lim = CommandLimiter(LimiterConfig())
    m = msg(level=DANGER)
    m.soft_start, m.rise_rate = bits, rate
    t, prev = 0.0, (0.0, 0.0)
    for ub, us, dt in steps:
        t += dt
        feed(lim, m, t)
        out, _ = lim.apply((ub, us), t)
        for a, raw in enumerate((ub, us)):
            o, p = out[a], prev[a]
            assert min(0.0, raw) - 1e-12 <= o <= max(0.0, raw) + 1e-12   # never beyond raw
            base = p if p * o > 0.0 else 0.0
            if abs(o) > abs(base) + 1e-12 and bits & soft_start_bit(a, o):
                assert abs(o) - abs(base) <= rate * dt + 1e-9             # a soft rise
        prev = out
