# SPDX-License-Identifier: Apache-2.0
"""The accelerometer's x axis against the model: the skid the model's friction law predicts.

On a 5 deg slope the monitor's nominal friction set cannot hold the machine (mu_s 0.05 <
tan 5 deg) while the plant (high friction) stands; what the model predicts along the base x
axis is then its own skid. Fused at the sensor's variance alone, that error went into the pitch
and the slope and the margin the warnings read was wrong by 0.35 rms; with the model's error of
that axis in the variance (``EstimatorConfig.accel_model_error_x``) it is right to ~0.03.
The closed-loop harness with realistic sensors, no limiter, before the first lift-off.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tipover_monitor.campaign.trial import true_margin
from tipover_monitor.harness.loop import ClosedLoop
from tipover_monitor.harness.plants import SimulatedPlant
from tipover_monitor.model.scenario import load_scenario
from tipover_monitor.monitor.config import PredictorConfig
from tipover_monitor.plant.config import SimulatorConfig


def _margin_error_rms(scenario: str, plant: str, **estimator: float) -> float:
    s = load_scenario(scenario)
    pc = PredictorConfig()
    pc = dataclasses.replace(pc, estimator=dataclasses.replace(pc.estimator, **estimator))
    p = SimulatedPlant(SimulatorConfig(initial_boom=s.q4, initial_stick=s.q5, payload=s.payload,
                                       plant=plant, sensor_profile='realistic', seed=3))
    r = ClosedLoop(scenario, limiter=False, plant=p, predictor=pc).run()
    lifted = (r.lift_rear > 0.0) | (r.lift_front > 0.0)
    t_lift = r.t[lifted][0] if lifted.any() else np.inf
    ri = r.risk_inputs
    ok = np.isfinite(ri[:, 2]) & (ri[:, 0] > 1.5) & (ri[:, 0] < t_lift)
    err = ri[ok, 2] - np.interp(ri[ok, 0], r.t, true_margin(r.fn_rear, r.fn_front))
    assert err.size > 100
    return float(np.sqrt(np.mean(err ** 2)))


@pytest.fixture(scope='module')
def default_error() -> float:
    return _margin_error_rms('pick_and_place', 'slope_5deg')


def test_the_margin_on_a_slope_is_right_with_the_model_error_of_the_x_axis(default_error):
    print(f'margin now rms error, pick-and-place on 5 deg: {default_error:.3f}')
    assert default_error < 0.08


def test_without_it_the_skid_goes_into_the_pitch(default_error):
    bare = _margin_error_rms('pick_and_place', 'slope_5deg', accel_model_error_x=0.0)
    print(f'margin now rms error without the x model error: {bare:.3f} '
          f'(with: {default_error:.3f})')
    assert bare > 0.15 > default_error
