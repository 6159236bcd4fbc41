# SPDX-License-Identifier: Apache-2.0
"""limiter: the example controller side. Clips ``operator/valve_cmd`` to the latest valid
``tipover/command_limits`` and republishes on ``valve_cmd``, applying the limits' braking
profile exactly as the predictor's rollouts assumed it (a cut falls at ``brake_rate``; with
``soft_stop`` the operator's own releases and reversals too: ``monitor/braking.py``); logs each
intervention (start and end of each clipped or shaped stretch per actuator, and the start of a
"no safe stop" stretch) and reports on ``/diagnostics``.

Limits that break their contract (NaN, outside [-1, 1], min > 0 or max < 0, a STALE/UNKNOWN
level) or none for ``limits_timeout`` s -> the fail-safe cap intersected with the last valid
limits (never looser). The output never exceeds or reverses the operator's command. The logic
is :mod:`tipover_monitor.monitor.limiter`.
"""

from __future__ import annotations

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from tipover_msgs.msg import CommandLimits, ValveCommand

from tipover_monitor.conversions.inputs import validate_valve_command
from tipover_monitor.conversions.outcomes import limits_from_msg, limits_problem
from tipover_monitor.monitor.limiter import CommandLimiter, LimiterConfig
from tipover_monitor.nodes._common import (
    DIAG_ERROR,
    DIAG_OK,
    DIAG_WARN,
    NodeHelp,
    command_qos,
    diagnostic,
    latched_qos,
    run_node,
)
from tipover_monitor.nodes.parameters import declare_settings

LOG_THROTTLE = 1.0

HELP = NodeHelp('limiter', __doc__ or '', [LimiterConfig], [
    ('sub', 'operator/valve_cmd', 'tipover_msgs/ValveCommand'),
    ('sub', 'tipover/command_limits', 'tipover_msgs/CommandLimits'),
    ('pub', 'valve_cmd', 'tipover_msgs/ValveCommand'),
    ('pub', '/diagnostics', 'diagnostic_msgs/DiagnosticArray')])


class LimiterNode(Node):
    def __init__(self) -> None:
        super().__init__('limiter')
        cfg = declare_settings(self, LimiterConfig, apply=self.apply)
        self.core = CommandLimiter(cfg)
        self.clipping = [False, False]
        self.interventions = 0
        self.rejected_commands = 0
        self.fail_safe_active = False
        self.no_safe_stop = False
        self.soft_stops = 0
        self.pub = self.create_publisher(ValveCommand, 'valve_cmd', command_qos())
        self.pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.create_subscription(ValveCommand, 'operator/valve_cmd', self.on_cmd, command_qos())
        self.create_subscription(CommandLimits, 'tipover/command_limits', self.on_lim,
                                 latched_qos())
        self.create_timer(1.0, self.diag)

    def apply(self, cfg: LimiterConfig) -> None:
        self.core.cfg = cfg

    def now(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def on_lim(self, msg: CommandLimits) -> None:
        problem = limits_problem(msg)
        self.core.on_limits(None if problem else limits_from_msg(msg), problem, self.now())
        if problem:
            self.get_logger().error(f'tipover/command_limits: {problem}; fail-safe',
                                    throttle_duration_sec=LOG_THROTTLE)

    def on_cmd(self, msg: ValveCommand) -> None:
        err = validate_valve_command(msg.boom, msg.stick, msg.swing,
                                     ValveCommand.SWING_LOCKED_TOLERANCE)
        if err is not None:
            self.rejected_commands += 1
            self.get_logger().error(f'operator command rejected: {err}',
                                    throttle_duration_sec=LOG_THROTTLE)
            return
        raw = (float(msg.boom), float(msg.stick))
        out, lim = self.core.apply(raw, self.now())
        self.fail_safe_active = self.core.limits_now(self.now())[1]
        if lim.no_safe_stop and not self.no_safe_stop:
            self.get_logger().error('no safe stop predicted: least harmful braking at '
                                    f'{lim.brake_rate:.2f}/s')
        self.no_safe_stop = lim.no_safe_stop
        for i, name in enumerate(('boom', 'stick')):
            clipped = abs(out[i] - raw[i]) > 1e-9
            if clipped and not self.clipping[i]:
                self.interventions += 1
                shaped = abs(out[i]) > abs(raw[i]) or out[i] * raw[i] < 0.0
                self.soft_stops += shaped
                soft = lim.shapes_rise(i, raw[i]) and abs(out[i]) < abs(raw[i])
                what = (f'soft stop at {lim.brake_rate:.2f}/s' if shaped else
                        f'soft start at {lim.rise_rate:.2f}/s' if soft else lim.reasons[i])
                self.get_logger().warning(
                    f'limiting {name}: {raw[i]:+.2f} -> {out[i]:+.2f} ({what})')
            elif not clipped and self.clipping[i]:
                self.get_logger().info(f'{name} no longer limited')
            self.clipping[i] = clipped
        o = ValveCommand()
        o.header = msg.header
        o.boom, o.stick, o.swing = out[0], out[1], 0.0
        self.pub.publish(o)

    def diag(self) -> None:
        lim, fail_safe = self.core.limits_now(self.now())
        lvl, text = ((DIAG_ERROR, 'fail-safe: ' + (lim.reasons[0] or 'no valid limits'))
                     if fail_safe else
                     (DIAG_WARN, 'limiting') if any(self.clipping) else (DIAG_OK, 'ok'))
        self.pub_diag.publish(diagnostic(self, 'tipover_monitor: limiter', lvl, text, {
            'interventions': self.interventions, 'soft_stops': self.soft_stops,
            'invalid_limits': self.core.n_invalid,
            'rejected_commands': self.rejected_commands,
            'brake_rate': f'{lim.brake_rate:.2f}', 'soft_stop': str(lim.soft_stop),
            'no_safe_stop': str(lim.no_safe_stop),
            'soft_start': f'{lim.soft_start:04b} (stick in/out, boom down/up)',
            'rise_rate': f'{lim.rise_rate:.2f}',
            'boom_limits': f'[{lim.lo[0]:+.2f}, {lim.hi[0]:+.2f}]',
            'stick_limits': f'[{lim.lo[1]:+.2f}, {lim.hi[1]:+.2f}]'}))


def main(args: list[str] | None = None) -> int:
    return run_node(LimiterNode, args, HELP)


if __name__ == '__main__':
    raise SystemExit(main())
