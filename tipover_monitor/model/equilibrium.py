# SPDX-License-Identifier: Apache-2.0
"""Static equilibrium: settled base pose, the bristle deflections that hold the machine on a
slope, and the cylinder pressures that hold the arm at rest."""

from __future__ import annotations

import math

import numpy as np

from . import ground as GR
from . import packing as K
from .hydraulics import cylinder_length
from .machine import Machine
from .params import MAX_SLOPE
from .state import I_P_BH, I_P_SR, I_Z_F, I_Z_R, N_Q, N_X

HOLD_PRESSURE = 2.0e6  # Pa, pressure of the unloaded chamber of a holding cylinder (assumed)


def _ground_tau(machine: Machine, q: np.ndarray, z: float) -> np.ndarray:
    out = np.zeros(GR.N_GA)
    GR.ground_forces(q, np.zeros(N_Q), z, z, machine.P, out)
    return out


def _has_bristles(machine: Machine) -> bool:
    P = machine.P
    return int(P[K.GROUND]) != K.GROUND_NO_SKID and P[K.FRIC_ON] != 0.0


def _bristles(machine: Machine, q: np.ndarray) -> float:
    """:func:`rest_bristles` without its checks (Newton iterates may leave the ground)."""
    P = machine.P
    G1 = machine.gravity(q)[0]
    if G1 == 0.0 or not _has_bristles(machine):  # level ground, or q1 held / no friction
        return 0.0
    g = _ground_tau(machine, q, 0.0)
    fn = g[GR.FN_R] + g[GR.FN_F]
    return float(-G1 / (P[K.SIG0] * fn)) if fn > 0.0 else 0.0


def rest_bristles(machine: Machine, q: np.ndarray) -> float:
    """Bristle deflection z (m, both wheels alike) that holds the machine at rest at q.

    At rest (v = 0, so dz/dt = 0 by eq. 13-14) the friction of eq. (11)-(12) is
    ``F^f = sigma0 z F^n``; along the skid q1 it must carry gravity's component along the
    slope, ``sigma0 z (F^n_r + F^n_f) = -G_1(q)`` (eq. 4 at rest). The split between the wheels
    is statically indeterminate; equal deflections are what a machine that settled on the
    slope as one body gets. 0 on level ground, and in the ``no_skid`` model (the constraint
    holds q1). Raises ValueError where static friction cannot hold the machine
    (``sigma0 |z| >= mu_s``: it slides down), or nothing can (friction off on a slope).
    """
    P = machine.P
    if machine.gravity(q)[0] != 0.0 and int(P[K.GROUND]) != K.GROUND_NO_SKID:
        if P[K.FRIC_ON] == 0.0:
            raise ValueError(f'slope {math.degrees(machine.slope):.2f} deg: without friction '
                             'nothing holds the machine (friction_on is False)')
        g = _ground_tau(machine, q, 0.0)
        if g[GR.FN_R] + g[GR.FN_F] <= 0.0:
            raise ValueError('no wheel load: the machine is off the ground')
    z = _bristles(machine, q)
    if P[K.SIG0] * abs(z) >= P[K.MUS]:
        raise ValueError(f'slope {math.degrees(machine.slope):.2f} deg: static friction '
                         f'mu_s = {P[K.MUS]:g} cannot hold the machine (needs |tan slope| '
                         f'< mu_s; choose a friction set with a larger mu_s)')
    return z


def settle_base(machine: Machine, q4: float, q5: float, q1: float = 0.0, *,
                check_friction: bool = True) -> np.ndarray:
    """q with the base (q2 heave, q3 pitch) in static equilibrium on the springs, arm at q4, q5.

    Solves G_i(q) + tau_ext_i(q, z) = 0 for i = 2, 3 (heave, pitch) by Newton, the bristles
    z at :func:`rest_bristles` (so the skid equation i = 1 holds too; q1 itself is free).
    Raises ValueError if the pose cannot stand (an edge would have to pull: the arm is beyond
    the static tipping load) or static friction cannot hold it on the slope.
    """
    x0 = machine.params.kinematics.x0
    q = np.array([q1, x0 - 0.03, 0.0, q4, q5])
    scale = 1e-6 * machine.total_mass * machine.params.gravity

    def resid(qq: np.ndarray) -> np.ndarray:
        z = _bristles(machine, qq)
        r = machine.gravity(qq) + _ground_tau(machine, qq, z)[GR.TAU0:GR.TAU0 + N_Q]
        return r[1:3]

    for _ in range(60):
        r = resid(q)
        if np.all(np.abs(r) < scale):
            break
        Jn = np.empty((2, 2))
        for j, h in ((0, 1e-7), (1, 1e-8)):
            dq = np.zeros(N_Q)
            dq[1 + j] = h
            Jn[:, j] = (resid(q + dq) - resid(q - dq)) / (2 * h)
        try:
            q[1:3] -= np.linalg.solve(Jn, r)
        except np.linalg.LinAlgError:  # both edges off the ground: no stiffness left
            break
    g = _ground_tau(machine, q, _bristles(machine, q))
    converged = np.all(np.abs(resid(q)) < scale)
    if g[GR.FN_R] <= 0.0 or g[GR.FN_F] <= 0.0:
        raise ValueError(f'pose q4={q4:.3f}, q5={q5:.3f} tips the machine statically')
    if not converged:  # the smooth two-spring statics always solve unless an edge must pull
        raise ValueError(f'pose q4={q4:.3f}, q5={q5:.3f} tips the machine statically '
                         '(no equilibrium with both edges loaded)')
    if check_friction:
        rest_bristles(machine, q)  # raises where friction cannot hold the machine there
    return q


def slope_from_base_pitch(machine: Machine, base_pitch: float, q4: float, q5: float) -> float:
    """The ground slope (rad, + = front uphill) under a machine at rest whose base is pitched
    ``base_pitch`` rad against the horizontal (seed sign: + raises the front edge B; what a
    base IMU measures, e.g. the negated REP 103 pitch) with the arm at (q4, q5).

    The IMU sees slope + q3 and the suspension pitch q3 itself depends (weakly) on the slope
    and on the arm: the fixed point ``slope = base_pitch - q3_rest(slope)`` (q3_rest from
    :func:`settle_base`, friction not checked) converges in a few steps (dq3/dslope ~ 1e-2).
    For a machine at rest; a moving base pitches on its springs on top of the slope."""
    slope = float(base_pitch)
    for _ in range(20):
        m = machine.with_slope(max(-MAX_SLOPE, min(MAX_SLOPE, slope)))
        new = float(base_pitch) - settle_base(m, q4, q5, check_friction=False)[2]
        if abs(new - slope) < 1e-12:
            break
        slope = new
    if abs(slope) > MAX_SLOPE:
        raise ValueError(f'base pitch {base_pitch:.3f} rad: slope {slope:.3f} rad is beyond '
                         f'the model\'s +/-{MAX_SLOPE} rad')
    return slope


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


def stroke_position(machine: Machine, joint: int, theta: float) -> tuple[float, float]:
    """(y, stroke) m: piston position y = L(theta) - closed length of the cylinder of
    ``joint`` (3 boom q4, 4 stick q5) at angle ``theta``; within the stroke 0 <= y <= stroke."""
    if joint not in (3, 4):
        raise ValueError(f'joint must be 3 (boom q4) or 4 (stick q5), got {joint}')
    off, cyl = ((K.CYL_BOOM, machine.params.hydraulics.boom) if joint == 3 else
                (K.CYL_STICK, machine.params.hydraulics.stick))
    return cylinder_length(theta, machine.P, off)[0] - cyl.closed_length, cyl.stroke


def check_in_stroke(machine: Machine, q4: float, q5: float) -> None:
    """Raise ValueError naming the joint if the arm pose puts a cylinder beyond an end stop
    (a start there is no rest: the stop's spring throws the arm back)."""
    for joint, name, theta in ((3, 'boom q4', q4), (4, 'stick q5', q5)):
        y, stroke = stroke_position(machine, joint, float(theta))
        if not 0.0 <= y <= stroke:
            past = y - stroke if y > stroke else -y
            raise ValueError(f'{name} = {float(theta):.4f} rad puts its cylinder {1e3 * past:.0f}'
                             f' mm beyond its end stop (stroke 0..{stroke:g} m)')


def rest_state(machine: Machine, q4: float, q5: float, q1: float = 0.0) -> np.ndarray:
    """Full 18-state at rest: settled base, the bristles that hold it on the slope (zero on
    level ground), centred spools, holding pressures. Raises ValueError if the arm pose is
    outside the cylinder strokes (:func:`check_in_stroke`)."""
    check_in_stroke(machine, q4, q5)
    q = settle_base(machine, q4, q5, q1)
    x = np.zeros(N_X)
    x[0:N_Q] = q
    x[I_Z_R] = x[I_Z_F] = rest_bristles(machine, q)
    x[I_P_BH:I_P_SR + 1] = holding_pressures(machine, q)
    return x
