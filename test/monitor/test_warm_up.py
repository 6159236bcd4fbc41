# SPDX-License-Identifier: Apache-2.0
"""The predictor's warm-up: it runs the estimator's kernels on a throwaway estimator (the
cycle's own stays empty: no state from invented samples can reach a prediction) and it fuses
every configured stream on the way (a warm-up that skipped the IMU would leave its update to
compile in the first real cycle)."""

from __future__ import annotations

import pytest

from tipover_monitor.monitor import warm_up as W
from tipover_monitor.monitor.config import PredictorConfig
from tipover_monitor.monitor.estimator import StateEstimator
from tipover_monitor.monitor.predictor_cycle import PredictorCycle
from tipover_monitor.settings.schema import with_values


@pytest.mark.parametrize('streams', [('joints', 'imu', 'hydraulics'),
                                     ('joints', 'hydraulics', 'odom'),
                                     ('joints', 'hydraulics')])
def test_estimator_warm_up_fuses_each_stream_and_leaves_the_cycle_alone(monkeypatch, streams):
    cfg = with_values(PredictorConfig(), {'estimator.streams': streams}, where='test')
    cycle = PredictorCycle(cfg)
    seen: list[StateEstimator] = []
    orig = StateEstimator.state_at

    def spy(self: StateEstimator, now: float):  # noqa: ANN202
        seen.append(self)
        return orig(self, now)

    monkeypatch.setattr(StateEstimator, 'state_at', spy)
    assert W.warm_up_estimator(cycle) > 0.0
    assert len(seen) == 1 and seen[0] is not cycle.est
    warm = seen[0]
    assert warm.x is not None                          # it initialised and fused
    assert (warm.n_imu > 0) == ('imu' in streams)
    assert warm.n_outliers == 0                        # the samples were the model at rest
    assert cycle.est.x is None and cycle.est.n_imu == 0
