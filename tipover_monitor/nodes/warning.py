# SPDX-License-Identifier: Apache-2.0
"""warning: predictions -> tip-over risk (levels with hysteresis + hold) and directional limits.

Subscribes ``tipover/prediction``; publishes ``tipover/risk`` (TipOverRisk) and
``tipover/command_limits`` (CommandLimits), reliable + transient-local, at a fixed ``rate`` and
additionally right after each new prediction (low latency). Fail-safe: no prediction for
``stale_timeout`` s or a prediction reporting stale inputs -> LEVEL_STALE; a failed prediction
or none yet -> LEVEL_UNKNOWN; both with conservative limits (``fail_safe_limit``), never SAFE.

The logic is :class:`tipover_monitor.monitor.cycle.WarningCycle` (shared with ``bag_analyze``).
"""

from __future__ import annotations

from tipover_monitor import conversions as CV
from tipover_monitor.monitor import limits as LM
from tipover_monitor.monitor import risk as RK
from tipover_monitor.monitor.cycle import WarningConfig, WarningCycle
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
                self.cycle = WarningCycle(WarningConfig(self.stale_timeout, rc, lc))
            except ValueError as exc:
                raise ConfigError(str(exc)) from exc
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
            self.publish(self.cycle.on_prediction(CV.prediction_from_msg(msg), self.now()))

        def on_timer(self) -> None:
            self.publish(self.cycle.on_timer(self.now()))

        def publish(self, r) -> None:
            TipOverRisk, CommandLimits = self.msgs
            self.level_counts[r.level_name] = self.level_counts.get(r.level_name, 0) + 1
            self.pub_risk.publish(CV.fill_risk(TipOverRisk(), r, self.frame))
            self.pub_lim.publish(CV.fill_limits(CommandLimits(), r, self.frame))
            self.reason = r.reason

        def diag(self) -> None:
            lvl = 0 if self.cycle.risk.level not in (RK.STALE, RK.UNKNOWN) else 1
            self.pub_diag.publish(diagnostic(
                self, 'tipover_monitor: warning', lvl, RK.NAMES[self.cycle.risk.level],
                {'reason': self.reason, **self.level_counts}))

    return WarningNode()


def main(args: list[str] | None = None) -> int:
    return run_node(make_node, args)


if __name__ == '__main__':
    raise SystemExit(main())
