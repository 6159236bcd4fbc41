# SPDX-License-Identifier: Apache-2.0
"""Bags written by the package read back by rosbags and, independently, mcap-ros2-support."""

from __future__ import annotations

import math

from bagtools import BAGS, mcap_messages
from nav_msgs.msg import Odometry
import numpy as np
import pytest
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from tipover_msgs.msg import (
    CommandLimits,
    HydraulicState,
    StabilityPrediction,
    TipOverRisk,
    ValveCommand,
    WhatIf,
)
import yaml

from tipover_monitor.bag import bagio

NAN = math.nan


def _values(msg, depth=0):
    """Plain nested values of any message object (rclpy, rosbags or mcap-ros2)."""
    if isinstance(msg, (bool, int, float, str)):
        return msg
    if isinstance(msg, (bytes, bytearray)):
        return list(msg)
    if isinstance(msg, (list, tuple, np.ndarray)) or type(msg).__name__ == 'array':
        return [_values(v, depth + 1) for v in list(msg)]
    if isinstance(msg, np.generic):
        return msg.item()
    names = getattr(msg, '__slots__', None) or list(vars(msg))
    return {n.lstrip('_'): _values(getattr(msg, n.lstrip('_')), depth + 1) for n in names
            if not n.lstrip('_').startswith('check_fields') and n != '__msgtype__'
            and not n.isupper()}   # ROS constants are upper case, fields lower case


def _same(a, b, path=''):
    if isinstance(a, dict):
        assert isinstance(b, dict), path
        for k in a:
            assert k in b, f'{path}.{k} missing'
            _same(a[k], b[k], f'{path}.{k}')
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), f'{path}: {a} vs {b}'
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _same(x, y, f'{path}[{i}]')
    elif isinstance(a, float) and math.isnan(a):
        assert isinstance(b, float) and math.isnan(b), f'{path}: {a} vs {b}'
    else:
        assert a == b, f'{path}: {a!r} vs {b!r}'


def sample_messages():
    p = StabilityPrediction(status=0, status_detail='ok', horizon=3.0, sample_period=0.05,
                            time=[0.0, 0.05], normal_force_rear=[1e5, 9e4],
                            normal_force_front=[8e4, 7e4], pitch=[0.001, -0.002],
                            load_transfer_margin=[0.9, 0.5], margin_now=0.9, min_margin=0.5,
                            time_to_lift_off=NAN, command_boom=-0.3, command_stick=0.3)
    p.header.stamp.sec, p.header.stamp.nanosec, p.header.frame_id = 12, 345, 'base_link'
    p.what_ifs = [WhatIf(actuator=0, direction=-1, scale=0.5, min_margin=0.6,
                         time_to_lift_off=1.25)]
    empty = StabilityPrediction(status=1, status_detail='no state', margin_now=NAN,
                                min_margin=NAN, time_to_lift_off=NAN, horizon=3.0)
    js = JointState(name=['boom', 'stick'], position=[0.9, -2.4], velocity=[0.0, 0.1])
    js_empty = JointState(name=['boom'])
    od = Odometry(child_frame_id='base_link')
    od.pose.pose.position.x, od.pose.pose.orientation.w = 0.07, 1.0
    gt = Float64MultiArray(data=[1.0, 2.0, NAN])
    return [('/tipover/prediction', 'tipover_msgs/msg/StabilityPrediction', StabilityPrediction,
             [p, empty]),
            ('/tipover/risk', 'tipover_msgs/msg/TipOverRisk', TipOverRisk,
             [TipOverRisk(level=2, level_name='WARNING', risk=0.8, time_to_lift_off=2.5,
                          reason='edge rear unloads in 2.50 s')]),
            ('/tipover/command_limits', 'tipover_msgs/msg/CommandLimits', CommandLimits,
             [CommandLimits(boom_min=-0.4, boom_max=1.0, stick_min=-1.0, stick_max=0.2,
                            level=3, boom_reason='boom - worsens')]),
            ('/valve_cmd', 'tipover_msgs/msg/ValveCommand', ValveCommand,
             [ValveCommand(boom=-0.3, stick=0.3)]),
            ('/hydraulic_state', 'tipover_msgs/msg/HydraulicState', HydraulicState,
             [HydraulicState(boom_p_head=1.2e7, stick_p_rod=3e6, boom_spool=0.25)]),
            ('/joint_states', 'sensor_msgs/msg/JointState', JointState, [js, js_empty]),
            ('/base_odom', 'nav_msgs/msg/Odometry', Odometry, [od]),
            ('/sim/ground_truth', 'std_msgs/msg/Float64MultiArray', Float64MultiArray, [gt])]


def test_roundtrip_rosbags_and_mcap_ros2(tmp_path):
    path = tmp_path / 'rt'
    msgs = sample_messages()
    expected = {}
    with bagio.BagWriter(path) as w:
        t = 1_000_000_000
        for topic, ty, cls, ms in msgs:
            w.add_topic(topic, ty, [bagio.qos(reliable=topic != '/joint_states')])
            for m in ms:
                raw, _ = bagio.canonical_cdr(w.store, serialize_message(m), ty, cls)
                w.write(topic, t, raw)
                expected.setdefault(topic, []).append(_values(m))
                t += 1_000_000
    # metadata.yaml: rosbag2 version 9, mcap, offered QoS, counts
    meta = yaml.safe_load((path / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['version'] == 9 and meta['storage_identifier'] == 'mcap'
    assert meta['message_count'] == sum(len(ms) for *_, ms in msgs)
    tops = {x['topic_metadata']['name']: x for x in meta['topics_with_message_count']}
    js_qos = tops['/joint_states']['topic_metadata']['offered_qos_profiles'][0]
    assert js_qos['reliability'] == 'best_effort' and js_qos['history'] == 'keep_last'
    assert tops['/tipover/risk']['topic_metadata']['offered_qos_profiles'][0][
        'reliability'] == 'reliable'
    assert not list(tmp_path.glob('.*partial*'))
    # rosbags
    got_rb: dict[str, list] = {}
    with bagio.BagReader(path) as r:
        for t, _, raw in r.messages():
            got_rb.setdefault(t.name, []).append(_values(r.decode(t, raw)))
    # mcap + mcap-ros2-support, with only the definitions embedded in the file
    got_mc: dict[str, list] = {}
    for schema, channel, msg in mcap_messages(path):
        got_mc.setdefault(channel.topic, []).append(_values(msg))
        if channel.topic == '/tipover/prediction':
            assert 'MSG: tipover_msgs/WhatIf' in schema.data.decode()
    for topic, exp in expected.items():
        for e, a, b in zip(exp, got_rb[topic], got_mc[topic], strict=True):
            _same(e, a, f'rosbags {topic}')
            _same(e, b, f'mcap {topic}')


@pytest.mark.parametrize('name', ['pick_and_place', 'aggressive', 'low_friction'])
def test_sample_bags_decode_identically(name):
    """The recorded sample bags: same values through rosbags and mcap-ros2-support."""
    path = BAGS / name
    assert sum(f.stat().st_size for f in path.iterdir()) < 5e6
    with bagio.BagReader(path) as r:
        rb = [(t.name, _values(r.decode(t, raw))) for t, _, raw in r.messages()]
        assert {t.lstrip('/') for t in r.topics} >= {
            'joint_states', 'imu', 'hydraulic_state', 'valve_cmd', 'tipover/risk',
            'tipover/prediction', 'tipover/state_estimate', 'sim/ground_truth'}
    mc = [(channel.topic, _values(msg)) for _, channel, msg in mcap_messages(path)]
    assert len(rb) == len(mc)
    rb.sort(key=lambda x: x[0])
    mc.sort(key=lambda x: x[0])   # stable: same per-topic order
    for (ta, a), (tb, b) in zip(rb[::7], mc[::7], strict=True):
        assert ta == tb
        _same(a, b, ta)
