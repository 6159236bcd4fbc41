# SPDX-License-Identifier: Apache-2.0
"""Static equilibrium: settled base pose and the cylinder pressures that hold the arm at rest."""

from __future__ import annotations

import numpy as np

from . import ground as GR
from . import packing as K
from .hydraulics import cylinder_length
from .machine import Machine
from .state import N_X

HOLD_PRESSURE = 2.0e6  # Pa, pressure of the unloaded chamber of a holding cylinder (assumed)


def _ground_tau(machine: Machine, q: np.ndarray) -> np.ndarray:
    out = np.zeros(GR.N_GA)
    GR.ground_forces(q, np.zeros(5), 0.0, 0.0, machine.P, out)
    return out


def settle_base(machine: Machine, q4: float, q5: float, q1: float = 0.0) -> np.ndarray:
    """q with the base (q2 heave, q3 pitch) in static equilibrium on the springs, arm at q4, q5.

    Solves G_i(q) + tau_ext_i(q) = 0 for i = 2, 3 (heave, pitch) by Newton; at rest the LuGre
    force is zero (z = 0, v = 0), so q1 is free. Raises ValueError if the pose cannot stand
    (an edge would have to pull: the arm is beyond the static tipping load).
    """
    x0 = machine.params.kinematics.x0
    q = np.array([q1, x0 - 0.03, 0.0, q4, q5])

    def resid(qq: np.ndarray) -> np.ndarray:
        r = machine.gravity(qq) + _ground_tau(machine, qq)[GR.TAU0:GR.TAU0 + 5]
        return r[1:3]

    for _ in range(60):
        r = resid(q)
        if np.all(np.abs(r) < 1e-6 * machine.total_mass * machine.params.gravity):
            break
        Jn = np.empty((2, 2))
        for j, h in ((0, 1e-7), (1, 1e-8)):
            dq = np.zeros(5)
            dq[1 + j] = h
            Jn[:, j] = (resid(q + dq) - resid(q - dq)) / (2 * h)
        q[1:3] -= np.linalg.solve(Jn, r)
    g = _ground_tau(machine, q)
    converged = np.all(np.abs(resid(q)) < 1e-6 * machine.total_mass * machine.params.gravity)
    if g[GR.FN_R] <= 0.0 or g[GR.FN_F] <= 0.0:
        raise ValueError(f'pose q4={q4:.3f}, q5={q5:.3f} tips the machine statically')
    if not converged:  # the smooth two-spring statics always solve unless an edge must pull
        raise ValueError(f'pose q4={q4:.3f}, q5={q5:.3f} tips the machine statically '
                         '(no equilibrium with both edges loaded)')
    return q


def holding_pressures(machine: Machine, q: np.ndarray) -> np.ndarray:
    """(p_bh, p_br, p_sh, p_sr) that hold the arm still at q (cylinder force = gravity torque)."""
    G = machine.gravity(q)
    P = machine.P
    out = []
    for joint, off in ((3, K.CYL_BOOM), (4, K.CYL_STICK)):
        _, dl = cylinder_length(q[joint], P, off)
        force = G[joint] / dl  # tau = F dL/dtheta must balance G
        a_h, a_r = P[off + K.AH], P[off + K.AR]
        if force >= 0.0:
            p_r = HOLD_PRESSURE
            p_h = (force + p_r * a_r) / a_h
        else:
            p_h = HOLD_PRESSURE
            p_r = (p_h * a_h - force) / a_r
        out += [p_h, p_r]
    return np.array(out)


def rest_state(machine: Machine, q4: float, q5: float, q1: float = 0.0) -> np.ndarray:
    """Full 18-state at rest: settled base, zero bristles, centred spools, holding pressures."""
    q = settle_base(machine, q4, q5, q1)
    x = np.zeros(N_X)
    x[0:5] = q
    x[14:18] = holding_pressures(machine, q)
    return x
