# SPDX-License-Identifier: Apache-2.0
"""The warning node's logic, ROS-free: predictions -> risk level (hysteresis + hold) and
directional limits; STALE/UNKNOWN on missing, stale or failed predictions, with fail-safe
limits intersected with the ones in force (never looser).

Call :meth:`WarningCycle.on_prediction` for each prediction received and
:meth:`WarningCycle.on_timer` on the fixed-rate timer; each returns what to publish.
"""

from __future__ import annotations

import dataclasses
import math

from tipover_monitor.monitor import limits as LM
from tipover_monitor.monitor import risk as RK
from tipover_monitor.monitor.codes import (
    EDGE_NAMES,
    EDGE_NONE,
    STALE,
    STATUS_NO_STATE,
    STATUS_OK,
    STATUS_STALE_INPUT,
    UNKNOWN,
)
from tipover_monitor.monitor.config import WarningConfig
from tipover_monitor.monitor.outcomes import PredictionOutcome, RiskOutcome


class WarningCycle:
    def __init__(self, cfg: WarningConfig) -> None:
        self.cfg = cfg
        self.risk = RK.RiskTracker(cfg.risk)
        self.lims = LM.LimitTracker(cfg.limits)
        self.last_pred: PredictionOutcome | None = None
        self.last_rx = -math.inf

    def apply(self, cfg: WarningConfig) -> None:
        """New run-time settings: they hold from the next evaluation on."""
        self.cfg = cfg
        self.risk.cfg = cfg.risk
        self.lims.cfg = cfg.limits

    def on_prediction(self, p: PredictionOutcome, now: float) -> RiskOutcome:
        self.last_pred = p
        self.last_rx = now
        return self.evaluate(now, fresh=True)

    def on_timer(self, now: float) -> RiskOutcome:
        return self.evaluate(now, fresh=False)

    def _failure(self, p: PredictionOutcome | None, now: float) -> tuple[int, str] | None:
        if p is None:
            return UNKNOWN, 'no prediction received yet'
        if now - self.last_rx > self.cfg.stale_timeout:
            return STALE, f'no prediction for {now - self.last_rx:.2f} s'
        if p.status in (STATUS_STALE_INPUT, STATUS_NO_STATE):
            return STALE, f'predictor: {p.status_detail}'
        if p.status != STATUS_OK:
            return UNKNOWN, f'prediction failed: {p.status_detail}'
        if not (math.isfinite(p.margin_now) and math.isfinite(p.min_margin)):
            return UNKNOWN, 'prediction without finite margins'
        return None

    def evaluate(self, now: float, fresh: bool) -> RiskOutcome:
        p = self.last_pred
        fail = self._failure(p, now)
        if fail is not None:
            level = self.risk.fail(fail[0], now)
            r = RiskOutcome(now, level, fail[1], self.lims.fail_safe(now, fail[1]))
        else:
            assert p is not None
            hold = RK.hold_margin(p.load_transfer_margin, p.min_margin)
            s = RK.PredictionSummary(p.margin_now, p.min_margin, p.time_to_unload, p.overturn,
                                     hold)
            # the limits relax on the worse of hold and stop, as they always have
            s_all = dataclasses.replace(s, min_margin_hold=math.nan)
            level = self.risk.update(s, now)
            if p.unload_predicted:
                reason = (f'{EDGE_NAMES[p.unload_edge]} edge unloads in '
                          f'{p.time_to_unload:.2f} s')
            else:
                reason = f'min predicted margin {p.min_margin:.2f} (command held {hold:.2f})'
            tgt = LM.target_limits(p.what_ifs)
            if tgt.no_safe_stop:
                reason += '; no safe stop predicted'
            relax = self.lims.relaxes_at(RK.raw_level(s_all, self.cfg.risk))
            lim = (self.lims.update(tgt, now, relax) if fresh
                   else self.lims.current.copy())
            edge = p.unload_edge if p.unload_edge != EDGE_NONE else p.lift_off_edge
            r = RiskOutcome(now, level, reason, lim, risk=RK.risk_score(s, p.horizon),
                            margin_now=p.margin_now, min_margin_predicted=p.min_margin,
                            min_margin_hold=hold,
                            time_to_unload=p.time_to_unload,
                            lift_off_predicted=p.lift_off_predicted,
                            time_to_lift_off=p.time_to_lift_off, edge=edge,
                            state_age=p.state_age)
        if p is not None:
            r.payload_estimate = p.payload_estimate
            r.command_stamp_ns = p.command_stamp_ns
        return r
