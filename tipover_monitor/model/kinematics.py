# SPDX-License-Identifier: Apache-2.0
"""Forward kinematics from the seed's DH table (Table I) with its two virtual prismatic links.

Standard DH, ``T_{i-1,i} = Rz(theta) Tz(d) Tx(a) Rx(alpha)``, rows 1, 2, 3a, 3, 4, 5:

====  ========  =====  ====  ========
row   theta     d      a     alpha
====  ========  =====  ====  ========
1     pi/2      q1     0     pi/2     virtual prismatic: skid along z0 (forward)
2     pi/2      q2     0     pi/2     virtual prismatic: heave along x0 (up)
3a    q3        0      a3    -pi/2    base pitch about y0 at the pivot G = origin of frame 2
3     0         d3     0     pi/2     fixed: frame 3 at the boom foot
4     q4        0      a4    0        boom
5     q5        0      a5    0        stick; frame 5 origin = grapple
====  ========  =====  ====  ========

Frame 0: x0 up, z0 forward, y0 lateral; positive q3 raises the front edge B. Everything here
is in the seed's frame 0; conversion to REP 103 happens only in ``tipover_monitor.conversions``.
"""

from __future__ import annotations

import numpy as np

from .params import MachineParams

HALF_PI = 0.5 * np.pi


def dh(theta: float, d: float, a: float, alpha: float) -> np.ndarray:
    """Homogeneous transform Rz(theta) Tz(d) Tx(a) Rx(alpha)."""
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct],
                     [st, ct * ca, -ct * sa, a * st],
                     [0.0, sa, ca, d],
                     [0.0, 0.0, 0.0, 1.0]])


def dh_rows(q: np.ndarray, p: MachineParams) -> list[tuple[float, float, float, float]]:
    """Table I rows (theta, d, a, alpha) at q."""
    k = p.kinematics
    return [(HALF_PI, q[0], 0.0, HALF_PI),
            (HALF_PI, q[1], 0.0, HALF_PI),
            (q[2], 0.0, k.a3, -HALF_PI),
            (0.0, k.d3, 0.0, HALF_PI),
            (q[3], 0.0, k.a4, 0.0),
            (q[4], 0.0, k.a5, 0.0)]


def frames(q: np.ndarray, p: MachineParams) -> np.ndarray:
    """(6, 4, 4) transforms of frames 1, 2, 3a, 3, 4, 5 in frame 0."""
    out = np.empty((6, 4, 4))
    T = np.eye(4)
    for i, row in enumerate(dh_rows(np.asarray(q, dtype=float), p)):
        T = T @ dh(*row)
        out[i] = T
    return out


def link_frames(q: np.ndarray, p: MachineParams) -> np.ndarray:
    """(5, 4, 4) frames of the five joints' links 1..5 (link 3 = frame 3, after the fixed row)."""
    f = frames(q, p)
    return f[[0, 1, 3, 4, 5]]


def edge_points(q: np.ndarray, p: MachineParams) -> np.ndarray:
    """(2, 3) rear edge A and front edge B in frame 0: G -/+ b along the base's x axis."""
    f = frames(q, p)
    g = f[1, :3, 3]
    x3 = f[3, :3, 0]
    return np.array([g - p.kinematics.br * x3, g + p.kinematics.bf * x3])


def grapple_point(q: np.ndarray, p: MachineParams) -> np.ndarray:
    """(3,) grapple (origin of frame 5) in frame 0."""
    return frames(q, p)[5, :3, 3]


def boom_foot_point(q: np.ndarray, p: MachineParams) -> np.ndarray:
    """(3,) boom foot (origin of frame 3) in frame 0."""
    return frames(q, p)[3, :3, 3]


def link_coms(q: np.ndarray, p: MachineParams) -> tuple[np.ndarray, np.ndarray]:
    """Masses (4,) and CoG positions (4, 3) in frame 0 of base, boom, stick, payload."""
    f = frames(q, p)
    bodies = [(p.base, f[3]), (p.boom, f[4]), (p.stick, f[5])]
    masses = [b.mass for b, _ in bodies] + [p.payload.mass]
    pos = [T[:3, :3] @ np.array(b.com) + T[:3, 3] for b, T in bodies]
    pos.append(f[5][:3, :3] @ np.array(p.payload.com) + f[5][:3, 3])
    return np.array(masses), np.array(pos)


def com(q: np.ndarray, p: MachineParams) -> np.ndarray:
    """(3,) whole-machine CoM including the payload, frame 0."""
    m, r = link_coms(q, p)
    return (m[:, None] * r).sum(axis=0) / m.sum()
