# SPDX-License-Identifier: Apache-2.0
"""A joint at rest is held by its cylinder's lock or by its end stop: the model holds it there
as the machine does, not by the pressures its chambers read.

With its spool inside the overlap (``Hydraulics.spool_deadband``) a cylinder is a hydraulic
lock, and what its chambers read is no longer the arm's load: a cylinder resting on its end
stop (a boom fully up) keeps the pressure it was driven in with (the stop carries the excess),
and one standing on its seal friction (Coulomb, which the model's smooth friction law gives
only in motion) reads what the friction holds. The model, written with the measured pressures
at every sample and the tracked arm at every joint sample, then accelerates its arm by up to
5 rad/s^2 between samples where the machine stands still, and its base takes the reaction:
in the safe work campaign (trial 00003 with the limiter, the boom 1 mrad into its stop and
measured 3.6 mrad short of it) the modelled skid ran away at ~1 m/s^2 (50 resets of the
runaway bound) and the margin now read 0.0-0.25 for seconds while the truth stood at 0.41-0.7
(``docs/estimation.md``).

So where the arm tracker holds a joint at rest (its rate within ``hold_rate``) and the model's
spool of that joint is inside the overlap, the chamber that carries the load is set to the
pressure that holds the joint still under the model's gravity at the estimated pose (seed eq.
7; the other chamber keeps what was measured): the model's arm stays still, as the machine's
does, and its base is loaded by the arm's weight as the machine's is. Where the valve is open
and drives the joint into an end stop the tracker puts it near (within ``hold_stop_zone``: the
angle sensors' residual offset; at relief, a boom held up at full stroke), the open valve's
flow keeps the measured pressures (writing others there made the model's chambers swing by 26
MPa between samples, and the base's heave rate with them, in the quick campaign's trial 00004),
so the model's joint is put into its stop instead, deflected as far as the stop's spring must
be to carry what the pressures push beyond the gravity torque. What tips a machine at rest is
the arm's static moment, which does not depend on the chamber pressures (they are internal
forces). A joint that moves, or whose valve opens away from a stop, takes the measured
pressures again at its next sample. The payload regression takes the measured pressures before
this (``estimator._update_payload``); at the stops it excludes them itself
(``model.estimation.cylinders_in_stroke``).
"""

from __future__ import annotations

import math

import numpy as np

from tipover_monitor.model import packing as K
from tipover_monitor.model.ground import FN_F, FN_R, N_GA, ground_forces
from tipover_monitor.model.hydraulics import cylinder_length
from tipover_monitor.model.planar_dynamics import mcg
from tipover_monitor.model.state import (
    I_BOOM,
    I_P_BH,
    I_P_BR,
    I_P_SH,
    I_P_SR,
    I_S_BOOM,
    I_S_STICK,
    I_STICK,
)

# per joint (0 boom, 1 stick): its q index, cylinder block, spool, head and rod pressure in x
JOINTS = ((I_BOOM, K.CYL_BOOM, I_S_BOOM, I_P_BH, I_P_BR),
          (I_STICK, K.CYL_STICK, I_S_STICK, I_P_SH, I_P_SR))


def _gravity(P: np.ndarray, x: np.ndarray) -> np.ndarray:
    """G(q) of eq. (7) at the pose x[0:5] (turned by the slope packed in ``P``)."""
    G = np.empty(5)
    mcg(np.ascontiguousarray(x[0:5]), np.zeros(5), P, np.empty((7, 2)), np.empty((5, 5)),
        np.empty(5), G)
    return G


LOCK, STOP_LO, STOP_HI = 0, -1, 1     # how a held joint is held (held_joints)
RELEASE = 2.5   # a held joint is released beyond RELEASE * hold_rate: the tracker's rate at
                # rest scatters by ~0.012 rad/s (safe work, quick 00010), beyond 0.02 at one
                # sample in ten, and a hold that toggled let the read pressures kick the base


BEARING = 0.05  # each edge's share of the normal load for a hold: a base on one edge turns,
                # and what holds the arm to a turning base is not its static torque
SETTLED = 0.5   # s both edges must have borne before a hold starts: through a landing the
                # arm swings on its oil columns, and a hold switched on and off by the bounce
                # kept the pick-and-place estimate on its front edge for 3 s after it (the
                # estimation report, commands 70 ms late)


class ArmHold:
    """Which joints are held, from one sample to the next (the release's hysteresis)."""

    def __init__(self) -> None:
        self.n_samples = 0          # samples with a joint held
        self._fn = np.empty(N_GA)
        self.restart()

    def restart(self) -> None:
        """A new state (``estimator_init``: settled statically on its springs, as at the start):
        nothing held, no landing to wait out (bearing since the start). After a state loss the
        wait had let the read relief pressures of an arm resting in its stops throw each new
        state off its edges within 0.5 s (8 losses in a row, standard 00592)."""
        self.held = [False, False]
        self._bearing_since = -math.inf

    def apply(self, t: float, P: np.ndarray, x: np.ndarray, js: np.ndarray,
              strokes: np.ndarray, hold_rate: float, stop_zone: float) -> None:
        """``held_joints`` then ``hold`` on x at ``t`` (s), in place, while both edges of the
        modelled base bear at least ``BEARING`` of the load (the machine on its wheels), after
        an edge was off the ground once they have for ``SETTLED`` s."""
        ground_forces(x[0:5], x[5:10], x[10], x[11], P, self._fn)
        f_r, f_f = self._fn[FN_R], self._fn[FN_F]
        if not min(f_r, f_f) > BEARING * (f_r + f_f):
            self._bearing_since = math.inf
        elif not self._bearing_since <= t:
            self._bearing_since = t
        joints = (held_joints(P, x, js, strokes, hold_rate, stop_zone, self.held)
                  if t - self._bearing_since >= SETTLED else [])
        self.held = [any(j == k for j, _ in joints) for k in range(2)]
        self.n_samples += bool(joints)
        hold(P, x, joints, strokes)


def held_joints(P: np.ndarray, x: np.ndarray, js: np.ndarray, strokes: np.ndarray,
                hold_rate: float, stop_zone: float,
                was_held: list[bool] | None = None) -> list[tuple[int, int]]:
    """The joints (0 boom, 1 stick) their cylinder holds at rest, and how: (j, ``LOCK``) where
    the model's spool is inside the overlap (``P[DEADBAND]``: a hydraulic lock), (j,
    ``STOP_LO`` / ``STOP_HI``) where the valve is open but the tracked angle lies within
    ``stop_zone`` (rad) of that end stop (``strokes[j] = lo, hi``) and the chamber pressures
    in x push the joint into it (their torque beyond the gravity torque points into the stop:
    the stop carries the rest). At rest: the arm tracker's rate (``js[j] = q, qd, qdd``)
    within ``hold_rate`` (rad/s; 0: none), or within ``RELEASE`` times that for a joint
    ``was_held`` at the sample before."""
    if not hold_rate > 0.0:
        return []
    out = []
    G: np.ndarray | None = None
    for j in range(2):
        if not abs(js[j, 1]) <= hold_rate * (RELEASE if was_held and was_held[j] else 1.0):
            continue
        if abs(x[JOINTS[j][2]]) <= P[K.DEADBAND]:
            out.append((j, LOCK))
            continue
        q, (lo, hi) = js[j, 0], strokes[j]
        if not (q <= lo + stop_zone or q >= hi - stop_zone):
            continue
        if G is None:
            G = _gravity(P, x)
        f, dl = _pressure_force(P, x, j)
        excess = f * dl - G[JOINTS[j][0]]
        if q >= hi - stop_zone and excess > 0.0:
            out.append((j, STOP_HI))
        elif q <= lo + stop_zone and excess < 0.0:
            out.append((j, STOP_LO))
    return out


def _pressure_force(P: np.ndarray, x: np.ndarray, j: int) -> tuple[float, float]:
    """(F, dL/dtheta): the chamber pressures' force (N, along the stroke) on the cylinder of
    joint ``j`` at rest, and the stroke's rate per joint angle (m/rad) at x's pose."""
    f, _, dl = _cylinder(P, x, j)
    return f, dl


def _cylinder(P: np.ndarray, x: np.ndarray, j: int) -> tuple[float, float, float]:
    """(F, y, dL/dtheta) of joint ``j``'s cylinder at x: the pressures' force (N), the piston
    position y = L - closed length (m) and the stroke's rate per joint angle (m/rad)."""
    joint, off, _, i_h, i_r = JOINTS[j]
    length, dl = cylinder_length(float(x[joint]), P, off)
    return (float(x[i_h] * P[off + K.AH] - x[i_r] * P[off + K.AR]),
            float(length - P[off + K.LCLOSED]), float(dl))


def hold(P: np.ndarray, x: np.ndarray, joints: list[tuple[int, int]],
         strokes: np.ndarray) -> None:
    """Hold each of ``joints`` (``held_joints``) in place, at rest.

    ``LOCK``: the angle within its stroke (a model joint in its stop is put at the stop's
    edge, the stop spring relaxed) and the chamber pressures changed so that the cylinder's
    force balances the gravity torque there (``tau = F dL/dtheta = G``, eq. 7), on the loaded
    chamber (never below zero: the rest on the other). The static torque, not the one that
    zeroes the joint's acceleration in eq. 4 at x: tried, that lock followed the modelled
    base's own drift and held it 3 mrad from its rest (the margin 0.93 for a true 0.59).
    ``STOP_LO`` / ``STOP_HI``: the valve is open and its flow keeps the measured
    pressures, so the joint is put into the model's stop, deflected as far as its spring
    (``KSTOP``) must be to carry what the pressures push beyond the gravity torque."""
    if not joints:
        return
    for j, _ in joints:
        joint = JOINTS[j][0]
        x[joint] = min(max(float(x[joint]), strokes[j, 0]), strokes[j, 1])
    for j, how in joints:
        if how != LOCK:
            _into_stop(P, x, j, how)
    G = _gravity(P, x)
    for j, how in joints:
        if how != LOCK:
            continue
        joint, off, _, i_h, i_r = JOINTS[j]
        f, dl = _pressure_force(P, x, j)
        if dl == 0.0 or not np.isfinite(dl):
            continue
        a_h, a_r = P[off + K.AH], P[off + K.AR]
        df = float(G[joint]) / dl - f          # the cylinder force to add, N
        if x[i_h] * a_h >= x[i_r] * a_r:       # the head carries the load
            p_h = x[i_h] + df / a_h
            x[i_h] = max(p_h, 0.0)
            x[i_r] = max(x[i_r] - min(p_h, 0.0) * a_h / a_r, 0.0)
        else:
            p_r = x[i_r] - df / a_r
            x[i_r] = max(p_r, 0.0)
            x[i_h] = max(x[i_h] - min(p_r, 0.0) * a_r / a_h, 0.0)


def _into_stop(P: np.ndarray, x: np.ndarray, j: int, how: int) -> None:
    """Joint ``j`` into its ``how`` stop by the piston travel y beyond the stroke's end at
    which the stop spring and the pressures balance the gravity torque (``hydraulics``: the
    stop force -KSTOP (y - end)); a few Newton steps on the angle, G and dL/dtheta taken anew
    at each (the deflection is millimetres; one step leaves ~0.5 % of the torque). The
    angle's upper stop is the stroke's outer end (y = stroke) where the stroke grows with the
    angle."""
    joint, off = JOINTS[j][0], JOINTS[j][1]
    end: float | None = None
    for _ in range(4):
        f, y, dl = _cylinder(P, x, j)
        if dl == 0.0 or not np.isfinite(dl):
            return
        if end is None:
            end = float(P[off + K.STROKE]) if (how == STOP_HI) == (dl > 0.0) else 0.0
        target = end + (f - float(_gravity(P, x)[joint]) / dl) / P[off + K.KSTOP]
        x[joint] += (target - y) / dl
