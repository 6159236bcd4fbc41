# SPDX-License-Identifier: Apache-2.0
"""tipover_msgs: generated Python types, constants, CDR round trips, rosbags compatibility."""

import json
import math
from pathlib import Path
import sys
import time

import pytest

MSG_DIR = Path(__file__).resolve().parent.parent / 'msg_defs' / 'msg'
MSG_NAMES = sorted(p.stem for p in MSG_DIR.glob('*.msg'))


def _parse_msg(name: str) -> tuple[list[str], dict[str, float]]:
    """Field names and constants of a .msg file, read from the source (independent of
    rosidl)."""
    fields, consts = [], {}
    for line in (MSG_DIR / f'{name}.msg').read_text().splitlines():
        line = line.split('#', 1)[0].strip()
        if not line:
            continue
        typ, rest = line.split(None, 1)
        if '=' in rest:
            k, v = (t.strip() for t in rest.split('=', 1))
            consts[k] = float(v)
        else:
            fields.append(rest.split()[0])
    return fields, consts


FIELDS = {n: _parse_msg(n)[0] for n in MSG_NAMES}
CONSTANTS = {n: _parse_msg(n)[1] for n in MSG_NAMES if _parse_msg(n)[1]}


def _msg_module():
    return pytest.importorskip('tipover_msgs.msg', reason='tipover_msgs not built')


def _samples(m):
    """One populated instance of each message type (NaN where the spec allows it)."""
    from builtin_interfaces.msg import Time
    from std_msgs.msg import Header

    header = Header(stamp=Time(sec=12, nanosec=345_000_000), frame_id='base_link')
    what_ifs = [
        m.WhatIf(
            kind=m.WhatIf.KIND_BRAKE,
            actuator=m.WhatIf.ACTUATOR_BOOM,
            direction=m.WhatIf.DIRECTION_NONE,
            scale=0.0,
            command=0.0,
            brake_rate=2.0,
            admissible=True,
            min_margin=0.3,
            unload_predicted=False,
            time_to_unload=math.nan,
        ),
        m.WhatIf(
            kind=m.WhatIf.KIND_LIMIT,
            actuator=m.WhatIf.ACTUATOR_STICK,
            direction=-1,
            scale=0.6,
            command=-0.42,
            brake_rate=2.0,
            admissible=False,
            min_margin=0.05,
            unload_predicted=True,
            time_to_unload=1.25,
        ),
    ]
    return {
        'ValveCommand': m.ValveCommand(header=header, boom=0.5, stick=-1.0, swing=0.0),
        'HydraulicState': m.HydraulicState(
            header=header,
            boom_p_head=12.5e6,
            boom_p_rod=3.0e6,
            stick_p_head=8.0e6,
            stick_p_rod=1.0e5,
            boom_spool=0.4,
            stick_spool=-0.2,
            boom_cylinder_length=2.1,
            stick_cylinder_length=2.6,
            boom_cylinder_velocity=0.05,
            stick_cylinder_velocity=-0.1,
        ),
        'WhatIf': what_ifs[1],
        'StabilityPrediction': m.StabilityPrediction(
            header=header,
            status=m.StabilityPrediction.STATUS_OK,
            status_detail='ok',
            state_stamp=Time(sec=12, nanosec=300_000_000),
            horizon=2.0,
            sample_period=0.5,
            payload_estimate=5000.0,
            compute_time=0.012,
            time=[0.0, 0.5, 1.0, 1.5, 2.0],
            normal_force_rear=[1.0e5, 0.9e5, 0.5e5, 0.1e5, 0.0],
            normal_force_front=[1.0e5, 1.1e5, 1.5e5, 1.9e5, 2.0e5],
            pitch=[0.0, -0.001, -0.002, -0.004, -0.01],
            load_transfer_margin=[1.0, 0.9, 0.5, 0.1, 0.0],
            margin_now=1.0,
            min_margin=0.0,
            time_to_unload=1.96,
            unload_edge=m.StabilityPrediction.EDGE_REAR,
            lift_off_predicted=True,
            time_to_lift_off=2.0,
            lift_off_edge=m.StabilityPrediction.EDGE_REAR,
            overturn_predicted=False,
            zmp_min=-2.5,
            zmp_max=0.8,
            support_rear=-2.5,
            support_front=2.5,
            what_ifs=what_ifs,
        ),
        'TipOverRisk': m.TipOverRisk(
            header=header,
            level=m.TipOverRisk.LEVEL_DANGER,
            level_name='DANGER',
            risk=0.8,
            margin_now=0.4,
            min_margin_predicted=0.0,
            time_to_unload=1.96,
            lift_off_predicted=True,
            time_to_lift_off=math.nan,
            edge=m.TipOverRisk.EDGE_REAR,
            state_age=0.012,
            payload_estimate=5000.0,
            reason='rear edge lifts off in 2.0 s',
        ),
        'StateEstimate': m.StateEstimate(
            header=header, status=m.StateEstimate.STATUS_DEGRADED, status_detail='no imu',
            state_stamp=Time(sec=12, nanosec=330_000_000), state_age=0.015, heave=-0.02,
            pitch=0.01, pitch_std=0.002, ground_slope=-0.05, payload=4900.0,
            payload_std=150.0, normal_force_rear=5e4, normal_force_front=1.2e5,
            load_transfer_margin=0.59, streams_used=['joints', 'hydraulics'],
            streams_missing=['imu']),
        'GroundTruth': m.GroundTruth(
            header=header, status=m.GroundTruth.STATUS_OK, skid=0.07, heave=-0.03,
            pitch=-0.012, ground_slope=0.0, boom=0.9, stick=-2.4, normal_force_rear=1e4,
            normal_force_front=2e5, lift_rear=0.004, lift_front=-0.05, payload=5000.0,
            command_boom=0.6, spool_boom=0.55, boom_p_head=1.2e7),
        'CommandLimits': m.CommandLimits(
            header=header,
            boom_min=-1.0,
            boom_max=0.2,
            stick_min=-0.5,
            stick_max=1.0,
            brake_rate=1.5,
            soft_stop=True,
            soft_stop_rate=4.0,
            no_safe_stop=False,
            level=m.TipOverRisk.LEVEL_DANGER,
            boom_reason='boom up lifts the rear edge',
            stick_reason='',
        ),
    }


def _same(a, b):
    """Field-wise equality of two message-like objects (NaN == NaN, sequences element-wise)."""
    if isinstance(a, float) or isinstance(b, float):
        return (math.isnan(a) and math.isnan(b)) or a == b
    if isinstance(a, (list, tuple)) or hasattr(a, 'tolist'):
        a, b = list(a), list(b)
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    slots = getattr(a, '__slots__', None) or getattr(a, '__dataclass_fields__', None)
    if slots:
        names = [s.lstrip('_') for s in slots if not s.startswith(('__', '_check'))]
        names = [n for n in names if n.islower()]
        assert names, a
        return all(_same(getattr(a, n), getattr(b, n)) for n in names)
    return a == b


@pytest.mark.parametrize('name', MSG_NAMES)
def test_import_and_fields(name):
    m = _msg_module()
    cls = getattr(m, name)
    fields = list(cls.get_fields_and_field_types())
    assert fields == FIELDS[name]


@pytest.mark.parametrize('name', sorted(CONSTANTS))
def test_constants(name):
    m = _msg_module()
    cls = getattr(m, name)
    for const, value in CONSTANTS[name].items():
        assert getattr(cls, const) == value, const


def test_edge_constants_agree():
    m = _msg_module()
    for edge in ('EDGE_NONE', 'EDGE_REAR', 'EDGE_FRONT'):
        assert getattr(m.StabilityPrediction, edge) == getattr(m.TipOverRisk, edge)


def test_monitor_codes_are_the_message_constants():
    """The monitor's codes (monitor/codes.py, model/codes.py) equal the constants of the
    generated message classes: status, levels, edges, plant status."""
    from tipover_monitor.model import codes as MC
    from tipover_monitor.monitor import codes as C

    m = _msg_module()
    SP, TR, GT = m.StabilityPrediction, m.TipOverRisk, m.GroundTruth
    for name in ('STATUS_OK', 'STATUS_NO_STATE', 'STATUS_FAILED', 'STATUS_STALE_INPUT'):
        assert getattr(C, name) == getattr(SP, name), name
    for name in ('SAFE', 'CAUTION', 'WARNING', 'DANGER', 'TIPPING', 'STALE', 'UNKNOWN'):
        assert getattr(C, name) == getattr(TR, f'LEVEL_{name}'), name
        assert C.LEVEL_NAMES[getattr(C, name)] == name
    for name in ('EDGE_NONE', 'EDGE_REAR', 'EDGE_FRONT'):
        assert getattr(C, name) == getattr(SP, name) == getattr(TR, name), name
    for name in ('HOLD', 'LIMIT', 'STOP', 'BRAKE'):
        assert getattr(C, f'WHATIF_{name}') == getattr(m.WhatIf, f'KIND_{name}'), name
    for name in ('OK', 'NO_STATE', 'DEGRADED', 'STALE'):
        assert getattr(C, f'ESTIMATE_{name}') == getattr(m.StateEstimate, f'STATUS_{name}')
    assert (MC.ROLLOUT_OK, MC.ROLLOUT_DIVERGED, MC.ROLLOUT_OVERTURNED) == (
        GT.STATUS_OK, GT.STATUS_DIVERGED, GT.STATUS_OVERTURNED)


def test_defaults():
    m = _msg_module()
    p = m.StabilityPrediction()
    assert p.status == m.StabilityPrediction.STATUS_OK
    assert len(p.time) == 0 and p.what_ifs == []
    limits = m.CommandLimits()
    assert (limits.boom_min, limits.boom_max) == (0.0, 0.0)


@pytest.mark.parametrize('name', MSG_NAMES)
def test_rclpy_round_trip(name):
    m = _msg_module()
    from rclpy.serialization import deserialize_message, serialize_message

    msg = _samples(m)[name]
    data = serialize_message(msg)
    back = deserialize_message(data, type(msg))
    assert _same(msg, back)
    if name == 'StabilityPrediction':
        assert back.what_ifs[1].direction == -1
        assert math.isnan(back.what_ifs[0].time_to_unload)
        assert list(back.pitch) == list(msg.pitch)


@pytest.fixture(scope='module')
def rosbags_store():
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for name in MSG_NAMES:
        text = (MSG_DIR / f'{name}.msg').read_text()
        types.update(get_types_from_msg(text, f'tipover_msgs/msg/{name}'))
    store.register(types)
    return store


@pytest.mark.parametrize('name', MSG_NAMES)
def test_rosbags_parses_definitions(rosbags_store, name):
    typename = f'tipover_msgs/msg/{name}'
    assert typename in rosbags_store.types
    consts, fields = rosbags_store.fielddefs[typename]
    assert [f[0] for f in fields] == FIELDS[name]
    assert CONSTANTS.get(name, {}).items() <= {c[0]: c[2] for c in consts}.items()


@pytest.mark.parametrize('name', MSG_NAMES)
def test_rosbags_decodes_rclpy_bytes(rosbags_store, name):
    """Bytes written by rclpy (what a recorder stores) decode with rosbags to the same values."""
    m = _msg_module()
    from rclpy.serialization import serialize_message

    msg = _samples(m)[name]
    decoded = rosbags_store.deserialize_cdr(serialize_message(msg), f'tipover_msgs/msg/{name}')
    assert _same(msg, decoded)


@pytest.mark.parametrize('name', MSG_NAMES)
def test_rosbags_type_hash_matches_rosidl(rosbags_store, name):
    """rosbags computes the same RIHS01 type hash as the rosidl build (MCAP/rosbag2 metadata)."""
    _msg_module()
    share = Path(sys.prefix, 'share', 'tipover_msgs', 'msg', f'{name}.json')
    if not share.exists():
        pytest.skip(f'{share} not installed')
    built = json.loads(share.read_text())['type_hashes'][0]
    assert built['type_name'] == f'tipover_msgs/msg/{name}'
    assert rosbags_store.hash_rihs01(f'tipover_msgs/msg/{name}') == built['hash_string']


PUBLISHER = """
import sys, time
from tipover_monitor import ros_env
ros_env.use_loopback()
import rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy
from tipover_msgs.msg import ValveCommand
rclpy.init()
node = rclpy.create_node('valve_cmd_talker')
pub = node.create_publisher(
    ValveCommand, 'valve_cmd', QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
)
print('ready', flush=True)
try:
    while rclpy.ok():
        pub.publish(ValveCommand(boom=0.25, stick=-0.5, swing=0.0))
        rclpy.spin_once(node, timeout_sec=0.05)
except KeyboardInterrupt:
    pass
finally:
    node.destroy_node()
    rclpy.try_shutdown()
"""


def test_child_env_stays_on_loopback(ros_child_env, ros_domain_id):
    from tipover_monitor import ros_env

    assert ros_child_env['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    assert ros_child_env['ROS_DOMAIN_ID'] == str(ros_domain_id)
    env = ros_env.child_env(7, {'ROS_STATIC_PEERS': '192.0.2.1', 'ROS_LOCALHOST_ONLY': '0'})
    assert 'ROS_STATIC_PEERS' not in env and 'ROS_LOCALHOST_ONLY' not in env
    assert env['ROS_DOMAIN_ID'] == '7'
    with pytest.raises(ValueError):
        ros_env.child_env(250)


def test_valve_command_over_dds(launch_process, ros_domain_id):
    """A ValveCommand published by a child process arrives here (loopback, session domain)."""
    _msg_module()
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from tipover_msgs.msg import ValveCommand

    proc = launch_process([sys.executable, '-c', PUBLISHER], name='talker')
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=ros_domain_id)
    received = []
    try:
        node = rclpy.create_node('valve_cmd_listener', context=context)
        node.create_subscription(
            ValveCommand,
            'valve_cmd',
            received.append,
            QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE),
        )
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        deadline = time.monotonic() + 20.0
        while not received and time.monotonic() < deadline and proc.poll() is None:
            executor.spin_once(timeout_sec=0.1)
        executor.shutdown()
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
    assert received, f'nothing received; talker log:\n{launch_process.log_of(proc)}'
    assert (received[0].boom, received[0].stick) == (0.25, -0.5)
