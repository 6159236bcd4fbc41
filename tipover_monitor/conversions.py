# SPDX-License-Identifier: Apache-2.0
"""The one place where model state and ROS messages meet (seed frames <-> REP 103).

Seed frame 0 (model, ``tipover_monitor/model/state.py``): q1 skid forward, q2 heave up,
q3 pitch with + raising the front edge B. On topics (REP 103, x forward, y left, z up):

* ``base_odom`` pose (frame ``odom``): position x = q1, z = q2; orientation = rotation about
  y by the ROS pitch ``-q3`` (a positive ROS pitch is nose down);
* ``base_odom`` twist (child frame ``base_link``, REP 105: body axes): the world velocity
  (qd1, 0, qd2) rotated into the body frame, angular y = -qd3;
* ``joint_states``: ``boom`` = q4, ``stick`` = q5 (rad, rad/s), effort = cylinder joint
  torque (N m);
* ``hydraulic_state``: chamber pressures, spools, cylinder lengths/velocities.

``sim/ground_truth`` is a ``std_msgs/Float64MultiArray`` laid out as :data:`GT_FIELDS` (normal
forces ``fn_*`` and LuGre friction forces ``ff_*`` in N, edge lifts above the undeformed spring
line in m, seed heave q2 in m); it is for tests, the demo and the bag report only, never read by
the predictor.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Any

import numpy as np

JOINT_NAMES = ('boom', 'stick')

GT_FIELDS = ('t', 'fn_rear', 'fn_front', 'lift_rear', 'lift_front', 'payload', 'pitch_ros',
             'status', 'u_boom', 'u_stick', 'spool_boom', 'spool_stick', 'skid', 'ff_rear',
             'ff_front', 'heave')
GT = {name: i for i, name in enumerate(GT_FIELDS)}


def seconds_to_stamp(t: float, stamp: Any) -> Any:
    """Fill a builtin_interfaces/Time from seconds; returns it."""
    sec = math.floor(t)
    stamp.sec = int(sec)
    stamp.nanosec = min(int(round((t - sec) * 1e9)), 999_999_999)
    return stamp


def stamp_to_seconds(stamp: Any) -> float:
    return float(stamp.sec) + 1e-9 * float(stamp.nanosec)


def stamp_to_ns(stamp: Any) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def ns_to_stamp(ns: int, stamp: Any) -> Any:
    """Fill a builtin_interfaces/Time from integer nanoseconds (exact); returns it."""
    stamp.sec, stamp.nanosec = divmod(int(ns), 1_000_000_000)
    return stamp


def ros_pitch(q3: float) -> float:
    """Seed q3 (+ raises the front) -> REP 103 pitch about y (+ nose down)."""
    return -q3


def quaternion_from_pitch(pitch: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation by ``pitch`` about y."""
    return (0.0, math.sin(pitch / 2.0), 0.0, math.cos(pitch / 2.0))


def pitch_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Pitch (about y) of a quaternion; exact for pure y rotations."""
    s = 2.0 * (w * y - z * x)
    return math.asin(max(-1.0, min(1.0, s)))


@dataclass
class Measurement:
    """What the machine measures at one instant (seed frames, SI)."""

    stamp: float                 # s
    q: np.ndarray                # (5,)
    qd: np.ndarray               # (5,)
    spool: np.ndarray            # (2,)
    pressures: np.ndarray        # (4,) p_bh, p_br, p_sh, p_sr


# --- model state -> messages (simulator) ---------------------------------------------------

def fill_joint_state(msg: Any, x: np.ndarray, torques: tuple[float, float] | None = None) -> Any:
    msg.name = list(JOINT_NAMES)
    msg.position = [float(x[3]), float(x[4])]
    msg.velocity = [float(x[8]), float(x[9])]
    msg.effort = [] if torques is None else [float(torques[0]), float(torques[1])]
    return msg


def fill_odometry(msg: Any, x: np.ndarray) -> Any:
    pitch = ros_pitch(float(x[2]))
    p = msg.pose.pose
    p.position.x, p.position.y, p.position.z = float(x[0]), 0.0, float(x[1])
    qx, qy, qz, qw = quaternion_from_pitch(pitch)
    p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w = qx, qy, qz, qw
    vx, vz = float(x[5]), float(x[6])
    c, s = math.cos(pitch), math.sin(pitch)
    tw = msg.twist.twist
    # body = R^T world, R = rotation about y by pitch
    tw.linear.x = c * vx - s * vz
    tw.linear.y = 0.0
    tw.linear.z = s * vx + c * vz
    tw.angular.x, tw.angular.y, tw.angular.z = 0.0, -float(x[7]), 0.0
    return msg


def fill_hydraulic_state(msg: Any, x: np.ndarray, lengths: tuple[float, float],
                         velocities: tuple[float, float]) -> Any:
    msg.boom_p_head, msg.boom_p_rod = float(x[14]), float(x[15])
    msg.stick_p_head, msg.stick_p_rod = float(x[16]), float(x[17])
    msg.boom_spool, msg.stick_spool = float(x[12]), float(x[13])
    msg.boom_cylinder_length, msg.stick_cylinder_length = float(lengths[0]), float(lengths[1])
    msg.boom_cylinder_velocity = float(velocities[0])
    msg.stick_cylinder_velocity = float(velocities[1])
    return msg


# --- messages -> measurement (predictor) ---------------------------------------------------

def _finite(*arrays: np.ndarray) -> bool:
    """All elements of these few-element arrays finite (a Python loop beats two numpy
    reductions per array at this size; 100 Hz x 3 streams, and every sample of a bag)."""
    return all(math.isfinite(v) for a in arrays for v in a.tolist())


def joints_from_msg(msg: Any) -> tuple[np.ndarray, np.ndarray]:
    """(q4, q5), (qd4, qd5) from a JointState, by name. Raises ValueError if incomplete."""
    names = list(msg.name)
    try:
        idx = [names.index(n) for n in JOINT_NAMES]
    except ValueError as exc:
        raise ValueError(f'joint_states lacks joints {JOINT_NAMES}: {names}') from exc
    if len(msg.position) < len(names) or len(msg.velocity) < len(names):
        raise ValueError('joint_states: position/velocity shorter than name')
    pos = np.array([msg.position[i] for i in idx], float)
    vel = np.array([msg.velocity[i] for i in idx], float)
    if not _finite(pos, vel):
        raise ValueError('joint_states: non-finite values')
    return pos, vel


def base_from_msg(msg: Any) -> tuple[np.ndarray, np.ndarray]:
    """(q1, q2, q3), (qd1, qd2, qd3) in seed frames from a REP 103 Odometry."""
    p = msg.pose.pose
    o = p.orientation
    pitch = pitch_from_quaternion(o.x, o.y, o.z, o.w)
    tw = msg.twist.twist
    c, s = math.cos(pitch), math.sin(pitch)
    bx, bz = tw.linear.x, tw.linear.z
    vx = c * bx + s * bz          # world = R body
    vz = -s * bx + c * bz
    q = np.array([p.position.x, p.position.z, -pitch], float)
    qd = np.array([vx, vz, -tw.angular.y], float)
    if not _finite(q, qd):
        raise ValueError('base_odom: non-finite values')
    return q, qd


def hydraulics_from_msg(msg: Any) -> tuple[np.ndarray, np.ndarray]:
    """spool (2,), pressures (4,) from a HydraulicState."""
    spool = np.array([msg.boom_spool, msg.stick_spool], float)
    pr = np.array([msg.boom_p_head, msg.boom_p_rod, msg.stick_p_head, msg.stick_p_rod], float)
    if not _finite(spool, pr):
        raise ValueError('hydraulic_state: non-finite values')
    return spool, pr


def validate_valve_command(boom: float, stick: float, swing: float,
                           swing_tolerance: float) -> str | None:
    """None if acceptable, else the reason it is rejected."""
    vals = {'boom': boom, 'stick': stick, 'swing': swing}
    for k, v in vals.items():
        if not math.isfinite(v):
            return f'{k} = {v} is not finite'
        if abs(v) > 1.0:
            return f'{k} = {v} outside [-1, 1]'
    if abs(swing) > swing_tolerance:
        return f'swing = {swing} but swing is locked (planar model)'
    return None


# --- monitor outcomes <-> messages (predictor, warning, offline analyzer) -------------------
# ``msg`` may be an rclpy message or a rosbags message instance (same field names); the
# element factories build a WhatIf of the matching kind.

def fill_prediction(msg: Any, out: Any, frame_id: str, what_if_factory: Any) -> Any:
    """StabilityPrediction from a :class:`~tipover_monitor.monitor.cycle.PredictionOutcome`."""
    seconds_to_stamp(out.stamp, msg.header.stamp)
    msg.header.frame_id = frame_id
    msg.status, msg.status_detail = int(out.status), out.status_detail
    if math.isfinite(out.state_stamp):
        seconds_to_stamp(out.state_stamp, msg.state_stamp)
    if out.command_stamp_ns is not None:
        ns_to_stamp(out.command_stamp_ns, msg.command_stamp)
    msg.command_boom, msg.command_stick = float(out.command[0]), float(out.command[1])
    msg.horizon, msg.sample_period = float(out.horizon), float(out.sample_period)
    msg.payload_estimate, msg.compute_time = float(out.payload_estimate), float(out.compute_time)
    msg.time = list(out.time)
    msg.normal_force_rear = list(out.normal_force_rear)
    msg.normal_force_front = list(out.normal_force_front)
    msg.pitch = [ros_pitch(v) for v in out.q3]
    msg.load_transfer_margin = list(out.load_transfer_margin)
    msg.margin_now, msg.min_margin = float(out.margin_now), float(out.min_margin)
    msg.lift_off_predicted = bool(out.lift_off_predicted)
    msg.time_to_lift_off = float(out.time_to_lift_off)
    msg.lift_off_edge = int(out.lift_off_edge)
    msg.zmp_min, msg.zmp_max = float(out.zmp_min), float(out.zmp_max)
    msg.support_rear, msg.support_front = float(out.support_rear), float(out.support_front)
    wis = []
    for w in out.what_ifs:
        wm = what_if_factory()
        wm.actuator, wm.direction, wm.scale = int(w.actuator), int(w.direction), float(w.scale)
        wm.min_margin = float(w.min_margin)
        wm.lift_off_predicted = bool(w.lift_off_predicted)
        wm.time_to_lift_off = float(w.time_to_lift_off)
        wis.append(wm)
    msg.what_ifs = wis
    return msg


def prediction_from_msg(msg: Any) -> Any:
    """PredictionOutcome from a StabilityPrediction (what the warning logic reads)."""
    from tipover_monitor.monitor.cycle import PredictionOutcome, WhatIfResult

    cs = stamp_to_ns(msg.command_stamp)
    ss = msg.state_stamp
    return PredictionOutcome(
        status=int(msg.status), status_detail=str(msg.status_detail),
        stamp=stamp_to_seconds(msg.header.stamp), horizon=float(msg.horizon),
        sample_period=float(msg.sample_period), payload_estimate=float(msg.payload_estimate),
        command=(float(msg.command_boom), float(msg.command_stick)),
        command_stamp_ns=cs if cs else None,
        state_stamp=stamp_to_seconds(ss) if (ss.sec or ss.nanosec) else math.nan,
        compute_time=float(msg.compute_time),
        time=[float(v) for v in msg.time],
        normal_force_rear=[float(v) for v in msg.normal_force_rear],
        normal_force_front=[float(v) for v in msg.normal_force_front],
        q3=[-float(v) for v in msg.pitch],
        load_transfer_margin=[float(v) for v in msg.load_transfer_margin],
        margin_now=float(msg.margin_now), min_margin=float(msg.min_margin),
        time_to_lift_off=float(msg.time_to_lift_off),
        lift_off_edge=int(msg.lift_off_edge), zmp_min=float(msg.zmp_min),
        zmp_max=float(msg.zmp_max), support_rear=float(msg.support_rear),
        support_front=float(msg.support_front),
        what_ifs=[WhatIfResult(int(w.actuator), int(w.direction), float(w.scale),
                               float(w.min_margin), float(w.time_to_lift_off))
                  for w in msg.what_ifs])


def fill_risk(msg: Any, r: Any, frame_id: str) -> Any:
    """TipOverRisk from a :class:`~tipover_monitor.monitor.cycle.RiskOutcome`."""
    seconds_to_stamp(r.stamp, msg.header.stamp)
    msg.header.frame_id = frame_id
    msg.level, msg.level_name = int(r.level), r.level_name
    msg.risk = float(r.risk)
    msg.margin_now, msg.min_margin_predicted = float(r.margin_now), float(r.min_margin_predicted)
    msg.lift_off_predicted = bool(r.lift_off_predicted)
    msg.time_to_lift_off = float(r.time_to_lift_off)
    msg.edge = int(r.edge)
    msg.payload_estimate = float(r.payload_estimate)
    msg.reason = r.reason
    if r.command_stamp_ns is not None:
        ns_to_stamp(r.command_stamp_ns, msg.command_stamp)
    return msg


def fill_limits(msg: Any, r: Any, frame_id: str) -> Any:
    """CommandLimits from a RiskOutcome (same stamp as its TipOverRisk)."""
    seconds_to_stamp(r.stamp, msg.header.stamp)
    msg.header.frame_id = frame_id
    lim = r.limits
    msg.boom_min, msg.stick_min = float(lim.lo[0]), float(lim.lo[1])
    msg.boom_max, msg.stick_max = float(lim.hi[0]), float(lim.hi[1])
    msg.boom_reason, msg.stick_reason = lim.reasons[0], lim.reasons[1]
    msg.level = int(r.level)
    return msg
