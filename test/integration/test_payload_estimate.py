# SPDX-License-Identifier: Apache-2.0
"""The predictor estimates the payload from the published pressures and joint states only.

Three loads run at once, each monitor in its own namespace (relative topic names), on one
domain: the simulator knows the true payload, the predictor starts from its 3000 kg prior and
must converge to the truth while the slow-safe task moves the arm.

With the realistic sensor profile the estimate (3 s forgetting) wanders by about +-6 % around
the truth over the cycle: the ROS-free harness on the same scenario, seeds 0-5, moves between
4690 and 5070 kg for 5000 kg (perfect sensors: 4993), and one live run on a loaded CI machine
ended at 4537 kg. The test therefore judges the mean over the last 2 s of the run against a
tolerance of 10 % of the load (at least 300 kg): an estimator stuck at its 3000 kg prior, or
one that lost a quarter of the load, still fails.
"""

from __future__ import annotations

import time

import pytest
from rosprobe import Probe
from test_system import PY
from tipover_msgs.msg import GroundTruth, StabilityPrediction

from tipover_monitor.model.scenario import load_scenario

LOADS = (0.0, 2000.0, 5000.0)
TOLERANCE_SHARE = 0.10
TOLERANCE_MIN_KG = 300.0
MEAN_OVER_S = 2.0


def _node(launch, name: str, ns: str, *params: str):
    cmd = [PY, '-m', f'tipover_monitor.nodes.{name}', '--ros-args', '-r', f'__ns:={ns}']
    for p in params:
        cmd += ['-p', p]
    return launch(cmd, name=f'{ns.strip("/")}_{name}')


@pytest.fixture
def probe():
    p = Probe('payload_probe')
    for i in range(len(LOADS)):
        p.record(f'/load{i}/sim/ground_truth', GroundTruth)
        p.record(f'/load{i}/tipover/prediction', StabilityPrediction, 'command')
    yield p
    p.close()


def test_payload_estimate_converges_for_several_loads(launch_process, probe):
    s = load_scenario('slow_safe')
    for i, load in enumerate(LOADS):
        ns = f'/load{i}'
        _node(launch_process, 'simulator', ns, f'payload:={load}', f'initial_boom:={s.q4}',
              f'initial_stick:={s.q5}')
        _node(launch_process, 'predictor', ns, 'payload_prior:=3000.0')
    ok = probe.wait_for(lambda: all(probe.msgs[f'/load{i}/tipover/prediction']
                                    for i in range(len(LOADS))), 40.0)
    assert ok, 'predictors did not come up'
    players = [_node(launch_process, 'scenario_player', f'/load{i}', 'scenario:=slow_safe',
                     'tail:=0.5') for i in range(len(LOADS))]
    t0 = time.monotonic()
    probe.wait_for(lambda: all(p.poll() is not None for p in players), s.duration + 20.0)
    assert all(p.poll() == 0 for p in players)
    for i, load in enumerate(LOADS):
        gt = probe.msgs[f'/load{i}/sim/ground_truth'][-1][1]
        assert gt.payload == load
        preds = [(t, m) for t, m in probe.msgs[f'/load{i}/tipover/prediction'] if t > t0]
        t_end = preds[-1][0]
        tail = [m.payload_estimate for t, m in preds if t >= t_end - MEAN_OVER_S]
        est = sum(tail) / len(tail)
        tol = max(TOLERANCE_SHARE * load, TOLERANCE_MIN_KG)
        print(f'payload: true {load:.0f} kg, estimated {est:.0f} kg (mean of the last '
              f'{MEAN_OVER_S:.0f} s, {min(tail):.0f}-{max(tail):.0f}), tolerance {tol:.0f} kg')
        assert abs(est - load) < tol, f'true {load} kg, estimated {est:.0f} kg'
