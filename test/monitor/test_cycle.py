# SPDX-License-Identifier: Apache-2.0
"""PredictorCycle and WarningCycle: min_period, command timeout, stale inputs, payload rebuild,
never SAFE when stale, and the hostile stamps of issue 11 (a state frozen by one sample stamped
an hour ahead, stamps 30 s in the past, one stream 1 ms off the others)."""

from __future__ import annotations

from dataclasses import replace
import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

from tipover_monitor.monitor.codes import (
    SAFE,
    STALE,
    STATUS_NO_STATE,
    STATUS_OK,
    STATUS_STALE_INPUT,
    UNKNOWN,
    level_known,
)
from tipover_monitor.monitor.config import PredictorConfig, WarningConfig
from tipover_monitor.monitor.estimator_config import EstimatorConfig
from tipover_monitor.monitor.gate import DUPLICATE, FUTURE, OUT_OF_ORDER, RANGE, TOO_OLD
from tipover_monitor.monitor.outcomes import PredictionOutcome
from tipover_monitor.monitor.predictor_cycle import PredictorCycle, compute
from tipover_monitor.monitor.samples import HydraulicSample, JointSample
from tipover_monitor.monitor.warning_cycle import WarningCycle

from .conftest import samples_of

CFG = PredictorConfig(horizon=1.0, dt=2e-3, sample_period=0.05, payload_prior=5000.0,
                      estimator=EstimatorConfig(streams=('joints', 'imu', 'hydraulics')))


@pytest.fixture(scope='module')
def model_pred():
    from tipover_monitor.monitor.predictor_cycle import make_model_predictor

    return make_model_predictor(CFG, 5000.0)


@pytest.fixture
def cycle(model_pred):
    built: list[float] = []

    def make(payload: float, slope: float = 0.0):
        built.append(payload)
        return model_pred

    c = PredictorCycle(CFG, make_predictor=make)
    c.built = built  # type: ignore[attr-defined]
    return c


def test_no_state_until_every_stream_and_then_ok(cycle, feed, rest_x):
    assert cycle.plan(0.0).status == STATUS_NO_STATE
    assert 'joints' in cycle.plan(0.0).status_detail
    for s in samples_of(rest_x, 0.0)[:2]:
        assert cycle.add_sample(s, 0.0) is None
    out = cycle.plan(0.001)
    assert out.status == STATUS_NO_STATE and 'hydraulics' in out.status_detail
    feed(cycle, 0.0, 0.3)
    out = cycle.run_once(0.3)
    assert out.status == STATUS_OK
    assert out.margin_now > 0.3 and math.isnan(out.time_to_unload)
    assert out.state_age == pytest.approx(0.01, abs=1e-9)


def test_stale_after_input_timeout_never_frozen(cycle, feed):
    feed(cycle, 0.0, 0.5)
    assert cycle.plan(0.5).outcome.status == STATUS_OK          # a RolloutJob
    out = cycle.plan(0.5 + CFG.input_timeout + 0.02)
    assert out.status == STATUS_STALE_INPUT
    assert 'joints stale' in out.status_detail


def test_one_sample_an_hour_ahead_is_rejected_and_cannot_freeze_the_state(cycle, feed, rest_x):
    """Before: the estimator fused only stamps newer than the last fused one, so one set
    stamped +1 h froze the state for good while staleness (judged on receive time) said
    fresh: 14 of 62 risk messages SAFE with the rear edge off the ground."""
    feed(cycle, 0.0, 0.3)
    for s in samples_of(rest_x, 0.3 + 3600.0):
        assert cycle.add_sample(s, 0.3) == FUTURE
    assert cycle.gate.rejected[('joints', FUTURE)] == 1
    # the real samples go on being used: the state keeps up with them
    feed(cycle, 0.31, 0.6)
    assert cycle.est.stamp == pytest.approx(0.59)
    assert cycle.plan(0.6).outcome.status == STATUS_OK
    # if only future-stamped samples come, the monitor goes STALE within its timeout
    t = 0.6
    while t < 0.6 + CFG.input_timeout + 0.05:
        for s in samples_of(rest_x, t + 3600.0):
            cycle.add_sample(s, t)
        t += 0.01
    out = cycle.plan(t)
    assert out.status == STATUS_STALE_INPUT and 'future' in out.status_detail


def test_stamps_in_the_past_out_of_order_and_duplicates(cycle, feed, rest_x):
    feed(cycle, 0.0, 0.2)
    # 30 s in the past: rejected, and a stream that sends only those goes stale
    assert set(feed(cycle, 0.2, 0.5, stamp_offset=-30.0)) == {TOO_OLD}
    assert cycle.plan(0.5).status == STATUS_STALE_INPUT
    feed(cycle, 0.5, 0.6)
    js = samples_of(rest_x, 0.58)[0]
    assert cycle.add_sample(js, 0.6) == OUT_OF_ORDER
    js = samples_of(rest_x, 0.59)[0]
    assert cycle.add_sample(js, 0.6) == DUPLICATE


def test_one_stream_1_ms_off_the_others_still_fuses(cycle, feed):
    """Before: fusion required equal stamps; one stream 1 ms off -> never fused, reported
    fresh on receive time."""
    feed(cycle, 0.0, 0.5, dt_imu=-0.001, dt_hyd=0.0007)
    out = cycle.run_once(0.5)
    assert out.status == STATUS_OK
    assert out.state_age == pytest.approx(0.011, abs=1e-6)      # the oldest (odom) sample


def test_streams_at_their_own_rates_and_phases(cycle, rest_x):
    """Joints at 100 Hz, IMU at 50 Hz, pressures at 80 Hz, each with its own phase."""
    t = 0.0
    events = []
    for k in range(100):
        events.append((0.0031 + k / 100.0, 0))
    for k in range(50):
        events.append((0.0077 + k / 50.0, 1))
    for k in range(80):
        events.append((0.0013 + k / 80.0, 2))
    for t, i in sorted(events):
        cycle.add_sample(samples_of(rest_x, t)[i], t + 0.004)
    out = cycle.run_once(t + 0.01)
    assert out.status == STATUS_OK


def test_physics_ranges_are_enforced(cycle, rest_x):
    """q4 = 10 rad read SAFE for ~1 s; spool = 5 gave DANGER with no reason."""
    assert cycle.add_sample(JointSample(0.0, (10.0, -2.4), (0.0, 0.0)), 0.0) == RANGE
    assert 'boom angle 10.000' in cycle.gate.last_problem['joints']
    p = tuple(float(v) for v in rest_x[14:18])
    assert cycle.add_sample(HydraulicSample(0.0, p, (5.0, 0.0)), 0.0) == RANGE
    assert cycle.add_sample(HydraulicSample(0.0, (1e9, *p[1:]), None), 0.0) == RANGE
    assert cycle.plan(0.01).status == STATUS_NO_STATE


def test_min_period_and_pending_command(cycle, feed):
    feed(cycle, 0.0, 0.3)
    assert cycle.set_command(0.5, 0.0, 1, 0.30)            # changed, due at once
    cycle.run_once(0.30)
    assert not cycle.set_command(0.6, 0.0, 2, 0.305)       # within min_period: held back
    assert cycle.pending_time() == pytest.approx(0.30 + CFG.min_period)
    assert not cycle.pending_due(0.31) and cycle.pending_due(0.321)
    assert not cycle.set_command(0.6, 0.0, 3, 0.33)         # unchanged: the timer covers it
    assert cycle.timer_due(0.30 + 0.5 / CFG.rate + 1e-6)


def test_command_timeout_holds_zero(cycle, feed):
    feed(cycle, 0.0, 0.3)
    cycle.set_command(0.8, -0.5, 1, 0.3)
    assert cycle.plan(0.3).u.tolist() == [0.8, -0.5]
    t = 0.3 + CFG.command_timeout + 0.01
    feed(cycle, 0.3, t)
    job = cycle.plan(t)
    assert job.u.tolist() == [0.0, 0.0]
    assert job.outcome.command == (0.0, 0.0)


def test_payload_rebuild_only_from_a_valid_estimate(cycle):
    est = cycle.est.payload
    assert not est.valid
    cycle._maybe_rebuild()
    assert cycle.n_rebuilds == 0
    est.sxx, est.sxy = 1e6, 1e6 * 2000.0                   # a confident 2000 kg estimate
    assert est.valid and est.estimate == pytest.approx(2000.0, rel=1e-3)
    cycle._maybe_rebuild()
    assert cycle.n_rebuilds == 1 and cycle.built[-1] == pytest.approx(2000.0, rel=1e-3)
    cycle._maybe_rebuild()                                  # within the threshold: no rebuild
    assert cycle.n_rebuilds == 1


def _pred(now: float, **kw) -> PredictionOutcome:
    base = dict(status=STATUS_OK, status_detail='ok', stamp=now, horizon=3.0,
                sample_period=0.05, payload_estimate=5000.0, command=(0.0, 0.0),
                state_stamp=now - 0.01, margin_now=0.9, min_margin=0.9)
    base.update(kw)
    return PredictionOutcome(**base)


def test_warning_never_safe_when_stale_failed_or_missing():
    w = WarningCycle(WarningConfig())
    assert w.on_timer(0.0).level == UNKNOWN
    assert w.on_prediction(_pred(0.1), 0.1).level == SAFE
    assert w.on_timer(0.1 + 0.31).level == STALE
    r = w.on_prediction(_pred(1.0, status=STATUS_STALE_INPUT, status_detail='joints stale'),
                        1.0)
    assert r.level == STALE and 'joints stale' in r.reason
    r = w.on_prediction(_pred(1.1, status=2, status_detail='model diverged'), 1.1)
    assert r.level == UNKNOWN
    r = w.on_prediction(_pred(1.2, margin_now=math.nan), 1.2)
    assert r.level == UNKNOWN
    assert w.on_prediction(_pred(1.3), 1.3).level == SAFE


def test_warning_fail_safe_intersects_limits():
    from tipover_monitor.monitor.codes import WHATIF_LIMIT
    from tipover_monitor.monitor.outcomes import WhatIfResult

    w = WarningCycle(WarningConfig())
    # boom up makes it worse and nothing above 0 is admissible: boom + cut to 0
    p = _pred(0.0, command=(0.8, 0.0), min_margin=0.0, time_to_unload=0.8, unload_edge=1,
              what_ifs=[WhatIfResult(0, 1, 0.0, 0.0, 0.9, WHATIF_LIMIT, 0.0, 2.0, False)])
    r = w.on_prediction(p, 0.0)
    assert r.limits.hi[0] == 0.0
    r = w.on_timer(0.5)                                      # predictions stop: STALE
    assert r.level == STALE
    assert r.limits.hi[0] == 0.0 and r.limits.lo[0] == -0.2  # not reopened to +0.2
    assert not level_known(r.level)


def test_warning_does_not_loosen_limits_while_it_warns():
    """The limits the warning publishes do not loosen after a prediction that is WARNING or
    worse by itself (the search admitting more because the base rocked to a favourable phase
    is not trusted then); after CAUTION ones they relax at their rate."""
    from tipover_monitor.monitor.codes import WARNING, WHATIF_LIMIT
    from tipover_monitor.monitor.outcomes import WhatIfResult

    def boom_down(limit: float) -> list[WhatIfResult]:
        return [WhatIfResult(0, -1, 0.5, 0.1, math.nan, WHATIF_LIMIT, limit, 2.0, True)]

    w = WarningCycle(WarningConfig())
    r = w.on_prediction(_pred(0.0, command=(-0.6, 0.0), min_margin=0.1,
                              what_ifs=boom_down(-0.15)), 0.0)
    assert r.level == WARNING and r.limits.lo[0] == -0.15
    for k in range(1, 30):                    # the search admits -0.6 while the level warns
        r = w.on_prediction(_pred(0.04 * k, command=(-0.6, 0.0), min_margin=0.1,
                                  what_ifs=boom_down(-0.6)), 0.04 * k)
        assert r.level == WARNING and r.limits.lo[0] == -0.15, k
    assert 'held' in r.limits.reasons[0]
    for k in range(30, 80):                   # margins back: CAUTION after the hold time
        r = w.on_prediction(_pred(0.04 * k, command=(-0.6, 0.0), min_margin=0.33,
                                  what_ifs=boom_down(-0.6)), 0.04 * k)
    assert r.level == 1 and r.limits.lo[0] == pytest.approx(-0.6)


def test_warning_applies_run_time_changes():
    from tipover_monitor.settings.schema import with_values

    w = WarningCycle(WarningConfig())
    w.on_prediction(_pred(0.0), 0.0)
    w.apply(with_values(w.cfg, {'stale_timeout': 2.0, 'caution_margin': 0.95}))
    assert w.on_timer(1.0).level != STALE                   # the new timeout holds
    assert w.on_prediction(_pred(1.1), 1.1).level == 1        # 0.9 < caution 0.95


def test_state_is_brought_forward_to_the_cycle_under_the_commands_since(cycle, feed):
    """Latency compensation: the state (at the release time, 60 ms old here) is run forward
    through the model to the cycle stamp under the command received in between; the valve
    spool has moved by the first-order lag of the valve model."""
    feed(cycle, 0.0, 0.3)
    cycle.set_command(1.0, 0.0, 1, 0.30)
    job = cycle.plan(0.35)                                   # state at 0.29: 60 ms old
    assert job.outcome.state_age == pytest.approx(0.06)
    assert cycle.est.x[12] == 0.0                            # spool at the state's time
    tau = cycle.machine.params.hydraulics.spool_time_constant
    assert job.x0[12] == pytest.approx(1.0 - math.exp(-0.05 / tau), rel=0.02)
    out = compute(cycle.pred, job, CFG)
    assert out.time[0] == 0.0 and np.all(np.diff(out.time) > 0)


@pytest.mark.parametrize('stamp, now, expect', [
    (1.000, 1.060, 1.000),     # taken 60 ms late by a busy cycle: applied at its stamp
    (1.000, 1.000, 1.000),
    (1.030, 1.000, 1.030),     # a stamp a little ahead (within future_tolerance)
    (5.000, 1.000, 1.000),     # another clock: the receive time
    (0.000, 1.000, 1.000),     # unstamped (0): the receive time
    (0.500, 1.000, 1.000),     # older than input_timeout: the receive time
])
def test_a_command_is_modelled_at_its_stamp(cycle, stamp, now, expect):
    """The estimator's valve model takes the command when the plant did (its header stamp),
    not when the predictor got round to it; implausible stamps fall back to the receive time."""
    cycle.set_command(0.5, -0.2, int(round(stamp * 1e9)), now)
    hist = cycle.est.commands
    assert hist.changes[-1][0] == pytest.approx(expect)
    assert hist.at(expect + 1e-6) == (0.5, -0.2)


def test_command_times_never_go_back(cycle):
    cycle.set_command(0.5, 0.0, int(1.00e9), 1.02)
    cycle.set_command(0.2, 0.0, int(0.99e9), 1.03)       # stamped before the last one
    times = [c[0] for c in cycle.est.commands.changes]
    assert times == sorted(times) and times[-1] == pytest.approx(1.00)


def test_warning_margin_is_the_held_commands_the_stop_warns_by_its_unload():
    """WARNING's margin criterion reads the hold rollout (the prediction's margin series); a
    margin dip of the stop rollout alone (in min_margin, no unload) is a CAUTION; an unload of
    either warns; without a series the worse of both counts."""
    from tipover_monitor.monitor.codes import CAUTION, WARNING
    from tipover_monitor.settings.schema import with_values

    cfg = with_values(WarningConfig(), {'warning_persist': 0.0})
    t = [0.05 * k for k in range(61)]
    kw = dict(margin_now=0.6, min_margin=0.2, time=t)        # 0.2: the stop rollout's dip
    held_ok = [0.6] * 61
    held_low = [0.6 if x < 1.0 else 0.2 for x in t]
    w = WarningCycle(cfg)
    r = w.on_prediction(_pred(0.0, load_transfer_margin=held_ok, **kw), 0.0)
    assert r.level == CAUTION and r.min_margin_hold == pytest.approx(0.6)
    assert 'command held 0.60' in r.reason
    r = w.on_prediction(_pred(0.04, load_transfer_margin=held_low, **kw), 0.04)
    assert r.level == WARNING and r.min_margin_hold == pytest.approx(0.2)
    w = WarningCycle(cfg)
    r = w.on_prediction(_pred(0.0, load_transfer_margin=held_ok, time_to_unload=2.5,
                              unload_edge=1, **kw), 0.0)
    assert r.level == WARNING                               # the stop unloads an edge
    w = WarningCycle(cfg)
    assert w.on_prediction(_pred(0.0, **kw), 0.0).level == WARNING      # no series


def test_a_warning_from_a_low_current_margin_alone_waits_warning_persist():
    """The estimate's current margin dipping for less than warning_persist is a CAUTION; held
    that long, a WARNING; a margin predicted to fall, an unload, a danger warn at once."""
    from tipover_monitor.monitor import risk as RK
    from tipover_monitor.monitor.codes import CAUTION, DANGER, SAFE, WARNING

    cfg = RK.RiskConfig(warning_persist=0.2, hold_time=0.0)
    low = RK.PredictionSummary(0.2, 0.2, math.nan, False, 0.2)     # low now
    ok = RK.PredictionSummary(0.6, 0.6, math.nan, False, 0.6)
    tr = RK.RiskTracker(cfg)
    levels = [tr.update(s, 0.04 * k) for k, s in enumerate([low, low, low, ok, low, low])]
    assert levels == [CAUTION, CAUTION, CAUTION, SAFE, CAUTION, CAUTION]   # dips: no WARNING
    tr = RK.RiskTracker(cfg)
    levels = [tr.update(low, 0.04 * k) for k in range(8)]
    assert levels[:5] == [CAUTION] * 5 and levels[5:] == [WARNING] * 3      # 0.2 s held
    tr = RK.RiskTracker(cfg)                 # a margin predicted to fall does not wait
    assert tr.update(RK.PredictionSummary(0.5, 0.2, math.nan, False, 0.2), 0.0) == WARNING
    tr = RK.RiskTracker(cfg)                 # an unload or a danger does not wait
    assert tr.update(RK.PredictionSummary(0.3, 0.2, 3.0, False), 0.0) == WARNING
    assert tr.update(RK.PredictionSummary(0.3, 0.0, 0.5, False), 0.04) == DANGER
    tr = RK.RiskTracker(cfg)                 # a failure restarts the wait
    tr.update(low, 0.0)
    tr.fail(RK.STALE, 0.1)
    assert tr.update(low, 0.2) == CAUTION


def test_hold_margin_is_the_series_min_or_the_fallback():
    from tipover_monitor.monitor.risk import hold_margin

    assert hold_margin([0.5, 0.3, 0.4], 0.1) == pytest.approx(0.3)
    assert hold_margin([], 0.07) == pytest.approx(0.07)
    assert hold_margin([math.nan, 0.4], 0.07) == pytest.approx(0.4)
    assert hold_margin([math.nan], 0.07) == pytest.approx(0.07)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.floats(0.0, 1.0),
                          st.one_of(st.just(math.nan), st.floats(0.0, 3.0)), st.booleans()),
                min_size=1, max_size=40),
       st.floats(0.0, 1.0))
def test_the_wait_never_hides_a_warning_below_caution_nor_an_unload(rows, persist) -> None:
    """Whatever the predictions: with a warning_persist, a prediction that is WARNING by its
    margin alone still reads at least CAUTION, and one with an unload or overturn is at least
    what it is without the wait."""
    from tipover_monitor.monitor import risk as RK
    from tipover_monitor.monitor.codes import CAUTION

    cfg = RK.RiskConfig(warning_persist=persist)
    waiting, plain = RK.RiskTracker(cfg), RK.RiskTracker(replace(cfg, warning_persist=0.0))
    for k, (m_now, m_min, m_hold, t_unl, over) in enumerate(rows):
        s = RK.PredictionSummary(m_now, min(m_min, m_hold), t_unl, over, m_hold)
        a, b = waiting.update(s, 0.04 * k), plain.update(s, 0.04 * k)
        raw = RK.raw_level(s, cfg)
        if raw >= RK.WARNING:
            assert a >= CAUTION
        if math.isfinite(t_unl) or over:
            assert a >= raw
        assert b >= raw        # without the wait: never below the raw level
