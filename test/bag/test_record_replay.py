# SPDX-License-Identifier: Apache-2.0
"""record and replay over DDS (loopback, the session's domain id)."""

from __future__ import annotations

import os
import signal
import sys
import time

from bagtools import BAGS, OLD_AGGRESSIVE, chunk_offsets, derive_bag, flip_byte, mcap_file
import pytest
from rosgraph_msgs.msg import Clock
from rosprobe import Probe
from sensor_msgs.msg import JointState
from tipover_msgs.msg import ValveCommand
import yaml

from tipover_monitor.bag import bagio, replay
from tipover_monitor.bag.errors import EXIT_BAG, EXIT_DATA, EXIT_TOPIC, EXIT_USAGE

PY = sys.executable


def test_record_simulator_until_sigint(launch_process, tmp_path):
    """The simulator's 100 Hz topics recorded; SIGINT finalizes a readable bag."""
    launch_process([PY, '-m', 'tipover_monitor.nodes.simulator'], name='simulator')
    out = tmp_path / 'rec'
    rec = launch_process([PY, '-m', 'tipover_monitor.bag.record', '-o', str(out),
                          '--progress', '1', 'joint_states', 'base_odom', 'hydraulic_state',
                          'sim/ground_truth', 'valve_cmd'], name='record')
    log = tmp_path / '01-record.log'
    end = time.monotonic() + 30
    while time.monotonic() < end and '/joint_states 1' not in log.read_text():
        time.sleep(0.2)    # wait until samples arrive (simulator start-up ~3 s)
    time.sleep(2.0)
    os.killpg(rec.pid, signal.SIGINT)
    assert rec.wait(timeout=20) == 0, launch_process.log_of(rec)
    with bagio.BagReader(out) as r:
        js = r.topics['/joint_states']
        span = r.duration
        assert js.count >= 90 * (span - 0.5), (js.count, span)
        assert js.qos[0].reliability.name == 'BEST_EFFORT'
        n = sum(1 for _ in r.messages([js]))
        assert n == js.count
    meta = yaml.safe_load((out / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['version'] == 9 and meta['storage_identifier'] == 'mcap'
    assert not list(tmp_path.glob('.*partial*'))
    never = [ln for ln in launch_process.log_of(rec).splitlines() if 'never appeared:' in ln]
    assert never and '/valve_cmd' in never[0]         # no operator in this run


def test_replay_rate_clock_remap_selection(launch_process, tmp_path):
    bag = derive_bag(BAGS / 'aggressive', tmp_path / 'b', 2.0)
    with bagio.BagReader(bag) as r:
        want_js = r.topics['/joint_states'].count
        want_cmd = r.topics['/valve_cmd'].count
        dur = r.duration
        ts = [t_ns for _, t_ns, _ in r.messages([r.topics['/joint_states']])]
        js_span = (ts[-1] - ts[0]) * 1e-9
        jt = r.topics['/joint_states']
        stamps = [(m := r.decode(jt, raw)).header.stamp.sec * 10**9 + m.header.stamp.nanosec
                  for _, _, raw in r.messages([jt])]
    p = Probe('replay_probe')
    try:
        p.record('js2', JointState)
        p.record('valve_cmd', ValveCommand, 'command')
        p.record('/clock', Clock, 'command')
        p.record('base_odom', JointState)           # not selected: must stay silent
        proc = launch_process([PY, '-m', 'tipover_monitor.bag.replay', str(bag), '--rate', '2',
                               '--clock', '--delay', '3.0', '--topics', 'joint_states',
                               'valve_cmd', '--remap', 'joint_states:=js2'], name='replay')
        ok = p.wait_for(lambda: proc.poll() is not None, 30.0)
        assert ok and proc.returncode == 0, launch_process.log_of(proc)
        p.spin_for(0.3)
        js = p.msgs['js2']
        got = {m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for _, m in js}
        missed = [i for i, s in enumerate(stamps) if s not in got]
        assert len(js) >= 0.98 * want_js, (len(js), want_js, 'missed bag indices', missed)
        assert len(p.msgs['valve_cmd']) == want_cmd
        assert not p.msgs['base_odom']
        span = js[-1][0] - js[0][0]
        assert abs(span - js_span / 2) < 0.15, (span, js_span)   # rate x2
        clocks = [c.clock.sec + 1e-9 * c.clock.nanosec for _, c in p.msgs['/clock']]
        assert clocks and all(b >= a for a, b in zip(clocks, clocks[1:], strict=False))
        assert clocks[-1] - clocks[0] > 0.8 * dur
    finally:
        p.close()


def test_replay_refuses_a_damaged_bag_before_sending(launch_process, tmp_path):
    """A chunk mid-file damaged (a copy written with CRCs): exit 3 naming the chunk and its
    byte offset, and not one message on the wire."""
    bag = derive_bag(BAGS / 'aggressive', tmp_path / 'b')
    f = mcap_file(bag)
    offsets = chunk_offsets(f)
    assert len(offsets) >= 3
    k = len(offsets) // 2                 # mid-file: the chunks before it would replay
    flip_byte(f, offsets[k] + 4000)
    p = Probe('damaged_probe')
    try:
        p.record('joint_states', JointState)
        proc = launch_process([PY, '-m', 'tipover_monitor.bag.replay', str(bag), '--delay',
                               '0'], name='replay')
        assert p.wait_for(lambda: proc.poll() is not None, 60.0)
        log = launch_process.log_of(proc)
        assert proc.returncode == EXIT_BAG, log
        assert f'chunk {k + 1} at byte {offsets[k]}' in log and 'damaged' in log, log
        p.spin_for(1.0)
        assert not p.msgs['joint_states'], 'published before the check'
    finally:
        p.close()


def test_replay_count_mismatch_is_exit_5(tmp_path, capsys):
    bag = derive_bag(BAGS / 'aggressive', tmp_path / 'b', 2.0)
    meta = bag / 'metadata.yaml'
    doc = yaml.safe_load(meta.read_text())
    t = next(x for x in doc['rosbag2_bagfile_information']['topics_with_message_count']
             if x['topic_metadata']['name'] == '/joint_states')
    t['message_count'] += 3
    meta.write_text(yaml.safe_dump(doc))
    assert replay.main([str(bag), '--delay', '0']) == EXIT_DATA
    err = capsys.readouterr().err
    assert 'topic /joint_states: metadata.yaml says' in err and 'holds' in err, err


def test_replay_refuses_a_named_topic_of_an_older_definition(capsys):
    rc = replay.main([str(OLD_AGGRESSIVE), '--topics', 'tipover/prediction', '--delay', '0'])
    err = capsys.readouterr().err
    assert rc == EXIT_TOPIC
    assert 'topic /tipover/prediction was recorded with another ' \
        'tipover_msgs/msg/StabilityPrediction definition' in err and '--exclude' in err


@pytest.mark.parametrize('value', ['nan', '-1', 'inf'])
def test_replay_bad_numbers(value, capsys):
    for opt in ('--delay', '--clock-rate', '--duration', '--start-offset', '--rate'):
        if opt == '--start-offset' and value == 'inf':
            continue       # a valid number beyond the end: refused below with its own message
        assert replay.main([str(BAGS / 'aggressive'), opt, value]) == EXIT_USAGE, opt
        assert opt in capsys.readouterr().err


def test_replay_skips_older_definitions_and_takes_ros_args(launch_process, tmp_path):
    """Default selection: topics of an older definition stay off the wire (a note says why),
    the rest is published; --ros-args reach rclpy (the node is renamed)."""
    from tipover_msgs.msg import TipOverRisk

    bag = derive_bag(OLD_AGGRESSIVE, tmp_path / 'b', 4.0)
    p = Probe('older_probe')
    try:
        p.record('joint_states', JointState)
        p.record('tipover/risk', TipOverRisk, 'latched')
        proc = launch_process([PY, '-m', 'tipover_monitor.bag.replay', str(bag), '--delay',
                               '2.0', '--ros-args', '-r', '__node:=replay_renamed'],
                              name='replay')
        seen = p.wait_for(lambda: 'replay_renamed' in p.node.get_node_names(), 30.0)
        assert p.wait_for(lambda: proc.poll() is not None, 60.0)
        log = launch_process.log_of(proc)
        assert proc.returncode == 0, log
        assert seen, p.node.get_node_names()
        assert 'not replayed: topic /tipover/risk was recorded with another' in log
        p.spin_for(0.5)
        assert p.msgs['joint_states'] and not p.msgs['tipover/risk']
    finally:
        p.close()
