# SPDX-License-Identifier: Apache-2.0
"""Load charts at a pose: arm inverse kinematics, static rated and tipping loads, dynamic capacity.

ISO 10567 rates an excavator's lift capacity at a point as the smaller of 75 % of the static
tipping load and 87 % of the hydraulic lift capacity, on firm level ground. Here:

* static tipping load (:func:`static_tipping_load`): the payload at the grapple whose moment
  about the front edge B equals the restoring moment of the unloaded machine, base rigid and
  level (q2 = x0, q3 = 0); the gravity of the seed's eq. (7) balanced about B;
* tipping load on the suspension (:func:`suspension_tipping_load`): the largest payload for
  which the Kelvin-Voigt springs of eq. (9)-(10) still hold the base at rest with both edges
  loaded (:func:`~tipover_monitor.model.equilibrium.rest_state` stands);
* hydraulic capacity: the payload the boom and stick cylinders can hold at the relief
  pressure (their gravity torque equal to the cylinder force at relief times dL/dtheta);
* dynamic capacity (:func:`dynamic_capacity`): the largest payload for which neither edge
  lifts off while the arm makes a given valve-command motion from rest (full model, LuGre
  ground of eq. (11)-(16), hydraulics), found by bisection on the payload.

The arm pose for a grapple position comes from :func:`arm_ik` (closed form, within the joint
ranges the cylinder strokes allow, :func:`joint_range`). numpy / scipy and the model only:
usable by the monitor as well as by the validation report.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
import math

import numpy as np

from . import packing as K
from .equilibrium import rest_state, stroke_position
from .hydraulics import cylinder_length
from .machine import Machine
from .simulate import simulate
from .valve_profile import ValveProfile

TIPPING_FRACTION = 0.75
HYDRAULIC_FRACTION = 0.87
STOP_MARGIN = 0.05      # rad kept inside each cylinder end stop by :func:`joint_range`
_SCAN_STEP = 1e-3       # rad, joint-range scan that brackets the cylinder end stops
_RANGE_TOL = 1e-9       # rad: an IK solution this close outside a range is taken at its end


@dataclass(frozen=True)
class RatedLoad:
    """Loads in kg at one pose (inf where that limit does not bind)."""

    tipping: float
    hydraulic: float
    rated: float
    limited_by: str  # 'tipping' | 'hydraulic'
    reach: float     # m, grapple forward of the pivot G
    height: float    # m, grapple above the ground


def with_payload(machine: Machine, mass: float) -> Machine:
    """The same machine carrying ``mass`` kg at the grapple."""
    p = machine.params
    return machine.with_params(payload=replace(p.payload, mass=float(mass)))


def level_pose(machine: Machine, q4: float, q5: float) -> np.ndarray:
    """q (5,) of the rigid level base at rest (q1 = 0, q2 = x0, q3 = 0) with the arm at q4, q5."""
    return np.array([0.0, machine.params.kinematics.x0, 0.0, float(q4), float(q5)])


# -- arm geometry --------------------------------------------------------------------------
def inside_stroke(machine: Machine, joint: int, theta: float) -> bool:
    """The cylinder of ``joint`` (3 boom, 4 stick) within its stroke at angle ``theta``."""
    y, stroke = stroke_position(machine, joint, theta)
    return 0.0 <= y <= stroke


def _stop_angle(machine: Machine, joint: int, inside: float, outside: float) -> float:
    """Angle between ``inside`` and ``outside`` where the piston reaches an end stop."""
    for _ in range(60):  # bisection to ~1e-18 rad of the 1e-3 rad bracket
        mid = 0.5 * (inside + outside)
        inside, outside = (mid, outside) if inside_stroke(machine, joint, mid) else (inside,
                                                                                      mid)
    return inside


def joint_range(machine: Machine, joint: int, around: float,
                margin: float = STOP_MARGIN) -> tuple[float, float]:
    """(lo, hi) rad: the contiguous range of joint ``joint`` (3 boom q4, 4 stick q5) around
    ``around`` in which its cylinder stays within its stroke, ``margin`` inside the stops.

    The stroke y = L(theta) - closed length from the cylinder geometry (``hydraulics.py``);
    the stops are bracketed by a 1e-3 rad scan and located by bisection. Raises ValueError if
    ``around`` itself is outside the stroke.
    """
    if not inside_stroke(machine, joint, around):
        raise ValueError(f'joint {joint} angle {around:.3f} rad is outside its cylinder stroke')
    ends = []
    for sign in (-1.0, 1.0):
        theta = around
        while abs(theta - around) < 2.0 * math.pi:
            step = theta + sign * _SCAN_STEP
            if not inside_stroke(machine, joint, step):
                ends.append(_stop_angle(machine, joint, theta, step))
                break
            theta = step
        else:
            ends.append(theta)
    return ends[0] + margin, ends[1] - margin


def _arm_plane(machine: Machine) -> tuple[np.ndarray, float, float]:
    """Boom foot O3 as (forward, up), the boom's direction angle at q4 = 0, and the sense
    (+1 / -1) in which q4 turns it, all on the rigid level base (seed Table I)."""
    f0 = machine.frames(level_pose(machine, 0.0, 0.0))
    f1 = machine.frames(level_pose(machine, 0.1, 0.0))
    foot = f0[3, :3, 3]

    def angle(frames: np.ndarray) -> float:
        d = frames[4, :3, 0]  # x axis of frame 4: along the boom
        return math.atan2(d[0], d[2])

    phi0 = angle(f0)
    turn = math.remainder(angle(f1) - phi0, 2.0 * math.pi)
    return np.array([foot[2], foot[0]]), phi0, math.copysign(1.0, turn)


def arm_ik(machine: Machine, reach: float, height: float, lim4: tuple[float, float],
           lim5: tuple[float, float]) -> tuple[float, float] | None:
    """(q4, q5) putting the grapple at ``reach`` m forward of the pivot G and ``height`` m
    above the ground on the rigid level base, within ``lim4`` and ``lim5``; None if no pose
    reaches it there.

    Closed form for the two-link boom (a4) + stick (a5) chain of Table I: the stick angle from
    the law of cosines, the boom angle from the direction of the target; of the two
    elbow branches the one inside the ranges (nearest their centres if both are).
    """
    k = machine.params.kinematics
    foot, phi0, sense = _arm_plane(machine)
    df, du = reach - foot[0], height - foot[1]
    c5 = (df * df + du * du - k.a4 ** 2 - k.a5 ** 2) / (2.0 * k.a4 * k.a5)
    if abs(c5) > 1.0 + 1e-12:  # beyond the stretched (or folded) arm
        return None
    c5 = min(max(c5, -1.0), 1.0)
    best: tuple[float, float] | None = None
    best_cost = math.inf
    for branch in (1.0, -1.0):
        t5 = branch * math.acos(c5)  # stick relative to the boom, in the arm plane
        t4 = math.atan2(du, df) - math.atan2(k.a5 * math.sin(t5), k.a4 + k.a5 * math.cos(t5))
        q4 = math.remainder((t4 - phi0) * sense, 2.0 * math.pi)
        q5 = math.remainder(t5 * sense, 2.0 * math.pi)
        if not (lim4[0] - _RANGE_TOL <= q4 <= lim4[1] + _RANGE_TOL and
                lim5[0] - _RANGE_TOL <= q5 <= lim5[1] + _RANGE_TOL):
            continue
        q4, q5 = min(max(q4, lim4[0]), lim4[1]), min(max(q5, lim5[0]), lim5[1])
        cost = sum(abs(q - 0.5 * (lo + hi)) / (hi - lo) for q, (lo, hi)
                   in ((q4, lim4), (q5, lim5)))
        if cost < best_cost:
            best, best_cost = (q4, q5), cost
    return best


# -- static loads ----------------------------------------------------------------------------
def static_tipping_load(machine: Machine, q4: float, q5: float) -> float:
    """Payload (kg) that tips the rigid level base over the front edge B at the arm pose.

    Moment balance about B of the gravity forces (eq. 7): the unloaded machine's weight at its
    CoM, m0 g (b_f - z_com), against the payload's at the grapple, m g (z_grapple - b_f).
    inf when the grapple is not forward of B (no payload tips it forward).
    """
    p = machine.params
    bare = with_payload(machine, 0.0)
    q = level_pose(machine, q4, q5)
    xb = p.kinematics.bf
    g = p.gravity
    restoring = bare.total_mass * g * (xb - bare.com(q)[2])  # N m about B
    arm = bare.grapple_point(q)[2] - xb
    return restoring / (g * arm) if arm > 0 else math.inf


def stands(machine: Machine, q4: float, q5: float, mass: float) -> bool:
    """True if the compliant machine carrying ``mass`` kg rests at (q4, q5) on both edges."""
    try:
        rest_state(with_payload(machine, mass), q4, q5)
    except ValueError:
        return False
    return True


def suspension_tipping_load(machine: Machine, q4: float, q5: float, hi: float,
                            tol: float) -> float:
    """Largest payload (kg, to ``tol``) the pose holds at rest on the compliant suspension.

    Bisection on :func:`stands` (static equilibrium on the springs of eq. 9-10, both normal
    forces positive), starting from the bracket [0, ``hi``] and doubling ``hi`` while it still
    stands. 0 if the unloaded machine does not stand.
    """
    if not stands(machine, q4, q5, 0.0):
        return 0.0
    lo = 0.0
    while stands(machine, q4, q5, hi):
        lo, hi = hi, 2 * hi
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stands(machine, q4, q5, mid) else (lo, mid)
    return lo


def rated_load(machine: Machine, q4: float, q5: float) -> RatedLoad:
    """Static rated load at the arm pose (q4, q5) for ``machine`` (its payload is ignored)."""
    bare = with_payload(machine, 0.0)
    unit = with_payload(machine, 1.0)
    q = level_pose(machine, q4, q5)
    tipping = static_tipping_load(machine, q4, q5)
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
    grapple = bare.grapple_point(q)
    return RatedLoad(tipping=tipping, hydraulic=hyd, rated=min(a, b),
                     limited_by='tipping' if a <= b else 'hydraulic',
                     reach=float(grapple[2]), height=float(grapple[0]))


# -- dynamic capacity ------------------------------------------------------------------------
@dataclass(frozen=True)
class StopMotion:
    """A motion of fixed spool command from rest, then a spool stop: the command ramps in over
    ``ramp`` s from ``t0``, holds, ramps out (``hold`` s from the start of the ramp-in to the
    end of the ramp-out), and ``after`` s are simulated after it."""

    t0: float = 0.2      # s, command starts
    hold: float = 0.8    # s, from the start of the ramp-in to the end of the ramp-out
    ramp: float = 0.15   # s, joystick ramp in and out (the stop)
    after: float = 2.0   # s simulated after the stop

    def profile(self, u_boom: float, u_stick: float) -> ValveProfile:
        return ValveProfile.from_segments([(self.t0, self.t0 + self.hold, u_boom, u_stick)],
                                          ramp=self.ramp)

    @property
    def t_end(self) -> float:
        return self.t0 + self.hold + self.after


def keeps_down(machine: Machine, q4: float, q5: float, mass: float, profile: ValveProfile,
               t_end: float, sample_dt: float = 0.02) -> bool:
    """True if, carrying ``mass`` kg from rest at (q4, q5), the machine runs ``profile`` for
    ``t_end`` s without overturning and with neither edge lifting off (False if the pose
    does not even stand)."""
    loaded = with_payload(machine, mass)
    try:
        x0 = rest_state(loaded, q4, q5)
    except ValueError:
        return False
    r = simulate(loaded, x0, profile, t_end, sample_dt=sample_dt)
    return r.status == 'ok' and not math.isfinite(r.t_first_lift)


@dataclass(frozen=True)
class Capacity:
    """Result of :func:`dynamic_capacity`: ``mass`` passes (kg), ``fails`` is the lightest
    payload tried that lifted an edge (inf if ``upper`` itself passed), ``n_sims`` runs."""

    mass: float
    fails: float
    n_sims: int


def dynamic_capacity(machine: Machine, q4: float, q5: float, profile: ValveProfile,
                     t_end: float, upper: float, tol: float) -> Capacity:
    """Largest payload in [0, ``upper``] kg (to ``tol``) with no lift-off of either edge during
    ``profile`` and the ``t_end`` s run (:func:`keeps_down`), by bisection.

    Assumes lift-off is monotone in the payload across the bracket (heavier lifts sooner);
    returns mass 0 if even the unloaded machine lifts, ``upper`` if ``upper`` keeps down.
    """
    if not keeps_down(machine, q4, q5, 0.0, profile, t_end):
        return Capacity(0.0, 0.0, 1)
    if keeps_down(machine, q4, q5, upper, profile, t_end):
        return Capacity(upper, math.inf, 2)
    lo, hi, n = 0.0, upper, 2
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        n += 1
        lo, hi = (mid, hi) if keeps_down(machine, q4, q5, mid, profile, t_end) else (lo, mid)
    return Capacity(lo, hi, n)
