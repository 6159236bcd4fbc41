# SPDX-License-Identifier: Apache-2.0
"""warning: predictions -> tip-over risk (levels with hysteresis + hold) and directional limits.

Subscribes ``tipover/prediction``; publishes ``tipover/risk`` (TipOverRisk) and
``tipover/command_limits`` (CommandLimits), reliable + transient-local, at a fixed ``rate`` and
additionally right after each new prediction (low latency). Fail-safe: no prediction for
``stale_timeout`` s or a prediction reporting stale inputs -> LEVEL_STALE; a failed prediction
or none yet -> LEVEL_UNKNOWN; both with conservative limits (``fail_safe_limit``), never SAFE.
"""

from __future__ import annotations

import math

from tipover_monitor.monitor import limits as LM
from tipover_monitor.monitor import risk as RK
from tipover_monitor.nodes._common import ConfigError, declare, diagnostic, latched_qos, run_node


def make_node():
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.node import Node
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from tipover_msgs.msg import CommandLimits, StabilityPrediction, TipOverRisk

    SP = StabilityPrediction

    class WarningNode(Node):
        def __init__(self) -> None:
            super().__init__('warning')
            self.rate = declare(self, 'rate', 20.0, 'Fixed publish rate (Hz)', lo=1.0, hi=200.0,
                                read_only=True)
            self.stale_timeout = declare(self, 'stale_timeout', 0.3, 'No prediction for this '
                                         'long -> STALE (s)', lo=0.05, hi=10.0)
            d = RK.RiskConfig()
            rc = RK.RiskConfig(
                caution_margin=declare(self, 'caution_margin', d.caution_margin,
                                       'Min predicted margin below which CAUTION', lo=0.0, hi=1.0),
                warning_margin=declare(self, 'warning_margin', d.warning_margin,
                                       'Min predicted margin below which WARNING', lo=0.0, hi=1.0),
                tipping_margin=declare(self, 'tipping_margin', d.tipping_margin,
                                       'Current margin at or below which TIPPING', lo=0.0, hi=1.0),
                danger_time=declare(self, 'danger_time', d.danger_time,
                                    'Unload predicted within this -> DANGER (s)', lo=0.05,
                                    hi=10.0),
                margin_hysteresis=declare(self, 'margin_hysteresis', d.margin_hysteresis,
                                          'Margin hysteresis for lowering a level', lo=0.0,
                                          hi=0.5),
                time_hysteresis=declare(self, 'time_hysteresis', d.time_hysteresis,
                                        'Time hysteresis for lowering a level (s)', lo=0.0,
                                        hi=5.0),
                hold_time=declare(self, 'hold_time', d.hold_time,
                                  'Minimum time a level is held before it may drop (s)', lo=0.0,
                                  hi=10.0))
            ld = LM.LimitConfig()
            lc = LM.LimitConfig(
                safe_margin=declare(self, 'limit_safe_margin', ld.safe_margin,
                                    'What-if variant counts as safe above this min margin',
                                    lo=0.0, hi=1.0),
                relax_rate=declare(self, 'limit_relax_rate', ld.relax_rate,
                                   'Rate at which limits relax while safe (1/s)', lo=0.01,
                                   hi=100.0),
                fail_safe_limit=declare(self, 'fail_safe_limit', ld.fail_safe_limit,
                                        '|command| cap when stale/unknown', lo=0.0, hi=1.0))
            self.frame = declare(self, 'base_frame', 'base_link', 'Frame id of the outputs')
            try:
                self.risk = RK.RiskTracker(rc)
                self.lims = LM.LimitTracker(lc)
            except ValueError as exc:
                raise ConfigError(str(exc)) from exc
            self.last_pred = None
            self.last_rx = -math.inf
            self.reason = 'no prediction yet'
            self.level_counts: dict[str, int] = {}
            self.pub_risk = self.create_publisher(TipOverRisk, 'tipover/risk', latched_qos())
            self.pub_lim = self.create_publisher(CommandLimits, 'tipover/command_limits',
                                                 latched_qos())
            self.pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
            self.create_subscription(SP, 'tipover/prediction', self.on_pred,
                                     QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE))
            self.create_timer(1.0 / self.rate, self.on_timer)
            self.create_timer(1.0, self.diag)
            self.msgs = (TipOverRisk, CommandLimits)

        def now(self) -> float:
            return self.get_clock().now().nanoseconds * 1e-9

        def on_pred(self, msg) -> None:
            self.last_pred = msg
            self.last_rx = self.now()
            self.evaluate(fresh=True)

        def on_timer(self) -> None:
            self.evaluate(fresh=False)

        def evaluate(self, fresh: bool) -> None:
            TipOverRisk, CommandLimits = self.msgs
            now = self.now()
            p = self.last_pred
            r = TipOverRisk()
            r.header.stamp = self.get_clock().now().to_msg()
            r.header.frame_id = self.frame
            r.time_to_lift_off = math.nan
            r.margin_now = r.min_margin_predicted = math.nan
            r.risk = 1.0
            fail = None
            if p is None:
                fail = (RK.UNKNOWN, 'no prediction received yet')
            elif now - self.last_rx > self.stale_timeout:
                fail = (RK.STALE, f'no prediction for {now - self.last_rx:.2f} s')
            elif p.status in (SP.STATUS_STALE_INPUT, SP.STATUS_NO_STATE):
                fail = (RK.STALE, f'predictor: {p.status_detail}')
            elif p.status != SP.STATUS_OK:
                fail = (RK.UNKNOWN, f'prediction failed: {p.status_detail}')
            if p is not None:
                r.payload_estimate = p.payload_estimate
                r.command_stamp = p.command_stamp
            if fail is not None:
                level = self.risk.fail(fail[0], now)
                r.reason = fail[1]
                lim = self.lims.fail_safe(now, fail[1])
            else:
                s = RK.PredictionSummary(p.margin_now, p.min_margin, p.time_to_lift_off,
                                         p.status_detail == 'overturned')
                level = self.risk.update(s, now)
                r.risk = RK.risk_score(s, p.horizon)
                r.margin_now = p.margin_now
                r.min_margin_predicted = p.min_margin
                r.lift_off_predicted = p.lift_off_predicted
                r.time_to_lift_off = p.time_to_lift_off
                r.edge = p.lift_off_edge
                r.reason = (f'edge {"rear" if p.lift_off_edge == 1 else "front"} unloads in '
                            f'{p.time_to_lift_off:.2f} s' if p.lift_off_predicted else
                            f'min predicted margin {p.min_margin:.2f}')
                variants = [LM.Variant(w.actuator, w.direction, w.scale, w.min_margin,
                                       w.time_to_lift_off) for w in p.what_ifs]
                tgt, safe = LM.target_limits((p.command_boom, p.command_stick), p.min_margin,
                                             p.time_to_lift_off, variants, self.lims.cfg)
                lim = self.lims.update(tgt, safe, now) if fresh else self.lims.current.copy()
            r.level = level
            r.level_name = RK.NAMES[level]
            self.level_counts[r.level_name] = self.level_counts.get(r.level_name, 0) + 1
            c = CommandLimits()
            c.header = r.header
            c.boom_min, c.stick_min = lim.lo
            c.boom_max, c.stick_max = lim.hi
            c.boom_reason, c.stick_reason = lim.reasons
            c.level = level
            self.pub_risk.publish(r)
            self.pub_lim.publish(c)
            self.reason = r.reason

        def diag(self) -> None:
            lvl = 0 if self.risk.level not in (RK.STALE, RK.UNKNOWN) else 1
            self.pub_diag.publish(diagnostic(
                self, 'tipover_monitor: warning', lvl, RK.NAMES[self.risk.level],
                {'reason': self.reason, **self.level_counts}))

    return WarningNode()


def main(args: list[str] | None = None) -> int:
    return run_node(make_node, args)


if __name__ == '__main__':
    raise SystemExit(main())
