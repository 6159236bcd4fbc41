# SPDX-License-Identifier: Apache-2.0
"""Hostile input over DDS (issue 11): a set of measurements stamped an hour ahead must not
freeze the monitor at SAFE while an edge lifts; a 2 kHz flood of valid or invalid commands must
not starve the simulator or the predictor, and the logs stay small."""

from __future__ import annotations

from pathlib import Path
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
import pytest
from rosprobe import Probe
from sensor_msgs.msg import JointState
from test_system import STALE_LEVELS, play, start_monitor
from tipover_msgs.msg import (
    CommandLimits,
    GroundTruth,
    HydraulicState,
    StabilityPrediction,
    TipOverRisk,
)

from tipover_monitor.conversions.stamps import seconds_to_stamp

PY = sys.executable
FLOOD = Path(__file__).resolve().parent / 'flood.py'


@pytest.fixture
def probe():
    p = Probe('hostile_probe')
    p.record('sim/ground_truth', GroundTruth)
    p.record('tipover/risk', TipOverRisk, 'latched')
    p.record('tipover/command_limits', CommandLimits, 'latched')
    p.record('tipover/prediction', StabilityPrediction, 'command')
    p.record('/diagnostics', DiagnosticArray, 'command')
    yield p
    p.close()


def _diag(probe: Probe, node_name: str, key: str) -> int:
    vals = [int(kv.value) for _, m in probe.msgs['/diagnostics'] for st in m.status
            if st.name == f'tipover_monitor: {node_name}' for kv in st.values if kv.key == key]
    return max(vals, default=0)


def _future_set(probe: Probe, ahead: float) -> None:
    """One sample of each measured stream, copied from the latest truth but stamped
    ``ahead`` s in the future."""
    gt = probe.msgs['sim/ground_truth'][-1][1]
    now = probe.node.get_clock().now().nanoseconds * 1e-9 + ahead
    js = JointState(name=['boom', 'stick'], position=[0.9, -2.4], velocity=[0.0, 0.0])
    seconds_to_stamp(now, js.header.stamp)
    od = Odometry()
    od.pose.pose.position.z = 0.97
    od.pose.pose.orientation.w = 1.0
    seconds_to_stamp(now, od.header.stamp)
    hy = HydraulicState(boom_p_head=1.25e7, boom_p_rod=2e6, stick_p_head=2e6, stick_p_rod=7.6e6,
                        boom_spool=0.0, stick_spool=0.0)
    seconds_to_stamp(now, hy.header.stamp)
    for topic, m in (('joint_states', js), ('base_odom', od), ('hydraulic_state', hy)):
        if topic not in probe.pubs:
            probe.pubs[topic] = probe.node.create_publisher(type(m), topic, 10)
        probe.pubs[topic].publish(m)
    assert gt.status == GroundTruth.STATUS_OK


def test_samples_an_hour_ahead_do_not_freeze_the_monitor(launch_process, probe):
    """Before: one set stamped +1 h froze the estimate for good and the warning kept
    reporting SAFE (14 of 62 risk messages) while the real rear edge was off the ground."""
    start_monitor(launch_process, probe, scenario='aggressive')
    probe.spin_for(0.5)
    # a best-effort reader drops a sample from a writer it has not matched yet, or one pushed
    # out of its queue by the simulator's stream on a loaded machine: sent again until the
    # predictor has counted it (bounded), so the scenario runs after the future set for sure
    for _ in range(5):
        _future_set(probe, 3600.0)
        if probe.wait_for(lambda: _diag(probe, 'predictor', 'rejected/joints/future') >= 1,
                          1.5):
            break
    probe.spin_for(0.5)
    play(launch_process, probe, 'aggressive')
    gts = probe.msgs['sim/ground_truth']
    lifted = [t for t, m in gts if m.lift_rear > 0.0]
    assert lifted, 'the aggressive scenario did not lift the rear edge'
    t_lift = lifted[0]
    risks = [(t, m.level) for t, m in probe.msgs['tipover/risk']]
    warned = [t for t, lv in risks if TipOverRisk.LEVEL_WARNING <= lv <= TipOverRisk.LEVEL_TIPPING]
    assert warned and warned[0] < t_lift - 1.0, (warned[:1], t_lift)
    # never SAFE while an edge is off the ground
    safe_lifted = [t for t, lv in risks if lv == TipOverRisk.LEVEL_SAFE and any(
        abs(t - tg) < 0.02 and m.lift_rear > 0.0 for tg, m in gts)]
    assert safe_lifted == []
    assert probe.wait_for(lambda: _diag(probe, 'predictor', 'rejected/joints/future') >= 1,
                          5.0)


@pytest.mark.parametrize('kind', ['valid', 'invalid'])
def test_a_2khz_command_flood_starves_nothing(launch_process, probe, kind):
    procs = start_monitor(launch_process, probe)
    flood = launch_process([PY, str(FLOOD), 'valve_cmd', '2000', '6', kind], name='flood')
    probe.spin_for(2.0)                                 # the flood under way
    n_gt, n_pred = len(probe.msgs['sim/ground_truth']), len(probe.msgs['tipover/prediction'])
    t0 = time.monotonic()
    log0 = {k: len(launch_process.log_of(p)) for k, p in procs.items()}
    probe.spin_for(3.0)
    dt = time.monotonic() - t0
    gt_hz = (len(probe.msgs['sim/ground_truth']) - n_gt) / dt
    pred_hz = (len(probe.msgs['tipover/prediction']) - n_pred) / dt
    log_rate = {k: (len(launch_process.log_of(p)) - log0[k]) / dt for k, p in procs.items()}
    assert flood.wait(timeout=30) == 0, launch_process.log_of(flood)
    assert 'published' in launch_process.log_of(flood)
    print(f'under a 2 kHz {kind} flood: simulator {gt_hz:.0f} Hz, predictor {pred_hz:.0f} Hz, '
          f'log bytes/s {log_rate}')
    # starved is near zero; a 2-core machine shared by the flood's own publisher (a core at
    # 2 kHz from Python), four nodes and the probe runs them slower (CI: the simulator at 74 of
    # its 100 Hz), which is load, not starvation
    assert gt_hz >= 50.0, f'simulator at {gt_hz:.0f} Hz under the flood'
    assert pred_hz >= 12.5, f'predictor at {pred_hz:.0f} Hz under the flood'
    assert max(log_rate.values()) < 2000.0, log_rate       # bytes/s: throttled
    if kind == 'invalid':
        # counted, not dropped in silence: the simulator takes what its reader keeps of the
        # 12000 (a depth-10 queue drained between its 100 Hz ticks under a Python flood):
        # > 1000 on the earlier machines, 652 on this 2.0 GHz one (2026-12-17), so > 200
        got = probe.wait_for(lambda: _diag(probe, 'simulator', 'rejected_commands') > 200,
                             5.0)
        assert got, f"rejected_commands {_diag(probe, 'simulator', 'rejected_commands')}"
    assert all(m.level not in STALE_LEVELS for _, m in probe.msgs['tipover/risk'][-5:])
