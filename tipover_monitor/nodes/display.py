# SPDX-License-Identifier: Apache-2.0
"""display: the operator display, a web page in the style of a load-moment indicator.

Serves ``http://127.0.0.1:8080/`` by default (``bind_address``, ``port``): the risk level and
bar, time to lift-off and edge, a side view of the machine from the live joint states (support
edges, CoM, ZMP against the support line), the predicted margin, the command limits with their
reasons and the payload estimate, pushed ``update_rate`` times a second (server-sent events;
the page reconnects by itself). ``/api/state`` gives the same state as JSON. Inputs that stop
for ``no_data_timeout`` show as STALE / NO DATA, never as their last value.

Subscribes ``tipover/risk``, ``tipover/command_limits``, ``tipover/prediction``,
``joint_states`` (and ``imu`` with ``pitch_source:=imu``). A web server that cannot bind its
address/port ends the node with exit code 2 and the reason.

The web server (aiohttp) runs on a thread of its own; rclpy's executor spins in the main
thread; the state crosses between them under one lock (``tipover_monitor/display/state.py``).
"""

from __future__ import annotations

import ipaddress

from rclpy.node import Node

from tipover_monitor.display.ros_inputs import input_state
from tipover_monitor.display.server import DisplayServer, DisplayServerError
from tipover_monitor.display.settings import DisplaySettings
from tipover_monitor.model.machine_file import MachineFileError
from tipover_monitor.nodes import parameters as PR
from tipover_monitor.nodes._common import ConfigError, NodeHelp, run_node

HELP = NodeHelp('display', __doc__ or '', [DisplaySettings], [
    ('sub', 'tipover/risk', 'tipover_msgs/TipOverRisk'),
    ('sub', 'tipover/command_limits', 'tipover_msgs/CommandLimits'),
    ('sub', 'tipover/prediction', 'tipover_msgs/StabilityPrediction'),
    ('sub', 'joint_states', 'sensor_msgs/JointState'),
    ('sub', 'imu', 'sensor_msgs/Imu (with pitch_source:=imu)')])


class DisplayNode(Node):
    def __init__(self) -> None:
        super().__init__('display')
        self.server: DisplayServer | None = None
        s: DisplaySettings = PR.declare_settings(self, DisplaySettings, apply=self.apply)
        self.settings = s
        try:
            self.state = input_state(self, s.inputs, s.chart_points)
        except MachineFileError as exc:
            raise ConfigError(f'machine_file: {exc}') from exc
        if not ipaddress.ip_address(s.bind_address).is_loopback:
            self.get_logger().warning(f'bind_address {s.bind_address} is not loopback: the '
                                      'display is reachable from that network')
        server = DisplayServer(self.state.snapshot, s.bind_address, s.port, s.update_rate,
                               log_error=self.get_logger().error)
        try:
            url = server.start()
        except DisplayServerError as exc:
            raise ConfigError(str(exc)) from exc
        self.server = server
        self.get_logger().info(f'serving the operator display on {url} '
                               f'(state as JSON: {url}api/state)')
        print(f'display: serving {url}', flush=True)

    def apply(self, s: DisplaySettings) -> None:
        self.settings = s
        self.state.set_timeout(s.inputs.no_data_timeout)

    def destroy_node(self) -> None:
        if self.server is not None:
            self.server.stop()
            self.server = None
        super().destroy_node()


def main(args: list[str] | None = None) -> int:
    return run_node(DisplayNode, args, HELP)


if __name__ == '__main__':
    raise SystemExit(main())
