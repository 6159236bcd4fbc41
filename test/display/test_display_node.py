# SPDX-License-Identifier: Apache-2.0
"""The display node as a process: --help, bind failure, /api/state over DDS, clean stop."""

import json
import os
import signal
import socket
import subprocess
import time
import urllib.request

from displaytest import PY, node_cmd, wait_for_url
from feeder import Feeder
import pytest

from tipover_monitor.monitor import codes


def api_state(url):
    with urllib.request.urlopen(url + 'api/state', timeout=5.0) as r:
        return json.loads(r.read())


def wait_state(url, pred, timeout):
    end = time.monotonic() + timeout
    last = None
    while time.monotonic() < end:
        last = api_state(url)
        if pred(last):
            return last
        time.sleep(0.05)
    pytest.fail(f'display state never matched within {timeout} s; last: '
                f'{ {k: last.get(k) for k in ("level_name", "reason", "age")} }')


@pytest.mark.parametrize('name', ['display', 'markers'])
def test_help_starts_nothing(name):
    out = subprocess.run([PY, '-m', f'tipover_monitor.nodes.{name}', '--help'],
                         capture_output=True, text=True, timeout=60, check=False)
    assert out.returncode == 0, out.stderr
    assert 'no_data_timeout' in out.stdout and 'pitch_source' in out.stdout
    assert ('bind_address' in out.stdout) == (name == 'display')
    assert 'serving' not in out.stdout


def test_port_in_use_exits_with_a_clear_error(launch_process):
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        s.listen(1)
        port = s.getsockname()[1]
        proc = launch_process(node_cmd('display', f'port:={port}'), name='display')
        rc = proc.wait(60)
    log = launch_process.log_of(proc)
    assert rc == 2, log
    assert f'cannot serve http on 127.0.0.1 port {port}' in log, log


def test_bad_bind_address_is_refused_by_name(launch_process):
    proc = launch_process(node_cmd('display', 'bind_address:=localhost'), name='display')
    assert proc.wait(60) == 2
    assert "bind_address 'localhost' is not an IP address" in launch_process.log_of(proc)


def test_state_follows_the_topics_and_goes_stale(launch_process):
    proc = launch_process(node_cmd('display', 'port:=0', 'no_data_timeout:=0.5'),
                          name='display')
    url = wait_for_url(launch_process, proc)
    assert url.startswith('http://127.0.0.1:')
    feeder = Feeder()
    try:
        feeder.set_level(codes.WARNING)
        feeder.resume()
        s = wait_state(url, lambda s: s['level_name'] == 'WARNING' and s['machine'], 30.0)
        assert s['risk'] == 0.7 and s['edge'] == 'rear' and s['payload_estimate'] == 4200.0
        assert s['limits']['boom']['max'] == 0.3
        assert s['limits']['boom']['reason'] == 'boom up would lift the rear edge'
        assert s['machine']['edge_at_risk'] == 'rear'
        assert s['age']['risk'] < 0.5
        feeder.pause()
        t0 = time.monotonic()
        # every input ages out on its own clock (the joints may be a few ms younger than the
        # risk): wait for both, then check the risk's numbers are gone, not kept
        s = wait_state(url, lambda s: s['level_name'] == 'STALE' and s['machine'] is None, 5.0)
        took = time.monotonic() - t0
        assert s['risk'] is None and s['risk_no_data']
        assert took < 0.5 + 1.5, f'STALE only {took:.2f} s after the topics stopped'
    finally:
        feeder.close()
    os.killpg(proc.pid, signal.SIGINT)
    assert proc.wait(20) == 0, launch_process.log_of(proc)


def test_pitch_from_the_imu_when_asked(launch_process):
    from geometry_msgs.msg import Quaternion
    from sensor_msgs.msg import Imu

    from tipover_monitor.conversions import frames as CV

    proc = launch_process(node_cmd('display', 'port:=0', 'pitch_source:=imu'), name='display')
    url = wait_for_url(launch_process, proc)
    feeder = Feeder('imu_feeder')
    pub = feeder.node.create_publisher(Imu, 'imu', 10)
    try:
        feeder.set_level(codes.SAFE)
        feeder.resume()
        # joints and risk but no IMU yet: the side view is drawn level, flagged
        s = wait_state(url, lambda s: s['machine'] is not None, 30.0)
        assert s['pitch_source'] == 'imu' and not s['machine']['pitch_known']
        x, y, z, w = CV.quaternion_from_pitch(0.05)
        end = time.monotonic() + 30.0
        while time.monotonic() < end:
            pub.publish(Imu(orientation=Quaternion(x=x, y=y, z=z, w=w)))
            s = api_state(url)
            if s['machine'] and s['machine']['pitch_known']:
                break
            time.sleep(0.05)
        assert s['machine']['pitch_known'] and s['machine']['pitch'] == pytest.approx(0.05)
        # nose down: the rear edge is the higher one
        assert s['machine']['rear_edge'][1] > s['machine']['front_edge'][1]
    finally:
        feeder.close()
