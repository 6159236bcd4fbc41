# SPDX-License-Identifier: Apache-2.0
"""Bad input -> a clear error naming file/topic/problem, a meaningful exit code, no output."""

from __future__ import annotations

import math
import shutil
import subprocess
import sys

from bagtools import BAGS, derive_bag
import pytest
import yaml

from tipover_monitor.bag import analyze, replay
from tipover_monitor.bag.errors import EXIT_BAG, EXIT_DATA, EXIT_TOPIC, EXIT_USAGE

SRC = BAGS / 'aggressive'


@pytest.fixture(scope='module')
def small(tmp_path_factory):
    """The first 3 s of a sample bag."""
    return derive_bag(SRC, tmp_path_factory.mktemp('src') / 'small', 3.0)


def run_analyze(bag, tmp_path, capsys, *extra):
    out = tmp_path / 'out'
    rc = analyze.main([str(bag), '-o', str(out), '-q', '-j', '1', *extra])
    err = capsys.readouterr().err
    assert not out.exists() and not (tmp_path / 'out.png').exists(), 'output left behind'
    assert not list(tmp_path.glob('.*partial*')), 'temporary output left behind'
    return rc, err


def test_missing_bag(tmp_path, capsys):
    rc, err = run_analyze(tmp_path / 'nope', tmp_path, capsys)
    assert rc == EXIT_BAG and 'nope: no such bag' in err


def test_missing_metadata(small, tmp_path, capsys):
    bag = tmp_path / 'b'
    shutil.copytree(small, bag)
    (bag / 'metadata.yaml').unlink()
    rc, err = run_analyze(bag, tmp_path, capsys)
    assert rc == EXIT_BAG and 'metadata.yaml: missing' in err


@pytest.mark.parametrize('text', ['rosbag2_bagfile_information: [unclosed', 'just a string',
                                  'rosbag2_bagfile_information: {version: 9}'])
def test_malformed_metadata(small, tmp_path, capsys, text):
    bag = tmp_path / 'b'
    shutil.copytree(small, bag)
    (bag / 'metadata.yaml').write_text(text)
    rc, err = run_analyze(bag, tmp_path, capsys)
    assert rc == EXIT_BAG and 'metadata.yaml: malformed' in err


@pytest.mark.parametrize('keep', [0.5, 0.97])
def test_truncated_bag(small, tmp_path, capsys, keep):
    bag = tmp_path / 'b'
    shutil.copytree(small, bag)
    f = bag / 'small.mcap'
    data = f.read_bytes()
    f.write_bytes(data[:int(len(data) * keep)])
    rc, err = run_analyze(bag, tmp_path, capsys)
    assert rc in (EXIT_BAG, EXIT_DATA), err
    assert str(bag) in err and ('truncated' in err or 'cannot open' in err), err


def test_required_topic_missing(tmp_path, capsys):
    bag = derive_bag(SRC, tmp_path / 'b', 2.0, drop=('/hydraulic_state',))
    rc, err = run_analyze(bag, tmp_path, capsys)
    assert rc == EXIT_TOPIC and 'required topic hydraulic_state' in err and 'missing' in err


def test_required_topic_wrong_type(tmp_path, capsys):
    bag = derive_bag(SRC, tmp_path / 'b', 2.0,
                     retype={'/imu': ('geometry_msgs/msg/PoseStamped', None)})
    rc, err = run_analyze(bag, tmp_path, capsys)
    assert rc == EXIT_TOPIC and '/imu is geometry_msgs/msg/PoseStamped' in err


def test_unknown_message_type(tmp_path, capsys):
    bag = derive_bag(SRC, tmp_path / 'b', 2.0,
                     retype={'/diagnostics': ('foo_msgs/msg/Bar', 'float64 x\n')})
    # analyze does not need the topic: it is copied; replay must publish it and cannot
    rc = replay.main([str(bag), '--delay', '0'])
    err = capsys.readouterr().err
    assert rc == EXIT_TOPIC
    assert '/diagnostics: unknown message type foo_msgs/msg/Bar' in err and '--exclude' in err
    # a required topic of an unknown type
    bag2 = derive_bag(SRC, tmp_path / 'b2', 2.0,
                      retype={'/joint_states': ('foo_msgs/msg/Bar', 'float64 x\n')})
    rc, err = run_analyze(bag2, tmp_path, capsys)
    assert rc == EXIT_TOPIC and '/joint_states is foo_msgs/msg/Bar' in err


def test_measurement_of_an_older_definition_is_refused_with_why(tmp_path, capsys):
    """A measurement recorded with a definition that lacks what the parsers read: exit 4 that
    says so (not an AttributeError traceback)."""
    bag = derive_bag(SRC, tmp_path / 'b', 2.0, retype={
        '/hydraulic_state': ('tipover_msgs/msg/HydraulicState', 'float64 boom_p_head\n')})
    rc, err = run_analyze(bag, tmp_path, capsys)
    assert rc == EXIT_TOPIC, err
    assert 'topic /hydraulic_state was recorded with another tipover_msgs/msg/HydraulicState ' \
        'definition' in err and 'lacks a field' in err and 'Traceback' not in err


def test_nan_fields(tmp_path, capsys):
    def mutate(topic, i, m):
        if topic == '/imu' and i == 50:
            m.angular_velocity.y = math.nan
            return m
        return None

    bag = derive_bag(SRC, tmp_path / 'b', 2.0, mutate=mutate)
    rc, err = run_analyze(bag, tmp_path, capsys)
    assert rc == EXIT_DATA and 'topic /imu: message 50' in err
    assert 'angular_velocity.y = nan is not finite' in err
    # --skip-invalid drops it, as the live predictor does
    out = tmp_path / 'ok'
    assert analyze.main([str(bag), '-o', str(out), '-q', '-j', '1', '--skip-invalid',
                         '--no-report']) == 0
    assert (out / 'metadata.yaml').is_file()


def test_time_going_backwards(tmp_path, capsys):
    def mutate(topic, i, m):
        if topic == '/joint_states' and i == 40:
            m.header.stamp.sec -= 1
            return m
        return None

    bag = derive_bag(SRC, tmp_path / 'b', 2.0, mutate=mutate)
    rc, err = run_analyze(bag, tmp_path, capsys)
    assert rc == EXIT_DATA and 'topic /joint_states: message 40' in err and 'backwards' in err


def test_message_count_mismatch(small, tmp_path, capsys):
    bag = tmp_path / 'b'
    shutil.copytree(small, bag)
    meta = bag / 'metadata.yaml'
    doc = yaml.safe_load(meta.read_text())
    topics = doc['rosbag2_bagfile_information']['topics_with_message_count']
    t = next(x for x in topics if x['topic_metadata']['name'] == '/joint_states')
    t['message_count'] += 5
    meta.write_text(yaml.safe_dump(doc))
    rc, err = run_analyze(bag, tmp_path, capsys)
    assert rc == EXIT_DATA and 'topic /joint_states: metadata.yaml says' in err


def test_existing_output_is_kept(small, tmp_path, capsys):
    out = tmp_path / 'out'
    out.mkdir()
    rc = analyze.main([str(small), '-o', str(out), '-q'])
    assert rc == 6 and 'already exists' in capsys.readouterr().err
    assert out.is_dir() and not any(out.iterdir())


def test_cli_help_and_exit_codes():
    for tool in ('record', 'replay', 'analyze'):
        p = subprocess.run([sys.executable, '-m', f'tipover_monitor.bag.{tool}', '--help'],
                           capture_output=True, text=True, timeout=60)
        assert p.returncode == 0 and 'exit codes:' in p.stdout, p.stdout + p.stderr
    p = subprocess.run([sys.executable, '-m', 'tipover_monitor.bag.analyze', '/nonexistent'],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == EXIT_BAG and '/nonexistent: no such bag' in p.stderr
    p = subprocess.run([sys.executable, '-m', 'tipover_monitor.bag.replay', str(SRC),
                        '--remap', 'nonsense'], capture_output=True, text=True, timeout=60)
    assert p.returncode == EXIT_USAGE and 'FROM:=TO' in p.stderr


@pytest.mark.parametrize('jobs', ['1', '2'])   # report in-process / in a forked child
def test_report_failure_leaves_no_output(small, tmp_path, capsys, jobs):
    """The report cannot be written (its folder is a file): exit 6 naming the report, and the
    output bag, already complete by then, is removed too (all outputs or none)."""
    (tmp_path / 'blocker').write_text('a file, not a folder')
    out = tmp_path / 'out'
    rep = tmp_path / 'blocker' / 'report.png'
    rc = analyze.main([str(small), '-o', str(out), '--report', str(rep), '-q', '-j', jobs])
    err = capsys.readouterr().err
    assert rc == 6 and 'report.png: cannot write report' in err, err
    assert not out.exists() and not list(tmp_path.glob('.*partial*'))


@pytest.mark.parametrize('jobs', ['1', '2'])
def test_bag_output_failure_leaves_no_report(small, tmp_path, capsys, jobs):
    """The output bag cannot be written: exit 6 naming it, and the report (drawn meanwhile in
    a forked child with -j 2) is not left behind."""
    (tmp_path / 'blocker').write_text('a file, not a folder')
    out = tmp_path / 'blocker' / 'out'
    rep = tmp_path / 'report.png'
    rc = analyze.main([str(small), '-o', str(out), '--report', str(rep), '-q', '-j', jobs])
    err = capsys.readouterr().err
    assert rc == 6 and 'blocker/out' in err, err
    assert not rep.exists() and not list(tmp_path.glob('.*partial*'))


def test_failed_overwrite_keeps_the_earlier_report(small, tmp_path, capsys):
    """--overwrite, the new bag fails at once: the report child is stopped before it replaces
    the earlier report, which stays as it was."""
    (tmp_path / 'blocker').write_text('a file, not a folder')
    rep = tmp_path / 'report.png'
    rep.write_bytes(b'earlier report')
    rc = analyze.main([str(small), '-o', str(tmp_path / 'blocker' / 'out'), '--report',
                       str(rep), '--overwrite', '-q', '-j', '2'])
    assert rc == 6, capsys.readouterr().err
    assert rep.read_bytes() == b'earlier report'
    assert not list(tmp_path.glob('.*partial*'))
