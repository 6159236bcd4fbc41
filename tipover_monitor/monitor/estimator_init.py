# SPDX-License-Identifier: Apache-2.0
"""The estimator's first state (``monitor/estimator.py``): the machine is taken at rest when
the monitor starts (or re-locks): the arm and the pressures as measured, the base settled
statically on its springs on the slope the IMU's gravity reading implies (the model's fixed
point ``equilibrium.slope_from_base_pitch``), the bristles holding it there; odometry, where
the machine has it, for the base."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
import math

import numpy as np

from tipover_monitor.model.machine import Machine
from tipover_monitor.monitor.samples import (
    HYDRAULICS,
    JOINTS,
    ODOM,
    HydraulicSample,
    ImuSample,
    JointSample,
    OdomSample,
    Sample,
)


def rest_base(machine: Machine, q4: float, q5: float, q1: float,
              fxz: tuple[float, float] | None, assumed_slope: float
              ) -> tuple[np.ndarray, float, float] | None:
    """(q (5,), bristles z, slope) of the machine at rest with the arm at q4, q5: the slope
    the mean specific force ``fxz`` (f_x, f_z; None: ``assumed_slope``) implies, the base
    settled on its springs there; None where the pose cannot stand on both edges."""
    from tipover_monitor.model import equilibrium as EQ

    slope = assumed_slope
    try:
        if fxz is not None:
            slope = EQ.slope_from_base_pitch(machine, math.atan2(fxz[0], fxz[1]), q4, q5)
        on_slope = machine.with_slope(slope)
        q = EQ.settle_base(on_slope, q4, q5, q1, check_friction=False)
    except ValueError:
        return None
    try:
        z = EQ.rest_bristles(on_slope, q)
    except ValueError:                  # friction cannot hold it: it starts sliding
        z = 0.0
    return q, z, slope


def initial_state(machine: Machine, latest: Mapping[str, Sample | None],
                  imus: Sequence[ImuSample], assumed_slope: float
                  ) -> tuple[np.ndarray, float] | None:
    """(x (18,), slope) or None where the measured pose cannot stand statically."""
    js, hy = latest.get(JOINTS), latest.get(HYDRAULICS)
    if not isinstance(js, JointSample) or not isinstance(hy, HydraulicSample):
        return None
    fxz = None
    if imus:        # at rest the IMU sees q3 + slope: the mean of the samples at hand
        fxz = (float(np.mean([m.linear_acceleration[0] for m in imus])),
               float(np.mean([m.linear_acceleration[2] for m in imus])))
    got = rest_base(machine, js.q[0], js.q[1], 0.0, fxz, assumed_slope)
    if got is None:
        return None
    q, z, slope = got
    x = np.zeros(18)
    x[0:5] = q
    x[10] = x[11] = z
    if js.qd is not None:
        x[8:10] = js.qd
    x[14:18] = hy.pressures
    if hy.spool is not None:
        x[12:14] = hy.spool
    od = latest.get(ODOM)
    if isinstance(od, OdomSample):
        x[0:3] = od.q
        x[5:8] = od.qd
    return x, slope
