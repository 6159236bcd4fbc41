# SPDX-License-Identifier: Apache-2.0
"""The full model as one state derivative ``xd = f(t, x, u, P)`` (layout: ``state.py``).

Mechanics eq. (4): ``M(q) qdd = tau - C(q, qd) - G(q) - tau_ext(q, qd, z)`` with tau the
cylinder torques on q4, q5 (``hydraulics.py``) and tau_ext the ground (``ground.py``).
In the ``no_skid`` ground model q1 is held (qdd1 = 0) and the horizontal ground force is the
constraint force, reported in the friction slots split in proportion to the normal forces.
"""

from __future__ import annotations

import math

from numba import njit
import numpy as np

from . import ground as GR
from . import hydraulics as HY
from . import packing as K
from ._jit import kernel
from .planar_dynamics import body_points_cs, mcg_at_points, solve_spd

AUX_G = 0
AUX_HB = GR.N_GA
AUX_HS = AUX_HB + HY.N_HY
AUX_QDD = AUX_HS + HY.N_HY
N_AUX = AUX_QDD + 5
N_WORK = 16  # scratch arrays, see make_work()


def make_work() -> tuple:
    """Scratch for :func:`rhs`: a tuple of separate, exactly sized C-contiguous arrays, so the
    hot path takes no views (each view costs a reference-count round trip): 0 points (7, 2),
    1 Jacobian (3, 5), 2 M, 3 reduced M, 4 Cholesky factor (5, 5), 5-10 the vectors C, G, b,
    y, bs, qdd (5,), 11-12 q, qd (5,), 13 ground outputs (N_GA,), 14-15 boom and stick
    hydraulics (N_HY,)."""
    return make_work_nb()


@njit(cache=True, nogil=True)
def make_work_nb():
    """:func:`make_work` for compiled callers."""
    return (np.zeros((7, 2)), np.zeros((3, 5)), np.zeros((5, 5)), np.zeros((5, 5)),
            np.zeros((5, 5)), np.zeros(5), np.zeros(5), np.zeros(5), np.zeros(5), np.zeros(5),
            np.zeros(5), np.zeros(5), np.zeros(5), np.zeros(GR.N_GA), np.zeros(HY.N_HY),
            np.zeros(HY.N_HY))


@kernel
def rhs(x, u, P, xd, jd, aux, W):
    """State derivative ``xd`` (18,), diagonal stiff Jacobian ``jd`` (18,), outputs ``aux``.

    ``u`` = (u_boom, u_stick), clipped to [-1, 1]; ``W`` is scratch from :func:`make_work` (no
    allocation in the hot path). Returns False if M is not positive definite or qdd not finite.
    """
    pts, M, Ms, L = W[0], W[2], W[3], W[4]   # W[1]: mcg's Jacobian scratch, unused here
    C, G, b, y, bs, qdd = W[5], W[6], W[7], W[8], W[9], W[10]
    q, qd, g_out, hb, hs = W[11], W[12], W[13], W[14], W[15]
    for i in range(5):
        q[i] = x[i]
        qd[i] = x[5 + i]
    # each joint angle's cosine and sine once, shared by the kinematics, the ground and the
    # cylinder geometry (6 of the 12 trigonometric calls of the separate kernels)
    c3, s3 = math.cos(x[2]), math.sin(x[2])
    c4, s4 = math.cos(x[3]), math.sin(x[3])
    c5, s5 = math.cos(x[4]), math.sin(x[4])
    body_points_cs(x[0], x[1], c3, s3, c4, s4, c5, s5, P, pts)
    mcg_at_points(qd, P, pts, M, C, G)
    GR.ground_forces_cs(q, qd, x[10], x[11], s3, c3, P, g_out)
    for i in range(18):
        jd[i] = 0.0
    tau4 = 0.0
    tau5 = 0.0
    if P[K.HYD_ON] != 0.0:
        d_b = HY.meter_in_demand(x[12], P, K.CYL_BOOM)
        d_s = HY.meter_in_demand(x[13], P, K.CYL_STICK)
        demand = d_b + d_s
        k_share = 1.0 if demand <= P[K.QPUMP] else P[K.QPUMP] / demand
        HY.cylinder_rates_cs(c4, s4, qd[3], x[12], x[14], x[15], k_share, P, K.CYL_BOOM, hb)
        HY.cylinder_rates_cs(c5, s5, qd[4], x[13], x[16], x[17], k_share, P, K.CYL_STICK, hs)
        tau4 = hb[HY.TAU]
        tau5 = hs[HY.TAU]
        tau_s = P[K.TAU_SPOOL]
        for k in range(2):
            uk = min(max(u[k], -1.0), 1.0)
            xd[12 + k] = (uk - x[12 + k]) / tau_s
            jd[12 + k] = -1.0 / tau_s
        xd[14], xd[15] = hb[HY.PD_H], hb[HY.PD_R]
        xd[16], xd[17] = hs[HY.PD_H], hs[HY.PD_R]
        jd[14], jd[15] = hb[HY.J_H], hb[HY.J_R]
        jd[16], jd[17] = hs[HY.J_H], hs[HY.J_R]
    else:
        for i in range(12, 18):
            xd[i] = 0.0
        for i in range(HY.N_HY):
            hb[i] = 0.0
            hs[i] = 0.0
    for i in range(5):
        b[i] = -C[i] - G[i] - g_out[GR.TAU0 + i]
    b[3] += tau4
    b[4] += tau5
    ok = True
    if int(P[K.GROUND]) == 2:  # no skid: q1 held, solve the 4 x 4 block
        for i in range(4):
            bs[i] = b[i + 1]
            for j in range(4):
                Ms[i, j] = M[i + 1, j + 1]
        ok = solve_spd(Ms, bs, 4, qdd[1:], L, y)
        qdd[0] = 0.0
        lam = C[0] + G[0] + g_out[GR.TAU0]
        for j in range(1, 5):
            lam += M[0, j] * qdd[j]
        fn = g_out[GR.FN_R] + g_out[GR.FN_F]
        if fn > 0.0:  # horizontal ground force on the machine is lam; F^f = -lam, split by F^n
            g_out[GR.FF_R] = -lam * g_out[GR.FN_R] / fn
            g_out[GR.FF_F] = -lam * g_out[GR.FN_F] / fn
        xd[0] = 0.0
    else:
        ok = solve_spd(M, b, 5, qdd, L, y)
        xd[0] = qd[0]
    for i in range(1, 5):
        xd[i] = qd[i]
    for i in range(5):
        xd[5 + i] = qdd[i]
    if int(P[K.GROUND]) == 2:
        xd[5] = 0.0
    xd[10] = g_out[GR.ZD_R]
    xd[11] = g_out[GR.ZD_F]
    jd[10] = g_out[GR.JZ_R]
    jd[11] = g_out[GR.JZ_F]
    for i in range(GR.N_GA):
        aux[AUX_G + i] = g_out[i]
    for i in range(HY.N_HY):
        aux[AUX_HB + i] = hb[i]
        aux[AUX_HS + i] = hs[i]
    for i in range(5):
        aux[AUX_QDD + i] = qdd[i]
    return ok and math.isfinite(qdd[0] + qdd[1] + qdd[2] + qdd[3] + qdd[4])
