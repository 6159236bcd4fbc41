# SPDX-License-Identifier: Apache-2.0
"""The closed loop on the plant package's simulation: its truth machine and sensor streams."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from tipover_monitor.harness.loop import ClosedLoop
from tipover_monitor.harness.plants import SimulatedPlant
from tipover_monitor.model.scenario import load_scenario
from tipover_monitor.plant.config import SimulatorConfig
from tipover_monitor.plant.simulation import TRUTH

ABRUPT = str(Path(__file__).resolve().parents[1] / 'filter' / 'scenarios'
             / 'boom_up_abrupt_stop.yaml')


def _run(profile: str, plant: str, seed: int) -> tuple[ClosedLoop, SimulatedPlant]:
    p = SimulatedPlant(SimulatorConfig(scenario=ABRUPT, sensor_profile=profile, plant=plant,
                                       seed=seed))
    loop = ClosedLoop(ABRUPT, limiter=False, plant=p)
    loop.result = loop.run()  # type: ignore[attr-defined]
    return loop, p


def test_realistic_streams_reach_the_predictor_late_and_are_reproducible():
    a, pa = _run('realistic', 'campaign_spread', 5)
    b, _ = _run('realistic', 'campaign_spread', 5)
    c, pc = _run('realistic', 'campaign_spread', 6)
    ra, rb, rc = a.result, b.result, c.result  # type: ignore[attr-defined]
    np.testing.assert_array_equal(ra.lift_rear, rb.lift_rear)
    np.testing.assert_array_equal(ra.risk_inputs, rb.risk_inputs)
    # another seed: another truth machine (x0 differs) and other sensor noise
    assert pa.sim.x0_spring != pc.sim.x0_spring
    assert not np.array_equal(ra.risk_inputs[:, 3], rc.risk_inputs[:, 3])
    # the estimator got the profile's streams (no odometry on a real machine), with losses
    counts = a.cycle.gate.counts()
    assert set(pa.sim.delivered) == {'joints', 'imu', 'hydraulics', TRUTH}
    assert all(pa.sim.delivered[s] > 100 for s in ('joints', 'imu', 'hydraulics'))
    assert counts is not None
    # the record is the plant's ground truth, one row per tick from t = 0
    assert ra.t[0] == 0.0 and np.allclose(np.diff(ra.t), 0.01)
    assert [tr.lift_rear for tr in pa.truths][:len(ra.t)] == list(ra.lift_rear)
    # the payload estimate converges near the truth (within 15 %)
    est = ra.risk_inputs[np.isfinite(ra.risk_inputs[:, 6]), 6]
    assert abs(est[-1] - pa.payload) < 0.15 * pa.payload


def test_perfect_sensors_on_the_nominal_plant_match_the_model_plant():
    """Same physics both ways; the simulated plant runs one tick ahead (a command acts from
    the next tick), so the lift differs by the tick's timing only. (The warnings are not
    compared: at rest this pose sits at the warning margin, and the estimator reads the IMU
    here, odometry there.)"""
    sim, _ = _run('perfect', 'nominal', 1)
    model = ClosedLoop(load_scenario(ABRUPT), limiter=False).run()
    rs = sim.result  # type: ignore[attr-defined]
    assert math.isfinite(model.first_lift()) and math.isfinite(rs.first_lift())
    assert abs(rs.first_lift() - model.first_lift()) < 0.05
    assert abs(rs.max_rear_lift - model.max_rear_lift) < 0.1 * abs(model.max_rear_lift) + 2e-3
