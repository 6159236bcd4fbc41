# SPDX-License-Identifier: Apache-2.0
"""ROS-free monitor logic: risk hysteresis/hold, directional limits, conversions, estimator."""

import math
from types import SimpleNamespace as NS  # noqa: N814

import numpy as np
import pytest

from tipover_monitor.conversions import frames as CF
from tipover_monitor.conversions import inputs as CI
from tipover_monitor.conversions import plant as CP
from tipover_monitor.conversions import stamps as CS
from tipover_monitor.monitor import limits as LM
from tipover_monitor.monitor import risk as RK

NAN = math.nan


def summ(margin_now=0.8, min_margin=0.8, t=NAN, over=False):
    return RK.PredictionSummary(margin_now, min_margin, t, over)


def test_risk_levels_rise_at_once_and_fall_after_hold():
    tr = RK.RiskTracker(RK.RiskConfig(hold_time=0.5))
    assert tr.level == RK.UNKNOWN
    assert tr.update(summ(), 0.0) == RK.SAFE
    assert tr.update(summ(min_margin=0.3), 0.1) == RK.CAUTION
    assert tr.update(summ(min_margin=0.1, t=2.0), 0.2) == RK.WARNING
    assert tr.update(summ(min_margin=0.0, t=0.5), 0.3) == RK.DANGER
    # safe again, but held
    assert tr.update(summ(), 0.5) == RK.DANGER
    assert tr.update(summ(), 0.81) == RK.SAFE


def test_risk_hysteresis_blocks_chatter():
    tr = RK.RiskTracker(RK.RiskConfig(hold_time=0.0, caution_margin=0.35, margin_hysteresis=0.05))
    tr.update(summ(min_margin=0.34), 0.0)
    assert tr.level == RK.CAUTION
    assert tr.update(summ(min_margin=0.37), 1.0) == RK.CAUTION   # inside the band
    assert tr.update(summ(min_margin=0.41), 2.0) == RK.SAFE


def test_risk_fail_is_never_safe():
    tr = RK.RiskTracker(RK.RiskConfig())
    tr.update(summ(), 0.0)
    assert tr.fail(RK.STALE, 1.0) == RK.STALE
    with pytest.raises(ValueError):
        tr.fail(RK.SAFE, 1.0)


def test_risk_config_validation():
    with pytest.raises(ValueError):
        RK.RiskTracker(RK.RiskConfig(warning_margin=0.5, caution_margin=0.3))


def _limit(act, d, command, admissible=True, margin=0.1):
    from tipover_monitor.monitor.codes import WHATIF_LIMIT
    from tipover_monitor.monitor.outcomes import WhatIfResult

    return WhatIfResult(act, d, math.nan, margin, NAN, WHATIF_LIMIT, command, 2.0, admissible)


def test_limits_cut_only_the_searched_directions():
    """A LIMIT entry caps its own direction only; free entries (+-1) and directions without
    an entry stay free; the braking profile and the flags come from BRAKE / STOP entries."""
    from tipover_monitor.monitor.codes import WHATIF_BRAKE, WHATIF_STOP
    from tipover_monitor.monitor.outcomes import WhatIfResult

    entries = [WhatIfResult(0, 0, 0.0, 0.02, 0.6, WHATIF_STOP, 0.0, 20.0, False),
               WhatIfResult(0, 0, 0.0, 0.12, NAN, WHATIF_BRAKE, 0.0, 1.0, True),
               _limit(0, -1, -0.4), _limit(1, 1, 1.0)]
    lim = LM.target_limits(entries)
    assert lim.lo[0] == pytest.approx(-0.4)       # boom down capped
    assert lim.hi[0] == 1.0                        # boom up free
    assert lim.hi[1] == 1.0 and lim.lo[1] == -1.0  # stick searched and free
    assert 'boom' in lim.reasons[0] and lim.reasons[1] == ''
    assert lim.brake_rate == 1.0 and lim.soft_stop and not lim.no_safe_stop
    assert LM.target_limits([]) == LM.Limits()


def test_limits_no_safe_stop_is_flagged_in_the_reasons():
    from tipover_monitor.monitor.codes import WHATIF_BRAKE
    from tipover_monitor.monitor.outcomes import WhatIfResult

    lim = LM.target_limits([WhatIfResult(0, 0, 0.0, 0.0, 0.3, WHATIF_BRAKE, 0.0, 0.5, False),
                            _limit(1, 1, 0.0, admissible=False)])
    assert lim.no_safe_stop and lim.hi[1] == 0.0
    assert lim.reasons[0].startswith('no safe stop') and 'least harmful' in lim.reasons[1]


def test_limits_tracker_tightens_at_once_and_relaxes_at_its_rate():
    cfg = LM.LimitConfig(relax_rate=0.5, relax_delay=0.0)
    tr = LM.LimitTracker(cfg)
    tight = LM.Limits([-0.2, -1.0], [1.0, 1.0], ['x', ''])
    assert tr.update(tight, 0.0).lo[0] == -0.2
    free = LM.target_limits([])
    cur = tr.update(free, 1.0)
    assert cur.lo[0] == pytest.approx(-0.7)
    cur = tr.update(free, 3.0)
    assert cur.lo[0] == -1.0 and cur.reasons[0] == ''
    fs = tr.fail_safe(4.0, 'stale')
    assert fs.clip((1.0, -1.0)) == (cfg.fail_safe_limit, -cfg.fail_safe_limit)


def test_limits_tracker_relaxes_only_to_the_tightest_recent_target():
    """A target that swings with the rocking of the base does not make the limit swing: it
    relaxes towards the tightest target of the last relax_delay s."""
    tr = LM.LimitTracker(LM.LimitConfig(relax_rate=10.0, relax_delay=0.5))
    swing = [LM.Limits([-1.0, -1.0], [0.2 if k % 2 else 0.8, 1.0]) for k in range(20)]
    his = [tr.update(t, 0.04 * k).hi[0] for k, t in enumerate(swing)]
    assert max(his[1:]) == pytest.approx(0.2)              # never back up to 0.8
    for k in range(20, 40):                                 # the target stays loose
        h = tr.update(LM.Limits([-1.0, -1.0], [0.8, 1.0]), 0.04 * k).hi[0]
    assert h == pytest.approx(0.8)


def test_fail_safe_never_reopens_a_cut_direction():
    """Issue 11: a direction cut to 0 by a DANGER limit was reopened to +/-0.2 when the
    warning went stale (the cap replaced the limits instead of intersecting them)."""
    cfg = LM.LimitConfig(fail_safe_limit=0.2)
    tr = LM.LimitTracker(cfg)
    tr.update(LM.Limits([-1.0, -0.05], [0.0, 1.0], ['boom + worsens', 'stick - worsens']), 0.0)
    for k in range(5):                       # repeated timer calls while stale
        fs = tr.fail_safe(1.0 + k, f'no prediction for {0.3 + k:.2f} s')
    assert fs.hi[0] == 0.0 and fs.lo[0] == -0.2       # boom up stays shut
    assert fs.lo[1] == -0.05 and fs.hi[1] == 0.2      # stick - keeps its tighter cut
    assert fs.reasons[0].startswith('fail-safe') and 'boom + worsens' in fs.reasons[0]
    assert fs.reasons[0].count('kept') == 1            # no growth over repeated calls


def _odom():
    v3 = lambda: NS(x=0.0, y=0.0, z=0.0)  # noqa: E731
    return NS(pose=NS(pose=NS(position=v3(), orientation=NS(x=0.0, y=0.0, z=0.0, w=1.0))),
              twist=NS(twist=NS(linear=v3(), angular=v3())))


def test_odometry_round_trip_and_rep103_pitch():
    x = np.zeros(18)
    x[:3] = (0.07, 0.97, 0.05)        # q3 > 0 raises the front edge
    x[5:8] = (0.3, -0.1, 0.2)
    od = CP.fill_odometry(_odom(), x)
    assert od.pose.pose.position.x == pytest.approx(0.07)
    assert od.pose.pose.position.z == pytest.approx(0.97)
    pitch = CF.pitch_from_quaternion(od.pose.pose.orientation.x, od.pose.pose.orientation.y,
                                     od.pose.pose.orientation.z, od.pose.pose.orientation.w)
    assert pitch == pytest.approx(-0.05)   # front up = nose up = negative ROS pitch
    od.header = NS(stamp=NS(sec=1, nanosec=0))
    s = CI.odom_from_msg(od)
    np.testing.assert_allclose(s.q, x[:3], atol=1e-12)
    np.testing.assert_allclose(s.qd, x[5:8], atol=1e-12)
    assert s.stamp == 1.0


def test_valve_command_validation():
    tol = 1e-6
    assert CI.validate_valve_command(0.5, -1.0, 0.0, tol) is None
    assert 'finite' in CI.validate_valve_command(math.nan, 0.0, 0.0, tol)
    assert 'outside' in CI.validate_valve_command(0.0, 1.01, 0.0, tol)
    assert 'swing' in CI.validate_valve_command(0.0, 0.0, 0.1, tol)


def test_stamp_round_trip():
    st = CS.seconds_to_stamp(12.25, NS(sec=0, nanosec=0))
    assert (st.sec, st.nanosec) == (12, 250_000_000)
    assert CS.stamp_to_seconds(st) == pytest.approx(12.25)


def test_limits_carry_the_soft_start_of_the_marked_directions():
    """A LIMIT entry with a rise rate marks its direction for the soft start, free bound or
    not; the reason says so; the tracker passes the marks on with the latest target."""
    from tipover_monitor.monitor.codes import SOFT_START_BOOM_UP, SOFT_START_STICK_IN, WHATIF_LIMIT
    from tipover_monitor.monitor.outcomes import WhatIfResult

    soft_in = WhatIfResult(1, -1, math.nan, 0.1, NAN, WHATIF_LIMIT, -1.0, 2.0, True, 0.5)
    soft_up = WhatIfResult(0, 1, math.nan, 0.1, NAN, WHATIF_LIMIT, 0.25, 2.0, False, 0.5)
    lim = LM.target_limits([soft_in, soft_up, _limit(0, -1, -0.4)])
    assert lim.soft_start == SOFT_START_STICK_IN | SOFT_START_BOOM_UP and lim.rise_rate == 0.5
    assert lim.lo[1] == -1.0 and 'soft start' in lim.reasons[1]       # free, but soft
    assert lim.hi[0] == 0.25 and 'soft start' in lim.reasons[0]
    assert lim.shapes_rise(1, -0.3) and not lim.shapes_rise(1, 0.3)
    assert not LM.target_limits([_limit(0, -1, -0.4)]).soft_start
    tr = LM.LimitTracker(LM.LimitConfig())
    cur = tr.update(lim, 0.0)
    assert cur.soft_start == lim.soft_start and 'soft start' in cur.reasons[1]
    assert tr.update(LM.target_limits([]), 0.1).soft_start == 0


def test_limits_tracker_holds_its_limits_while_the_monitor_warns():
    """After a prediction above ``relax_until`` (CAUTION) a looser target does not loosen the
    limits (a base rocked to a favourable phase made the search admit more while the held
    command was predicted to unload); a tighter one still tightens at once; at CAUTION again
    they relax at their rate, and the reason says why they are held."""
    from tipover_monitor.monitor.codes import CAUTION, DANGER, STALE, TIPPING, WARNING

    tr = LM.LimitTracker(LM.LimitConfig(relax_rate=1.0, relax_delay=0.0))
    assert [tr.relaxes_at(v) for v in (0, CAUTION, WARNING, DANGER, TIPPING, STALE)] == \
        [True, True, False, False, False, False]
    tr.update(LM.Limits([-0.2, -1.0], [1.0, 1.0], ['boom - capped', '']), 0.0)
    loose = LM.Limits([-0.8, -1.0], [1.0, 1.0], ['boom - capped at 0.80', ''])
    cur = tr.update(loose, 0.5, relax=tr.relaxes_at(WARNING))
    assert cur.lo[0] == -0.2 and 'held, risk above CAUTION' in cur.reasons[0]
    cur = tr.update(LM.Limits([-0.1, -1.0], [1.0, 0.5]), 0.6, relax=False)
    assert cur.lo[0] == -0.1 and cur.hi[1] == 0.5                  # tightens at once
    cur = tr.update(loose, 0.9, relax=tr.relaxes_at(CAUTION))
    assert cur.lo[0] == pytest.approx(-0.4) and cur.hi[1] == pytest.approx(0.8)
    everywhere = LM.LimitTracker(LM.LimitConfig(relax_until='TIPPING'))
    assert everywhere.relaxes_at(TIPPING) and not everywhere.relaxes_at(STALE)
