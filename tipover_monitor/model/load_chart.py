# SPDX-License-Identifier: Apache-2.0
"""Static rated load (ISO 10567 style) at a pose.

ISO 10567 rates an excavator's lift capacity at a point as the smaller of 75 % of the static
tipping load and 87 % of the hydraulic lift capacity, on firm level ground. Here:

* static tipping load: the payload at the grapple whose moment about the front edge B equals
  the restoring moment of the unloaded machine, base rigid and level (q2 = x0, q3 = 0);
* hydraulic capacity: the payload the boom and stick cylinders can hold at the relief
  pressure (their gravity torque equal to the cylinder force at relief times dL/dtheta).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
import math

import numpy as np

from . import packing as K
from .hydraulics import cylinder_length
from .machine import Machine

TIPPING_FRACTION = 0.75
HYDRAULIC_FRACTION = 0.87


@dataclass(frozen=True)
class RatedLoad:
    """Loads in kg at one pose (inf where that limit does not bind)."""

    tipping: float
    hydraulic: float
    rated: float
    limited_by: str  # 'tipping' | 'hydraulic'
    reach: float     # m, grapple forward of the pivot G
    height: float    # m, grapple above the ground


def rated_load(machine: Machine, q4: float, q5: float) -> RatedLoad:
    """Static rated load at the arm pose (q4, q5) for ``machine`` (its payload is ignored)."""
    p = machine.params
    bare = Machine(replace(p, payload=replace(p.payload, mass=0.0)))
    unit = Machine(replace(p, payload=replace(p.payload, mass=1.0)))
    q = np.array([0.0, p.kinematics.x0, 0.0, q4, q5])
    g = p.gravity
    # moments about B: gravity dV/dq3 about G plus the lever to B, via the CoM directly
    com0 = bare.com(q)  # frame 0: [up, lateral, forward]
    m0 = bare.total_mass
    xb = p.kinematics.bf
    restoring = m0 * g * (xb - com0[2])
    grapple = bare.grapple_point(q)
    arm = grapple[2] - xb
    tipping = restoring / (g * arm) if arm > 0 else math.inf
    # hydraulic capacity: per joint, payload at which gravity torque = cylinder force at relief
    G0 = bare.gravity(q)
    phi = unit.gravity(q) - G0
    P = machine.P
    hyd = math.inf
    for joint, off in ((3, K.CYL_BOOM), (4, K.CYL_STICK)):
        _, dl = cylinder_length(q[joint], P, off)
        push = P[K.PRELIEF] * P[off + K.AH] - P[K.PT] * P[off + K.AR]
        pull = -(P[K.PRELIEF] * P[off + K.AR] - P[K.PT] * P[off + K.AH])
        if phi[joint] == 0.0:
            continue
        # required force F = G(m) / dl must stay within [pull, push]
        for f_lim in (push, pull):
            m = (f_lim * dl - G0[joint]) / phi[joint]
            if m > 0 and (f_lim * dl - G0[joint]) * phi[joint] > 0:
                hyd = min(hyd, m)
    a = TIPPING_FRACTION * tipping
    b = HYDRAULIC_FRACTION * hyd
    return RatedLoad(tipping=tipping, hydraulic=hyd, rated=min(a, b),
                     limited_by='tipping' if a <= b else 'hydraulic',
                     reach=float(grapple[2]), height=float(grapple[0]))
