# SPDX-License-Identifier: Apache-2.0
"""Monitor results <-> StabilityPrediction, TipOverRisk and CommandLimits.

``msg`` may be an rclpy message or a rosbags message instance (same field names); the element
factories build a WhatIf of the matching kind.
"""

from __future__ import annotations

import math
from typing import Any

from tipover_monitor.conversions.frames import ros_pitch
from tipover_monitor.conversions.stamps import (
    is_zero,
    ns_to_stamp,
    seconds_to_stamp,
    stamp_to_ns,
    stamp_to_seconds,
)
from tipover_monitor.monitor.codes import SOFT_START_ALL, level_known
from tipover_monitor.monitor.limits import Limits
from tipover_monitor.monitor.outcomes import (
    EstimateOutcome,
    PredictionOutcome,
    RiskOutcome,
    WhatIfResult,
)


def fill_prediction(msg: Any, out: PredictionOutcome, frame_id: str,
                    what_if_factory: Any) -> Any:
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
    msg.time_to_unload = float(out.time_to_unload)
    msg.unload_edge = int(out.unload_edge)
    msg.lift_off_predicted = bool(out.lift_off_predicted)
    msg.time_to_lift_off = float(out.time_to_lift_off)
    msg.lift_off_edge = int(out.lift_off_edge)
    msg.overturn_predicted = bool(out.overturn)
    msg.zmp_min, msg.zmp_max = float(out.zmp_min), float(out.zmp_max)
    msg.support_rear, msg.support_front = float(out.support_rear), float(out.support_front)
    wis = []
    for w in out.what_ifs:
        wm = what_if_factory()
        wm.kind = int(w.kind)
        wm.actuator, wm.direction, wm.scale = int(w.actuator), int(w.direction), float(w.scale)
        wm.command, wm.brake_rate = float(w.command), float(w.brake_rate)
        wm.admissible = bool(w.admissible)
        wm.rise_rate = float(w.rise_rate)
        wm.min_margin = float(w.min_margin)
        wm.unload_predicted = bool(w.unload_predicted)
        wm.time_to_unload = float(w.time_to_unload)
        wis.append(wm)
    msg.what_ifs = wis
    return msg


def prediction_from_msg(msg: Any) -> PredictionOutcome:
    """What the warning logic reads from a StabilityPrediction."""
    cs = stamp_to_ns(msg.command_stamp)
    return PredictionOutcome(
        status=int(msg.status), status_detail=str(msg.status_detail),
        stamp=stamp_to_seconds(msg.header.stamp), horizon=float(msg.horizon),
        sample_period=float(msg.sample_period), payload_estimate=float(msg.payload_estimate),
        command=(float(msg.command_boom), float(msg.command_stick)),
        command_stamp_ns=cs if cs else None,
        state_stamp=math.nan if is_zero(msg.state_stamp) else stamp_to_seconds(msg.state_stamp),
        compute_time=float(msg.compute_time),
        time=[float(v) for v in msg.time],
        normal_force_rear=[float(v) for v in msg.normal_force_rear],
        normal_force_front=[float(v) for v in msg.normal_force_front],
        q3=[-float(v) for v in msg.pitch],
        load_transfer_margin=[float(v) for v in msg.load_transfer_margin],
        margin_now=float(msg.margin_now), min_margin=float(msg.min_margin),
        time_to_unload=float(msg.time_to_unload), unload_edge=int(msg.unload_edge),
        time_to_lift_off=float(msg.time_to_lift_off), lift_off_edge=int(msg.lift_off_edge),
        overturn=bool(msg.overturn_predicted), zmp_min=float(msg.zmp_min),
        zmp_max=float(msg.zmp_max), support_rear=float(msg.support_rear),
        support_front=float(msg.support_front),
        what_ifs=[WhatIfResult(int(w.actuator), int(w.direction), float(w.scale),
                               float(w.min_margin), float(w.time_to_unload), int(w.kind),
                               float(w.command), float(w.brake_rate), bool(w.admissible),
                               float(getattr(w, 'rise_rate', 0.0)))
                  for w in msg.what_ifs])


def fill_risk(msg: Any, r: RiskOutcome, frame_id: str) -> Any:
    seconds_to_stamp(r.stamp, msg.header.stamp)
    msg.header.frame_id = frame_id
    msg.level, msg.level_name = int(r.level), r.level_name
    msg.risk = float(r.risk)
    msg.margin_now, msg.min_margin_predicted = float(r.margin_now), float(r.min_margin_predicted)
    msg.time_to_unload = float(r.time_to_unload)
    msg.lift_off_predicted = bool(r.lift_off_predicted)
    msg.time_to_lift_off = float(r.time_to_lift_off)
    msg.edge = int(r.edge)
    msg.state_age = float(r.state_age)
    msg.payload_estimate = float(r.payload_estimate)
    msg.reason = r.reason
    if r.command_stamp_ns is not None:
        ns_to_stamp(r.command_stamp_ns, msg.command_stamp)
    return msg


def fill_limits(msg: Any, r: RiskOutcome, frame_id: str) -> Any:
    """CommandLimits from a RiskOutcome (same stamp as its TipOverRisk)."""
    seconds_to_stamp(r.stamp, msg.header.stamp)
    msg.header.frame_id = frame_id
    lim = r.limits
    msg.boom_min, msg.stick_min = float(lim.lo[0]), float(lim.lo[1])
    msg.boom_max, msg.stick_max = float(lim.hi[0]), float(lim.hi[1])
    msg.boom_reason, msg.stick_reason = lim.reasons[0], lim.reasons[1]
    msg.brake_rate = float(lim.brake_rate)
    msg.soft_stop, msg.no_safe_stop = bool(lim.soft_stop), bool(lim.no_safe_stop)
    msg.soft_stop_rate = float(lim.soft_stop_rate)
    msg.soft_start, msg.rise_rate = int(lim.soft_start), float(lim.rise_rate)
    msg.level = int(r.level)
    return msg


def limits_problem(msg: Any) -> str | None:
    """None if a CommandLimits keeps its contract (every bound finite, in [-1, 1], min <= 0 <=
    max, a known level, finite rates >= 0); else what breaks it."""
    for axis in ('boom', 'stick'):
        lo, hi = float(getattr(msg, f'{axis}_min')), float(getattr(msg, f'{axis}_max'))
        if not (math.isfinite(lo) and math.isfinite(hi)):
            return f'{axis} limits [{lo}, {hi}] not finite'
        if not -1.0 <= lo <= 0.0 <= hi <= 1.0:
            return f'{axis} limits [{lo}, {hi}] break -1 <= min <= 0 <= max <= 1'
    for name in ('brake_rate', 'soft_stop_rate', 'rise_rate'):
        rate = float(getattr(msg, name, 0.0))
        if not (math.isfinite(rate) and rate >= 0.0):
            return f'{name} {rate} is not a finite rate >= 0'
    bits = int(getattr(msg, 'soft_start', 0))
    if not 0 <= bits <= SOFT_START_ALL:
        return f'soft_start {bits} has bits beyond SOFT_START_* ({SOFT_START_ALL})'
    if not level_known(int(msg.level)):
        return f'level {int(msg.level)} is not a known risk (STALE/UNKNOWN or invalid)'
    return None


def limits_from_msg(msg: Any) -> Limits:
    """The bounds of a CommandLimits that passed :func:`limits_problem`."""
    return Limits([float(msg.boom_min), float(msg.stick_min)],
                  [float(msg.boom_max), float(msg.stick_max)],
                  [str(msg.boom_reason), str(msg.stick_reason)],
                  brake_rate=float(getattr(msg, 'brake_rate', 0.0)),
                  soft_stop=bool(getattr(msg, 'soft_stop', False)),
                  no_safe_stop=bool(getattr(msg, 'no_safe_stop', False)),
                  soft_stop_rate=float(getattr(msg, 'soft_stop_rate', 0.0)),
                  soft_start=int(getattr(msg, 'soft_start', 0)),
                  rise_rate=float(getattr(msg, 'rise_rate', 0.0)))


def fill_state_estimate(msg: Any, e: EstimateOutcome, frame_id: str) -> Any:
    """StateEstimate (REP 103 angles: pitch and slope are minus the seed's q3 and slope)."""
    seconds_to_stamp(e.stamp, msg.header.stamp)
    msg.header.frame_id = frame_id
    msg.status, msg.status_detail = int(e.status), e.status_detail
    if math.isfinite(e.state_stamp):
        seconds_to_stamp(e.state_stamp, msg.state_stamp)
    msg.state_age = float(e.state_age)
    sd = list(e.std) + [math.nan] * (6 - len(e.std))
    msg.heave, msg.heave_std = float(e.q2), sd[0]
    msg.pitch, msg.pitch_std = ros_pitch(e.q3), sd[1]
    msg.skid_velocity, msg.skid_velocity_std = float(e.qd1), sd[2]
    msg.heave_rate, msg.heave_rate_std = float(e.qd2), sd[3]
    msg.pitch_rate, msg.pitch_rate_std = ros_pitch(e.qd3), sd[4]
    msg.ground_slope, msg.ground_slope_std = ros_pitch(e.slope), sd[5]
    msg.boom, msg.stick = float(e.q4), float(e.q5)
    msg.boom_rate, msg.stick_rate = float(e.qd4), float(e.qd5)
    msg.payload, msg.payload_std = float(e.payload), float(e.payload_std)
    msg.normal_force_rear, msg.normal_force_front = float(e.fn_rear), float(e.fn_front)
    msg.load_transfer_margin = float(e.margin)
    msg.streams_used = list(e.streams_used)
    msg.streams_missing = list(e.streams_missing)
    return msg
