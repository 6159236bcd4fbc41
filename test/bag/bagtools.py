# SPDX-License-Identifier: Apache-2.0
"""Helpers of the bag tests: derive small (optionally damaged) bags from the sample bags (this
release's layout: imu, tipover_msgs/GroundTruth, tipover/state_estimate) or from the 0.1.0 bag
kept for the old layout (base_odom, Float64MultiArray ground truth), or convert that one to this
release's layout (base_odom optional); read bags back with the independent ``mcap`` reader."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from tipover_monitor.bag import bagio

REPO = Path(__file__).resolve().parents[2]
BAGS = REPO / 'bags'          # the sample bags: this release, realistic sensors (no odometry)
# a sample bag of tipover_monitor 0.1.0 (base_odom, Float64MultiArray ground truth, older
# tipover_msgs definitions, rosbags' writer without chunk CRCs): the old layout's tests
OLD_AGGRESSIVE = REPO / 'test' / 'bag' / 'data' / 'aggressive_0.1.0'


def derive_bag(src: Path, dst: Path, seconds: float | None = None, *,
               drop: tuple[str, ...] = (), retype: dict[str, tuple[str, str]] | None = None,
               mutate: Callable[[str, int, Any], Any] | None = None) -> Path:
    """Copy ``src`` to ``dst`` (first ``seconds`` only); ``drop`` topics; ``retype`` a topic
    to (msgtype, msgdef) with empty payloads; ``mutate(topic, index, msg)`` may edit decoded
    messages (return the message, or None to keep the original bytes)."""
    retype = retype or {}
    with bagio.BagReader(src) as r:
        w = bagio.BagWriter(dst, overwrite=True)
        store = w.store
        idx: dict[str, int] = {}
        try:
            for t in r.topics.values():
                if t.name in drop:
                    continue
                if t.name in retype:
                    ty, d = retype[t.name]
                    rihs = None
                    if d is not None:
                        from rosbags.typesys import Stores, get_types_from_msg, get_typestore
                        ts = get_typestore(Stores.EMPTY)
                        ts.register(get_types_from_msg(d, ty))
                        rihs = ts.hash_rihs01(ty)
                    w.add_topic(t.name, ty, t.qos, msgdef=d, rihs01=rihs)
                else:
                    w.add_topic(t.name, t.msgtype, t.qos, msgdef=t.connection.msgdef.data,
                                rihs01=t.connection.digest)
            end = None if seconds is None else r.start_ns + int(seconds * 1e9)
            for t, t_ns, raw in r.messages(check_counts=False):
                if end is not None and t_ns > end:
                    break
                if t.name in drop:
                    continue
                i = idx[t.name] = idx.get(t.name, -1) + 1
                if t.name in retype:
                    w.write(t.name, t_ns, b'\x00\x01\x00\x00' + b'\x00' * 8)
                    continue
                if mutate is not None:
                    m = mutate(t.name, i, r.decode(t, raw))
                    if m is not None:
                        raw = bagio.serialize(store, m, t.msgtype)
                w.write(t.name, t_ns, raw)
        except BaseException:
            w.abort()
            raise
        return w.close()


def mcap_file(bag: Path) -> Path:
    return next(bag.glob('*.mcap'))


def mcap_messages(bag: Path, topics: list[str] | None = None) -> list[tuple[Any, Any, Any]]:
    """(schema, channel, decoded message) of every message, by ``mcap`` + mcap-ros2-support's
    decoder alone (no rosbags, no rclpy), chunk CRCs checked."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    with mcap_file(bag).open('rb') as f:
        r = make_reader(f, validate_crcs=True, decoder_factories=[DecoderFactory()])
        return [(sc, ch, m) for sc, ch, _, m in r.iter_decoded_messages(topics=topics)]


def _imu_from_odom(store: Any, od: Any) -> Any:
    """sensor_msgs/Imu at the base from an Odometry sample: orientation, the pitch rate, and
    the specific force of a base at rest (gravity in body axes): enough for the parsers."""
    import math

    m = bagio.new_message(store, 'sensor_msgs/msg/Imu')
    m.header = od.header
    m.header.frame_id = 'base_link'
    m.orientation = od.pose.pose.orientation
    m.angular_velocity.y = od.twist.twist.angular.y
    o = od.pose.pose.orientation
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (o.w * o.y - o.z * o.x))))
    m.linear_acceleration.x = -9.81 * math.sin(pitch)
    m.linear_acceleration.z = 9.81 * math.cos(pitch)
    for cov in (m.orientation_covariance, m.angular_velocity_covariance,
                m.linear_acceleration_covariance):
        cov[0] = cov[4] = cov[8] = 1e-4
    return m


def _ground_truth(store: Any, old: Any, stamp: Any) -> Any:
    """tipover_msgs/GroundTruth from a 0.1.0 Float64MultiArray sample (the fields it has)."""
    from tipover_monitor.bag.analysis.truth_0_1 import FIELDS_0_1

    v = dict(zip(FIELDS_0_1, (float(x) for x in old.data), strict=False))
    m = bagio.new_message(store, 'tipover_msgs/msg/GroundTruth')
    m.header.stamp = stamp
    m.status = int(v['status'])
    m.skid, m.heave, m.pitch, m.payload = v['skid'], v['heave'], v['pitch_ros'], v['payload']
    m.normal_force_rear, m.normal_force_front = v['fn_rear'], v['fn_front']
    m.friction_force_rear, m.friction_force_front = v['ff_rear'], v['ff_front']
    m.lift_rear, m.lift_front = v['lift_rear'], v['lift_front']
    m.command_boom, m.command_stick = v['u_boom'], v['u_stick']
    m.spool_boom, m.spool_stick = v['spool_boom'], v['spool_stick']
    return m


def _state_estimate(store: Any, od: Any) -> Any:
    m = bagio.new_message(store, 'tipover_msgs/msg/StateEstimate')
    m.header = od.header
    m.status = 0
    m.heave = od.pose.pose.position.z
    m.streams_used = ['joints', 'imu', 'hydraulics']
    return m


def new_layout(src: Path, dst: Path, seconds: float | None = None, *, odom: bool = False,
               truth: bool = True) -> Path:
    """``src`` (0.1.0 layout) in this release's layout: ``imu`` made from ``base_odom`` (kept
    only with ``odom``), ``sim/ground_truth`` as tipover_msgs/GroundTruth (dropped without
    ``truth``), a ``tipover/state_estimate`` at 25 Hz, the live outputs of older definitions
    left out; the other topics as recorded."""
    new = {'/imu': 'sensor_msgs/msg/Imu', '/sim/ground_truth': 'tipover_msgs/msg/GroundTruth',
           '/tipover/state_estimate': 'tipover_msgs/msg/StateEstimate'}
    with bagio.BagReader(src) as r:
        w = bagio.BagWriter(dst, overwrite=True)
        try:
            st = w.store
            for t in r.topics.values():
                if r.other_definition(t) or t.name in new or (t.name == '/base_odom'
                                                              and not odom):
                    continue
                w.add_topic(t.name, t.msgtype, t.qos, msgdef=t.connection.msgdef.data,
                            rihs01=t.connection.digest)
            for name, ty in new.items():
                if truth or name != '/sim/ground_truth':
                    w.add_topic(name, ty, [bagio.qos(name != '/imu')])
            end = None if seconds is None else r.start_ns + int(seconds * 1e9)
            last_est = 0
            for t, t_ns, raw in r.messages(check_counts=False):
                if end is not None and t_ns > end:
                    break
                if t.name == '/base_odom':
                    od = r.decode(t, raw)
                    w.write_msg('/imu', t_ns, _imu_from_odom(st, od))
                    if t_ns - last_est >= 40_000_000:
                        last_est = t_ns
                        w.write_msg('/tipover/state_estimate', t_ns, _state_estimate(st, od))
                    if odom:
                        w.write(t.name, t_ns, raw)
                elif t.name == '/sim/ground_truth':
                    if truth:
                        gt = r.decode(t, raw)
                        stamp = bagio.new_message(st, 'builtin_interfaces/msg/Time')
                        stamp.sec, stamp.nanosec = divmod(t_ns, 1_000_000_000)
                        w.write_msg(t.name, t_ns, _ground_truth(st, gt, stamp))
                elif t.name in w.conns:
                    w.write(t.name, t_ns, raw)
        except BaseException:
            w.abort()
            raise
        return w.close()


def chunk_offsets(path: Path) -> list[int]:
    """Byte offsets of the chunk records of an MCAP file (from its chunk index)."""
    from mcap.reader import make_reader

    with path.open('rb') as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    return sorted(c.chunk_start_offset for c in summary.chunk_indexes)


def flip_byte(path: Path, offset: int) -> None:
    data = bytearray(path.read_bytes())
    data[offset] ^= 0xFF
    path.write_bytes(bytes(data))
