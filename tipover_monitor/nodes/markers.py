# SPDX-License-Identifier: Apache-2.0
"""markers: the machine for RViz / Foxglove, as ``visualization_msgs/MarkerArray`` on
``tipover/markers``, and its link transforms on ``/tf``.

The same inputs and the same state model as the operator display (``tipover/risk``,
``tipover/command_limits``, ``tipover/prediction``, ``joint_states``, optionally ``imu``;
``tipover_monitor/display/state.py``): links, support edges, CoM, ZMP and the predicted
lift-off edge, coloured by the risk level. Every marker is in ``fixed_frame`` (default
``base_footprint``) with the kinematics already applied, so the viewer needs no transform;
markers expire after 1 s (a stopped node leaves no stale picture), and without joint data the
node clears them (DELETEALL).

``/tf``: the chain ``fixed_frame`` -> ``base_link`` -> ``boom_link`` -> ``stick_link`` ->
``grapple_link`` as ``tf2_msgs/TFMessage``, published where tf2_msgs is installed
(``publish_tf:=auto``; every standard ROS 2 install has it). These wheels have no tf2_msgs:
here the node says so once and publishes the markers alone. On a standard install
``robot_state_publisher`` with a URDF of the machine is the other way to get the same frames
from ``joint_states`` (then run this node with ``publish_tf:=never``).
"""

from __future__ import annotations

from typing import Any

from rclpy.node import Node

from tipover_monitor.display import marker_specs as MS
from tipover_monitor.display.ros_inputs import input_state
from tipover_monitor.display.settings import MarkerSettings
from tipover_monitor.model.machine_file import MachineFileError
from tipover_monitor.nodes import parameters as PR
from tipover_monitor.nodes._common import ConfigError, NodeHelp, run_node

HELP = NodeHelp('markers', __doc__ or '', [MarkerSettings], [
    ('sub', 'tipover/risk', 'tipover_msgs/TipOverRisk'),
    ('sub', 'tipover/prediction', 'tipover_msgs/StabilityPrediction'),
    ('sub', 'joint_states', 'sensor_msgs/JointState'),
    ('pub', 'tipover/markers', 'visualization_msgs/MarkerArray'),
    ('pub', '/tf', 'tf2_msgs/TFMessage (where tf2_msgs is installed)')])

CHART_POINTS = 2      # the markers use no predicted series


def tf_message_type() -> Any:
    """``tf2_msgs.msg.TFMessage``, or None where tf2_msgs is not installed."""
    try:
        from tf2_msgs.msg import TFMessage
    except ImportError:
        return None
    return TFMessage


class MarkersNode(Node):
    def __init__(self) -> None:
        super().__init__('markers')
        try:
            from visualization_msgs.msg import Marker, MarkerArray
        except ImportError as exc:
            raise ConfigError('visualization_msgs is not installed (PyPI: '
                              'ros-jazzy-visualization-msgs)') from exc

        s: MarkerSettings = PR.declare_settings(self, MarkerSettings, apply=self.apply)
        self.settings = s
        try:
            self.state = input_state(self, s.inputs, CHART_POINTS)
        except MachineFileError as exc:
            raise ConfigError(f'machine_file: {exc}') from exc
        self.Marker, self.MarkerArray = Marker, MarkerArray
        self.kinds = {'line_strip': Marker.LINE_STRIP, 'line_list': Marker.LINE_LIST,
                      'sphere': Marker.SPHERE, 'arrow': Marker.ARROW,
                      'text': Marker.TEXT_VIEW_FACING}
        self.pub = self.create_publisher(MarkerArray, 'tipover/markers', 10)
        self.TFMessage = None if s.publish_tf == 'never' else tf_message_type()
        if s.publish_tf == 'always' and self.TFMessage is None:
            raise ConfigError('publish_tf:=always, but tf2_msgs is not installed')
        self.pub_tf = None
        if self.TFMessage is not None:
            self.pub_tf = self.create_publisher(self.TFMessage, '/tf', 100)
        elif s.publish_tf == 'auto':
            self.get_logger().info('tf2_msgs is not installed: /tf not published (markers are '
                                   f'in {s.fixed_frame} and need none)')
        self.cleared = False
        self.create_timer(1.0 / s.rate, self.on_timer)

    def apply(self, s: MarkerSettings) -> None:
        self.settings = s
        self.state.set_timeout(s.inputs.no_data_timeout)

    def on_timer(self) -> None:
        snap = self.state.snapshot()
        specs = MS.scene_markers(snap)
        stamp = self.get_clock().now().to_msg()
        arr = self.MarkerArray()
        if not specs:
            if not self.cleared:
                arr.markers = [self.Marker(action=self.Marker.DELETEALL)]
                self.pub.publish(arr)
                self.cleared = True
            return
        self.cleared = False
        arr.markers = [self.marker(sp, stamp) for sp in specs]
        self.pub.publish(arr)
        if self.pub_tf is not None:
            self.publish_tf(MS.link_transforms(snap, self.settings.fixed_frame,
                                               self.settings.frame_prefix), stamp)

    def marker(self, sp: MS.MarkerSpec, stamp: Any) -> Any:
        from geometry_msgs.msg import Point

        m = self.Marker()
        m.header.stamp = stamp
        m.header.frame_id = self.settings.fixed_frame
        m.ns, m.id, m.type, m.action = sp.ns, sp.id, self.kinds[sp.kind], self.Marker.ADD
        m.pose.position.x, m.pose.position.y, m.pose.position.z = sp.position
        m.pose.orientation.w = 1.0
        m.scale.x, m.scale.y, m.scale.z = sp.scale
        m.color.r, m.color.g, m.color.b, m.color.a = sp.rgba
        m.points = [Point(x=p[0], y=p[1], z=p[2]) for p in sp.points]
        m.text = sp.text
        m.lifetime.sec = int(MS.LIFETIME)
        m.lifetime.nanosec = int((MS.LIFETIME % 1.0) * 1e9)
        m.frame_locked = False
        return m

    def publish_tf(self, transforms: list[MS.TransformSpec], stamp: Any) -> None:
        from geometry_msgs.msg import TransformStamped

        msgs = []
        for t in transforms:
            ts = TransformStamped()
            ts.header.stamp = stamp
            ts.header.frame_id, ts.child_frame_id = t.parent, t.child
            tr, rq = ts.transform.translation, ts.transform.rotation
            tr.x, tr.y, tr.z = t.translation
            rq.x, rq.y, rq.z, rq.w = t.rotation
            msgs.append(ts)
        assert self.pub_tf is not None and self.TFMessage is not None
        self.pub_tf.publish(self.TFMessage(transforms=msgs))


def main(args: list[str] | None = None) -> int:
    return run_node(MarkersNode, args, HELP)


if __name__ == '__main__':
    raise SystemExit(main())
