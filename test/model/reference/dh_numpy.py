# SPDX-License-Identifier: Apache-2.0
"""Plain numpy forward kinematics of Table I (reference for frames, edges and CoMs).

Each transform is the literal product Rz(theta) Tz(d) Tx(a) Rx(alpha); nothing is
pre-simplified, so a transcription slip in the core and here would have to coincide.
"""

import numpy as np

from . import params as P


def rot_z(t):
    c, s = np.cos(t), np.sin(t)
    m = np.eye(4, dtype=np.result_type(t, float))
    m[0, 0], m[0, 1], m[1, 0], m[1, 1] = c, -s, s, c
    return m


def rot_x(t):
    c, s = np.cos(t), np.sin(t)
    m = np.eye(4, dtype=np.result_type(t, float))
    m[1, 1], m[1, 2], m[2, 1], m[2, 2] = c, -s, s, c
    return m


def trans(x=0.0, y=0.0, z=0.0):
    m = np.eye(4, dtype=np.result_type(x, y, z, float))
    m[0, 3], m[1, 3], m[2, 3] = x, y, z
    return m


def dh(theta, d, a, alpha):
    """Standard DH link transform T_{i-1,i}."""
    return rot_z(theta) @ trans(z=d) @ trans(x=a) @ rot_x(alpha)


def frames(q):
    """(6, 4, 4) transforms of frames 1, 2, 3a, 3, 4, 5 in frame 0."""
    q = np.asarray(q)
    out = []
    t = np.eye(4, dtype=np.result_type(q, float))
    for (_, theta, d, a, alpha, kind), j in zip(P.DH_ROWS, P.DH_JOINT, strict=True):
        if kind == 'P':
            d = d + q[j]
        elif kind == 'R':
            theta = theta + q[j]
        t = t @ dh(theta, d, a, alpha)
        out.append(t)
    return np.array(out)


def edge_points(q):
    """(2, 3) rear edge A and front edge B: G -/+ b * x3 axis, G = origin of frame 2."""
    f = frames(q)
    g = f[1, :3, 3]
    x3 = f[3, :3, 0]
    return np.array([g - P.B_R * x3, g + P.B_F * x3])


def point_masses(q, payload=P.DEFAULT_PAYLOAD):
    """List of (mass, position in frame 0) of the three CoGs and the payload."""
    f = frames(q)
    out = []
    for _, fi, m, _, r in P.BODIES:
        out.append((m, f[fi, :3, :3] @ np.asarray(r) + f[fi, :3, 3]))
    out.append((payload, f[P.PAYLOAD_FRAME, :3, 3].copy()))
    return out


def com(q, payload=P.DEFAULT_PAYLOAD):
    """Whole-machine CoM (incl. payload) in frame 0."""
    pm = point_masses(q, payload)
    mtot = sum(m for m, _ in pm)
    return sum(m * p for m, p in pm) / mtot


def potential_energy(q, payload=P.DEFAULT_PAYLOAD):
    """V = -sum m g . p_com (zero at the frame-0 origin height)."""
    return float(-sum(m * P.G_VEC @ p for m, p in point_masses(q, payload)))


def payload_jacobian(q, h=1e-20):
    """(3, 5) Jacobian of the grapple (frame 5 origin) position, by complex step."""
    q = np.asarray(q, dtype=float)
    jac = np.zeros((3, 5))
    for k in range(5):
        dq = np.zeros(5, dtype=complex)
        dq[k] = 1j * h
        jac[:, k] = frames(q + dq)[P.PAYLOAD_FRAME, :3, 3].imag / h
    return jac
