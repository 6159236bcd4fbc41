# SPDX-License-Identifier: Apache-2.0
"""warning: predictions -> tip-over risk (levels with hysteresis + hold) and directional limits
(the predictor's limit search: the largest admissible command per worsening direction, the
braking profile, soft stop and no-safe-stop flags; tightened at once, relaxed at
``limit_relax_rate`` towards the tightest target of the last ``limit_relax_delay`` s, and only
after a prediction whose own level is at most ``limit_relax_until``).

Subscribes ``tipover/prediction``; publishes ``tipover/risk`` (TipOverRisk) and
``tipover/command_limits`` (CommandLimits), reliable + transient-local, at a fixed ``rate`` and
right after each new prediction (low latency). Fail-safe: no prediction for ``stale_timeout``
s or a prediction reporting stale inputs -> LEVEL_STALE; a failed prediction or none yet ->
LEVEL_UNKNOWN; both with the fail-safe cap (``fail_safe_limit``) intersected with the limits in
force, never SAFE and never looser.

The logic is :class:`tipover_monitor.monitor.warning_cycle.WarningCycle` (shared with
``bag_analyze``).
"""

from __future__ import annotations

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from tipover_msgs.msg import CommandLimits, StabilityPrediction, TipOverRisk

from tipover_monitor.conversions.outcomes import fill_limits, fill_risk, prediction_from_msg
from tipover_monitor.monitor.codes import level_known, level_name
from tipover_monitor.monitor.config import WarningConfig
from tipover_monitor.monitor.outcomes import RiskOutcome
from tipover_monitor.monitor.warning_cycle import WarningCycle
from tipover_monitor.nodes._common import (
    DIAG_ERROR,
    DIAG_OK,
    DIAG_WARN,
    NodeHelp,
    diagnostic,
    latched_qos,
    run_node,
)
from tipover_monitor.nodes.parameters import declare_settings

HELP = NodeHelp('warning', __doc__ or '', [WarningConfig], [
    ('sub', 'tipover/prediction', 'tipover_msgs/StabilityPrediction'),
    ('pub', 'tipover/risk', 'tipover_msgs/TipOverRisk'),
    ('pub', 'tipover/command_limits', 'tipover_msgs/CommandLimits'),
    ('pub', '/diagnostics', 'diagnostic_msgs/DiagnosticArray')])


class WarningNode(Node):
    def __init__(self) -> None:
        super().__init__('warning')
        cfg = declare_settings(self, WarningConfig, apply=self.apply)
        self.cycle = WarningCycle(cfg)
        self.reason = 'no prediction yet'
        self.level_counts: dict[str, int] = {}
        self.pub_risk = self.create_publisher(TipOverRisk, 'tipover/risk', latched_qos())
        self.pub_lim = self.create_publisher(CommandLimits, 'tipover/command_limits',
                                             latched_qos())
        self.pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.create_subscription(StabilityPrediction, 'tipover/prediction', self.on_pred,
                                 QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE))
        self.create_timer(1.0 / cfg.rate, self.on_timer)
        self.create_timer(1.0, self.diag)

    def apply(self, cfg: WarningConfig) -> None:
        self.cycle.apply(cfg)
        self.get_logger().info('parameters changed')

    def now(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def on_pred(self, msg: StabilityPrediction) -> None:
        self.publish(self.cycle.on_prediction(prediction_from_msg(msg), self.now()))

    def on_timer(self) -> None:
        self.publish(self.cycle.on_timer(self.now()))

    def publish(self, r: RiskOutcome) -> None:
        self.level_counts[r.level_name] = self.level_counts.get(r.level_name, 0) + 1
        frame = self.cycle.cfg.base_frame
        self.pub_risk.publish(fill_risk(TipOverRisk(), r, frame))
        self.pub_lim.publish(fill_limits(CommandLimits(), r, frame))
        self.reason = r.reason

    def diag(self) -> None:
        level = self.cycle.risk.level
        lvl = DIAG_ERROR if not level_known(level) else (
            DIAG_WARN if level >= TipOverRisk.LEVEL_WARNING else DIAG_OK)
        self.pub_diag.publish(diagnostic(
            self, 'tipover_monitor: warning', lvl, level_name(level),
            {'reason': self.reason, **self.level_counts}))


def main(args: list[str] | None = None) -> int:
    return run_node(WarningNode, args, HELP)


if __name__ == '__main__':
    raise SystemExit(main())
