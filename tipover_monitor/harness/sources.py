# SPDX-License-Identifier: Apache-2.0
"""What the predictor receives from the plant in the closed-loop harness.

A *sample source* is one function ``(x, t) -> [Sample, ...]``: the plant's state ``x`` (seed
frames, :mod:`tipover_monitor.model.state`) at its tick time ``t`` -> the samples stamped ``t``
that the machine's sensors would deliver. :func:`perfect_samples` is the one used until the
plant's sensor models (``tipover_monitor/plant/``) provide noisy, delayed, biased ones: the
same streams the simulator publishes today (``joint_states``, ``base_odom``,
``hydraulic_state``), exact.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from tipover_monitor.monitor.samples import HydraulicSample, JointSample, OdomSample, Sample

SampleSource = Callable[[np.ndarray, float], list[Sample]]
PERFECT_STREAMS = ('joints', 'odom', 'hydraulics')   # the estimator streams they feed


def perfect_samples(x: np.ndarray, t: float) -> list[Sample]:
    """Exact joints, odometry and pressures (+ spool positions) of state ``x`` at ``t``."""
    return [
        JointSample(t, (float(x[3]), float(x[4])), (float(x[8]), float(x[9]))),
        OdomSample(t, (float(x[0]), float(x[1]), float(x[2])),
                   (float(x[5]), float(x[6]), float(x[7]))),
        HydraulicSample(t, (float(x[14]), float(x[15]), float(x[16]), float(x[17])),
                        (float(x[12]), float(x[13]))),
    ]
