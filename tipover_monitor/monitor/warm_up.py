# SPDX-License-Identifier: Apache-2.0
"""Compile (or load from numba's cache) what the predictor's first cycles run, before they
run: the limit search with its ensemble, and the estimator's kernels (the base filter's
prediction and IMU update, the arm filters, the payload regression). Without it the first
search took 411 ms and the first IMU samples ~2 s of compilation on this machine, and the
first predictions went STALE."""

from __future__ import annotations

import math
import time

import numpy as np

from tipover_monitor.model import base_observer as BO
from tipover_monitor.monitor import limit_search as LS
from tipover_monitor.monitor.codes import STATUS_OK
from tipover_monitor.monitor.estimator import StateEstimator
from tipover_monitor.monitor.outcomes import PredictionOutcome, RolloutJob
from tipover_monitor.monitor.predictor_cycle import PredictorCycle, ensemble
from tipover_monitor.monitor.samples import HydraulicSample, ImuSample, JointSample, OdomSample

WARM_POSE = (0.9, -2.4)        # rad: the folded pose (q4, q5) of the warm-up


def warm_up_search(cycle: PredictorCycle) -> float:
    """Run the limit search once on the cycle's model and its ensemble for the payload prior
    (a fast extension from the folded pose), so that the node's first real search neither
    compiles nor builds models; returns seconds."""
    from tipover_monitor.model.equilibrium import rest_state

    t0 = time.perf_counter()
    cfg = cycle.cfg
    out = PredictionOutcome(status=STATUS_OK, status_detail='', stamp=0.0, horizon=cfg.horizon,
                            sample_period=cfg.sample_period,
                            payload_estimate=cycle.model_payload, command=(-0.5, 0.8))
    job = RolloutJob(out, rest_state(cycle.machine, *WARM_POSE), np.array([-0.5, 0.8]),
                     cycle.model_payload, cycle.model_slope)
    LS.search(ensemble(cycle.pred, job, cfg), job.x0, job.u, True,
              1.0 / cfg.rate + cfg.limit_search.act_latency, cfg.limit_search)
    return time.perf_counter() - t0


def warm_up_estimator(cycle: PredictorCycle, seconds: float = 0.3) -> float:
    """Feed a throwaway estimator of the cycle's configuration ``seconds`` of samples of the
    machine at rest in the folded pose (every stream at 100 Hz, the IMU reading gravity) and
    bring it forward once; the cycle's own estimator is not touched. Returns seconds."""
    from tipover_monitor.model.equilibrium import rest_state

    t0 = time.perf_counter()
    cfg = cycle.cfg
    est = StateEstimator(cycle.machine, cfg.payload_prior, cfg.estimator,
                         command_timeout=cfg.command_timeout)
    x = rest_state(cycle.machine, *WARM_POSE)
    z = np.empty(4)
    BO.imu_signal(x[2], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, cfg.estimator.imu_position[0],
                  cfg.estimator.imu_position[1], 9.81, z)
    p = float(z[BO.Z_PITCH])
    imu = ((0.0, float(z[BO.Z_GYRO]), 0.0), (float(z[BO.Z_FX]), 0.0, float(z[BO.Z_FZ])),
           (0.0, math.sin(p / 2), 0.0, math.cos(p / 2)))
    for k in range(int(round(seconds / 0.01))):
        t = 0.01 * k
        if k % 2 == 0:
            est.add_command(t, 0.0, 0.0)
        est.add(JointSample(t, (float(x[3]), float(x[4])), (0.0, 0.0)), t)
        est.add(HydraulicSample(t, (float(x[14]), float(x[15]), float(x[16]), float(x[17]))), t)
        est.add(ImuSample(t, *imu), t)
        if 'odom' in cfg.estimator.streams:
            est.add(OdomSample(t, (float(x[0]), float(x[1]), float(x[2])), (0.0, 0.0, 0.0)), t)
    est.state_at(seconds + 0.02)
    return time.perf_counter() - t0
