# SPDX-License-Identifier: Apache-2.0
"""limiter: example controller side. Clips ``operator/valve_cmd`` to the latest
``tipover/command_limits`` and republishes on ``valve_cmd``; logs each intervention (start and
end of each clipped stretch per actuator). Without limits for ``limits_timeout`` s it applies
``fail_safe_limit`` to every direction."""

from __future__ import annotations

import math

from tipover_monitor import conversions as CV
from tipover_monitor.nodes._common import command_qos, declare, latched_qos, run_node


def soft_limit(applied: float, target: float, raw: float, max_cut: float) -> float:
    """The command to send: ``target`` (the operator command clipped to the limits), except
    that when the limit cuts a command that was flowing (same sign as the operator's), it
    falls towards ``target`` by at most ``max_cut`` per call: a soft stop."""
    clipped = abs(target - raw) > 1e-12
    if not clipped or abs(target) >= abs(applied) or raw * applied <= 0.0:
        return target
    step = min(abs(applied - target), max_cut)
    return applied - math.copysign(step, applied - target)


def make_node():
    from rclpy.node import Node
    from tipover_msgs.msg import CommandLimits, ValveCommand

    class Limiter(Node):
        def __init__(self) -> None:
            super().__init__('limiter')
            self.limits_timeout = declare(self, 'limits_timeout', 0.5, 'Limits older than this '
                                          'are replaced by the fail-safe cap (s)', lo=0.05,
                                          hi=10.0)
            self.fail_safe = declare(self, 'fail_safe_limit', 0.2, '|command| cap without '
                                     'fresh limits', lo=0.0, hi=1.0)
            self.cut_rate = declare(self, 'cut_rate', 3.0, 'Fastest reduction of a limited '
                                    'command (1/s): a soft stop instead of snapping the spool '
                                    'shut, whose deceleration transient itself rocks the base',
                                    lo=0.5, hi=1000.0)
            self.applied = [0.0, 0.0]
            self.t_last = None
            self.lim = None
            self.lim_rx = -math.inf
            self.clipping = [False, False]
            self.interventions = 0
            self.pub = self.create_publisher(ValveCommand, 'valve_cmd', command_qos())
            self.create_subscription(ValveCommand, 'operator/valve_cmd', self.on_cmd,
                                     command_qos())
            self.create_subscription(CommandLimits, 'tipover/command_limits', self.on_lim,
                                     latched_qos())

        def now(self) -> float:
            return self.get_clock().now().nanoseconds * 1e-9

        def on_lim(self, msg) -> None:
            self.lim = msg
            self.lim_rx = self.now()

        def on_cmd(self, msg) -> None:
            err = CV.validate_valve_command(msg.boom, msg.stick, msg.swing,
                                            ValveCommand.SWING_LOCKED_TOLERANCE)
            if err is not None:
                self.get_logger().error(f'operator command rejected: {err}')
                return
            if self.lim is None or self.now() - self.lim_rx > self.limits_timeout:
                c = self.fail_safe
                lo, hi = (-c, -c), (c, c)
                why = ('no fresh limits', 'no fresh limits')
            else:
                m = self.lim
                lo, hi = (m.boom_min, m.stick_min), (m.boom_max, m.stick_max)
                why = (m.boom_reason, m.stick_reason)
            raw = (msg.boom, msg.stick)
            target = [min(max(raw[i], lo[i]), hi[i]) for i in (0, 1)]
            now = self.now()
            dt = 0.0 if self.t_last is None else max(0.0, now - self.t_last)
            self.t_last = now
            out = [soft_limit(self.applied[i], target[i], raw[i], self.cut_rate * dt)
                   for i in (0, 1)]
            self.applied = out
            for i, name in enumerate(('boom', 'stick')):
                clipped = abs(out[i] - raw[i]) > 1e-9
                if clipped and not self.clipping[i]:
                    self.interventions += 1
                    self.get_logger().warning(
                        f'limiting {name}: {raw[i]:+.2f} -> {out[i]:+.2f} ({why[i]})')
                elif not clipped and self.clipping[i]:
                    self.get_logger().info(f'{name} no longer limited')
                self.clipping[i] = clipped
            o = ValveCommand()
            o.header = msg.header
            o.boom, o.stick, o.swing = float(out[0]), float(out[1]), 0.0
            self.pub.publish(o)

    return Limiter()


def main(args: list[str] | None = None) -> int:
    return run_node(make_node, args)


if __name__ == '__main__':
    raise SystemExit(main())
