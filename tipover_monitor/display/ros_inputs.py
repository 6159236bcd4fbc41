# SPDX-License-Identifier: Apache-2.0
"""The subscriptions of the display and markers nodes, feeding a :class:`DisplayState`.

Topics (relative, remappable): ``tipover/risk`` (TipOverRisk), ``tipover/command_limits``
(CommandLimits), ``tipover/prediction`` (StabilityPrediction), ``joint_states``
(sensor_msgs/JointState) and, with ``pitch_source:=imu``, ``imu`` (sensor_msgs/Imu).

QoS: risk and limits are *reliable + volatile*: compatible with the warning node's reliable +
transient-local publishers, but without their history, so a display started after the warning
node died does not take the last latched risk for a live one. Prediction, joints and IMU are
best effort, depth 1 (the display only ever shows the latest; best effort matches reliable and
best-effort publishers alike).

The base pitch source is pluggable: the ``pitch_source`` setting (``settings.PITCH_SOURCES``)
picks what feeds :meth:`DisplayState.on_pitch`: the prediction's ``pitch[0]`` (default) or the
base IMU; another source is one more entry there and one more subscription here.

Messages that cannot be shown are logged (throttled) and reported on the page; the previous
value then ages like a stopped input.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from tipover_monitor.display import inputs as IN
from tipover_monitor.display.settings import InputSettings
from tipover_monitor.display.state import DisplayState


def _live_qos(reliable: bool) -> Any:
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=5 if reliable else 1,
                      reliability=(ReliabilityPolicy.RELIABLE if reliable
                                   else ReliabilityPolicy.BEST_EFFORT),
                      durability=DurabilityPolicy.VOLATILE)


def _guarded(node: Any, state: DisplayState, kind: str,
             handle: Callable[[Any], None]) -> Callable[[Any], None]:
    def callback(msg: Any) -> None:
        try:
            handle(msg)
        except ValueError as exc:
            state.on_error(kind, str(exc))
            node.get_logger().warning(f'{kind}: {exc}', throttle_duration_sec=5.0)
    return callback


def subscribe_inputs(node: Any, state: DisplayState, settings: InputSettings,
                     max_points: int) -> None:
    """Create the subscriptions on ``node``; callbacks run on the node's executor thread."""
    from sensor_msgs.msg import Imu, JointState
    from tipover_msgs.msg import CommandLimits, StabilityPrediction, TipOverRisk

    by_imu = settings.pitch_source == 'imu'

    def on_prediction(msg: Any) -> None:
        p = IN.prediction_from_msg(msg, max_points)
        state.on_prediction(p)
        if not by_imu:
            try:
                state.on_pitch(IN.pitch_from_prediction(p))
            except ValueError as exc:   # no state yet / failed rollout: the pitch ages out
                state.on_error('pitch', str(exc))

    def on_joints(msg: Any) -> None:
        state.on_joints(*IN.joint_angles_from_msg(msg))

    subs = [(TipOverRisk, 'tipover/risk', 'risk', True,
             lambda m: state.on_risk(IN.risk_from_msg(m))),
            (CommandLimits, 'tipover/command_limits', 'limits', True,
             lambda m: state.on_limits(IN.limits_from_msg(m))),
            (StabilityPrediction, 'tipover/prediction', 'prediction', False, on_prediction),
            (JointState, 'joint_states', 'joints', False, on_joints)]
    if by_imu:
        subs.append((Imu, 'imu', 'pitch', False,
                     lambda m: state.on_pitch(IN.pitch_from_imu(m))))
    for msg_type, topic, kind, reliable, handle in subs:
        node.create_subscription(msg_type, topic, _guarded(node, state, kind, handle),
                                 _live_qos(reliable))


def input_state(node: Any, settings: InputSettings, max_points: int) -> DisplayState:
    """The display state of the machine file in ``settings`` (the seed's 215B if none), fed
    by the subscriptions :func:`subscribe_inputs` creates on ``node``. Raises
    ``MachineFileError`` for a machine file that cannot be read."""
    from tipover_monitor.model.machine_file import load_machine_params

    machine = load_machine_params(settings.machine_file or None)
    state = DisplayState(machine, settings.no_data_timeout, settings.pitch_source)
    subscribe_inputs(node, state, settings, max_points)
    return state


__all__ = ['input_state', 'subscribe_inputs']
