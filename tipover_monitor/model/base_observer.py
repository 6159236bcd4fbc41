# SPDX-License-Identifier: Apache-2.0
"""Compiled pieces of the state estimator: the model run between samples, the base rows of its
linearisation, the IMU measurement model, and the Kalman filter algebra.

The base filter state ``s`` (:data:`N_S`) is

====  =========  ======  =========================================================
idx   name       unit    meaning
====  =========  ======  =========================================================
0     q2         m       heave of the pitch pivot G (seed Table I)
1     q3         rad     base pitch relative to the ground (+ raises the front edge B)
2     qd1        m/s     skid velocity along the ground
3     qd2        m/s     heave rate
4     qd3        rad/s   pitch rate
5     z_r        m       LuGre bristle deflection, rear (eq. 13)
6     z_f        m       LuGre bristle deflection, front (eq. 14)
7     slope      rad     ground inclination, seed convention (+ = rising to the front)
8     b_gyro     rad/s   bias of the IMU's pitch-axis gyro (REP 103 y axis)
====  =========  ======  =========================================================

The first seven live in the 18-state ``x`` (``state.py``: indices :data:`X_OF_S`); the model
integrates all of ``x`` between samples (eq. 4 with the ground forces of eq. 9-17 and the
hydraulics), so the base follows the measured arm and pressures through the model's dynamics.

IMU (REP 145, ``base_link``: x forward, y left, z up; planar). The IMU sits at ``r = (r_x,
r_z)`` in the base frame relative to G. In the ground frame (X forward along the ground, Y
normal), with ``R(q3)`` the base rotation and ``perp(a) = (-a_Y, a_X)``:

    a_P = (qdd1, qdd2) + qdd3 perp(R r) - qd3^2 R r          (acceleration of the IMU point)
    f_0 = a_P + g (sin slope, cos slope)                      (specific force: a - gravity)
    f_x = cos q3 f_0X + sin q3 f_0Y,  f_z = -sin q3 f_0X + cos q3 f_0Y     (body axes)
    w_y = -qd3 + b_gyro                                       (REP 103 pitch rate = -qd3)
    pitch_abs = -(q3 + slope)                                 (orientation, REP 103)

At rest on level ground the accelerometer reads (0, 0, +g). The accelerations qdd come from the
model's rhs; their dependence on ``s`` is the linearisation :func:`base_jacobian` provides.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from numba import njit
import numpy as np

from . import packing as K
from ._jit import Array
from .integrator import StepWork, make_step_work_nb, ros2_step
from .kalman import kalman_update
from .rhs import AUX_QDD, N_AUX, RhsWork, make_work_nb, rhs

S_Q2, S_Q3, S_QD1, S_QD2, S_QD3, S_ZR, S_ZF, S_SLOPE, S_BG = range(9)
N_S = 9
N_BASE = 7                       # the filter states that are part of x
X_OF_S = (1, 2, 5, 6, 7, 10, 11)  # x index of s[0..6]
FD_STEP = (1e-6, 1e-7, 1e-5, 1e-5, 1e-5, 1e-8, 1e-8)   # finite-difference steps of s[0..6]
N_DYN = 5                        # rows of J: qdd1, qdd2, qdd3, zd_r, zd_f
N_JAC = N_BASE + 1               # columns of J: s[0..6] and the slope (through gravity)
SLOPE_STEP = 1e-6                # rad, finite-difference step of the slope
COV_STEP = 1e-3                  # s: longest step of the covariance propagation
ALL_STATES = np.ones(N_S, dtype=np.bool_)
BASE_STATES = np.array([i < N_BASE for i in range(N_S)])
MAX_INFLATION = 25.0             # largest covariance inflation of one IMU update
# largest std of each filter state: heave 5 cm, pitch 0.05 rad, skid 1 m/s, heave rate 0.5 m/s,
# pitch rate 0.5 rad/s, bristles 2 mm, slope 0.3 rad, gyro bias 0.05 rad/s
MAX_STD = (0.05, 0.05, 1.0, 0.5, 0.5, 2e-3, 2e-3, 0.3, 0.05)

# IMU measurement vector
Z_GYRO, Z_FX, Z_FZ, Z_PITCH = range(4)

@njit(cache=True, nogil=True, error_model='numpy')
def read_base(x: Array, s: Array) -> None:
    for i in range(N_BASE):
        s[i] = x[X_OF_S[i]]


@njit(cache=True, nogil=True, error_model='numpy')
def write_base(s: Array, x: Array) -> None:
    for i in range(N_BASE):
        x[X_OF_S[i]] = s[i]


class Scratch(NamedTuple):
    """Scratch of :func:`advance` (held by the caller, reused)."""

    step: StepWork          # the integrator's step work
    rhs: RhsWork            # the rhs work
    x_new: Array            # (18,) next state
    xd: Array               # (18,) state derivative
    jd: Array               # (18,) its stiff diagonal
    xp: Array               # (18,) perturbed state of the finite differences
    d0: Array               # (N_DYN,) dynamics at x
    dp: Array               # (N_DYN,) dynamics at xp
    aux: Array              # (N_AUX,) outputs at xp


def make_scratch() -> Scratch:
    return make_scratch_nb()


@njit(cache=True, nogil=True, error_model='numpy')
def make_scratch_nb() -> Scratch:
    return Scratch(make_step_work_nb(), make_work_nb(), np.empty(18), np.empty(18),
                   np.empty(18), np.empty(18), np.empty(N_DYN), np.empty(N_DYN),
                   np.empty(N_AUX))


@njit(cache=True, nogil=True, error_model='numpy')
def propagate_with(x: Array, t0: float, t1: float, ut: Array, uv: Array, P: Array,
                   dt_max: float, S: StepWork, x_new: Array, aux: Array) -> bool:
    """Integrate ``x`` in place from t0 to t1 (absolute times; the command table (ut, uv) is
    looked up at absolute time) in equal ROS2 steps no longer than ``dt_max``. Returns False if
    the model diverged (``x`` is then left at the last good state)."""
    span = t1 - t0
    if span <= 0.0:
        return True
    n = int(math.ceil(span / dt_max - 1e-9))
    dt = span / n
    for k in range(n):
        if not ros2_step(x, t0 + k * dt, dt, ut, uv, P, x_new, aux, S):
            return False
        for j in range(18):
            if not math.isfinite(x_new[j]):
                return False
        for j in range(18):
            x[j] = x_new[j]
    return True


@njit(cache=True, nogil=True, error_model='numpy')
def propagate(x: Array, t0: float, t1: float, ut: Array, uv: Array, P: Array,
              dt_max: float) -> bool:
    """:func:`propagate_with` with scratch of its own."""
    return propagate_with(x, t0, t1, ut, uv, P, dt_max, make_step_work_nb(), np.empty(18),
                          np.empty(N_AUX))


@njit(cache=True, nogil=True, error_model='numpy')
def dynamics(x: Array, u: Array, P: Array, d: Array, aux: Array, xd: Array, jd: Array,
             W: RhsWork) -> bool:
    """d (N_DYN,) = (qdd1, qdd2, qdd3, zd_r, zd_f) and the model outputs ``aux`` at (x, u).
    Returns False if M is singular."""
    ok = rhs(x, u, P, xd, jd, aux, W)
    d[0], d[1], d[2] = xd[5], xd[6], xd[7]
    d[3], d[4] = xd[10], xd[11]
    return ok


@njit(cache=True, nogil=True, error_model='numpy')
def accelerations(x: Array, u: Array, P: Array, qdd: Array, aux: Array) -> bool:
    """qdd (5,) and the model outputs ``aux`` at (x, u). Returns False if M is singular."""
    d = np.empty(N_DYN)
    ok = dynamics(x, u, P, d, aux, np.empty(18), np.empty(18), make_work_nb())
    for i in range(5):
        qdd[i] = aux[AUX_QDD + i]
    return ok


@njit(cache=True, nogil=True, error_model='numpy')
def base_jacobian_with(x: Array, u: Array, P: Array, qdd0: Array, J: Array, aux: Array,
                       scratch: Scratch) -> bool:
    """qdd0 (5,) at x and J (N_DYN, N_JAC) = d(qdd1, qdd2, qdd3, zd_r, zd_f)/d(s[0..6], slope)
    by forward differences of the rhs (the slope turns gravity in frame 0: ``P[SLOPE]``,
    ``P[G_NORMAL]``, ``P[G_ALONG]``). Returns False if the model fails at x."""
    W, xd, jd, xp = scratch.rhs, scratch.xd, scratch.jd, scratch.xp
    d0, dp, auxp = scratch.d0, scratch.dp, scratch.aux
    if not dynamics(x, u, P, d0, aux, xd, jd, W):
        return False
    for i in range(5):
        qdd0[i] = aux[AUX_QDD + i]
    for j in range(18):
        xp[j] = x[j]
    for k in range(N_BASE):
        h = FD_STEP[k]
        xp[X_OF_S[k]] = x[X_OF_S[k]] + h
        if not dynamics(xp, u, P, dp, auxp, xd, jd, W):
            return False
        for i in range(N_DYN):
            J[i, k] = (dp[i] - d0[i]) / h
        xp[X_OF_S[k]] = x[X_OF_S[k]]
    slope = P[K.SLOPE]
    set_slope(P, slope + SLOPE_STEP)
    ok = dynamics(x, u, P, dp, auxp, xd, jd, W)
    set_slope(P, slope)
    for i in range(N_DYN):
        J[i, N_BASE] = (dp[i] - d0[i]) / SLOPE_STEP
    return ok


@njit(cache=True, nogil=True, error_model='numpy')
def set_slope(P: Array, slope: float) -> None:
    """The ground slope of the packed machine P, as ``packing.pack`` sets it."""
    g = P[K.GRAV]
    P[K.SLOPE] = slope
    P[K.G_NORMAL] = g * math.cos(slope)
    P[K.G_ALONG] = g * math.sin(slope)


@njit(cache=True, nogil=True, error_model='numpy')
def base_jacobian(x: Array, u: Array, P: Array, qdd0: Array, J: Array, aux: Array) -> bool:
    """:func:`base_jacobian_with` with scratch of its own."""
    return base_jacobian_with(x, u, P, qdd0, J, aux, make_scratch_nb())


@njit(cache=True, nogil=True, error_model='numpy')
def advance(x: Array, s: Array, Pc: Array, J: Array, qdd: Array, aux: Array, t0: float,
            t1: float, ut: Array, uv: Array, P: Array, dt_max: float, q_diag: Array,
            scratch: Scratch) -> bool:
    """The filter from t0 to t1: covariance through the linearisation ``J`` (at t0), the
    model integration of x, then s, qdd, aux and J at t1. Returns False if the model diverged
    or fails at the new state (x then stays at the last good one)."""
    write_base(s, x)
    set_slope(P, s[S_SLOPE])
    predict_covariance(Pc, J, t1 - t0, q_diag)
    ok = propagate_with(x, t0, t1, ut, uv, P, dt_max, scratch.step, scratch.x_new, aux)
    read_base(x, s)
    u = np.empty(2)
    n = ut.shape[0]
    u[0], u[1] = uv[n - 1, 0], uv[n - 1, 1]
    return base_jacobian_with(x, u, P, qdd, J, aux, scratch) and ok


@njit(cache=True, nogil=True, error_model='numpy')
def imu_signal(q3: float, qd3: float, qdd1: float, qdd2: float, qdd3: float, slope: float,
               b_g: float, r_x: float, r_z: float, g: float, out: Array) -> None:
    """[w_y, f_x, f_z, pitch_abs] of the IMU (module docstring) into ``out`` (4,)."""
    c, s = math.cos(q3), math.sin(q3)
    rx = c * r_x - s * r_z            # R r in the ground frame
    ry = s * r_x + c * r_z
    ax = qdd1 - qdd3 * ry - qd3 * qd3 * rx
    ay = qdd2 + qdd3 * rx - qd3 * qd3 * ry
    f0x = ax + g * math.sin(slope)
    f0y = ay + g * math.cos(slope)
    out[Z_GYRO] = -qd3 + b_g
    out[Z_FX] = c * f0x + s * f0y
    out[Z_FZ] = -s * f0x + c * f0y
    out[Z_PITCH] = -(q3 + slope)


@njit(cache=True, nogil=True, error_model='numpy')
def imu_h_and_jacobian(s: Array, qdd0: Array, J: Array, r_x: float, r_z: float, g: float,
                       h: Array, H: Array) -> None:
    """h (4,) at s and H (4, N_S) = dh/ds, with qdd linearised as qdd0 + J ds (through the
    model) and the rest of h exactly differentiated by central differences."""
    imu_signal(s[S_Q3], s[S_QD3], qdd0[0], qdd0[1], qdd0[2], s[S_SLOPE], s[S_BG], r_x, r_z, g,
               h)
    hp = np.empty(4)
    hm = np.empty(4)
    for k in range(N_S):
        e = 1e-6
        sp = s.copy()
        sm = s.copy()
        sp[k] += e
        sm[k] -= e
        dq = np.zeros(3)
        col = k if k < N_BASE else (N_BASE if k == S_SLOPE else -1)
        if col >= 0:
            for i in range(3):
                dq[i] = J[i, col] * e
        imu_signal(sp[S_Q3], sp[S_QD3], qdd0[0] + dq[0], qdd0[1] + dq[1], qdd0[2] + dq[2],
                   sp[S_SLOPE], sp[S_BG], r_x, r_z, g, hp)
        imu_signal(sm[S_Q3], sm[S_QD3], qdd0[0] - dq[0], qdd0[1] - dq[1], qdd0[2] - dq[2],
                   sm[S_SLOPE], sm[S_BG], r_x, r_z, g, hm)
        for i in range(4):
            H[i, k] = (hp[i] - hm[i]) / (2.0 * e)


@njit(cache=True, nogil=True, error_model='numpy')
def imu_update(x: Array, s: Array, Pc: Array, J: Array, qdd: Array, z: Array, rows: Array,
               var: Array, r_x: float, r_z: float, g: float, gate: float,
               mask: Array, step_q2: float = 0.0, step_q3: float = 0.0) -> float:
    """Kalman update with an IMU sample: measured z (m,) of the h rows ``rows`` (Z_*), their
    variances; writes the base back into x. Returns the normalized innovation squared.
    ``mask`` (N_S,) are the states the sample may move: :data:`ALL_STATES` while both edges
    bear, :data:`BASE_STATES` once one unloads (the springs no longer tie the base's pitch to
    the ground, so the IMU's absolute pitch cannot tell the slope from the tilt).

    An innovation beyond ``gate`` means the model has drifted from the plant faster than its
    process noise allows (a sliding or hopping base, an end-stop impact): the base dynamic
    states' covariance is inflated by nis / gate (fading memory) and the update applied then
    (the filter re-locks on the IMU), leaving the slope and the gyro bias alone (consider
    states: a violent moment must not move what is constant). Beyond ``MAX_INFLATION`` x
    ``gate`` the sample is an outlier the linearisation cannot absorb: skipped. With
    ``step_q2`` / ``step_q3`` > 0 so is, while both edges bear (``mask`` :data:`ALL_STATES`),
    an inflated update that would step the heave by more than ``step_q2`` (m) or the pitch by
    more than ``step_q3`` (rad): read as an accelerometer spike (an end-stop or release
    transient the model times differently), not a drift; with an edge unloaded a large
    correction re-locks a landing and is applied (the limit there too kept campaign trial
    standard 00021's modelled base hopping on an edge for 35 s at rest). The estimator passes
    ``EstimatorConfig.inflated_step_heave`` / ``inflated_step_pitch`` (5 mm, 5 mrad)."""
    h = np.empty(4)
    H = np.empty((4, N_S))
    imu_h_and_jacobian(s, qdd, J, r_x, r_z, g, h, H)
    m = rows.shape[0]
    y = np.empty(m)
    Hm = np.empty((m, N_S))
    for i in range(m):
        y[i] = z[i] - h[rows[i]]
        for k in range(N_S):
            Hm[i, k] = H[rows[i], k]
    nis = kalman_update(s, Pc, y, Hm, var, gate, mask)
    if gate < nis <= gate * MAX_INFLATION:
        limited = mask[S_SLOPE] and (step_q2 > 0.0 or step_q3 > 0.0)   # both edges bear
        if limited:
            s0 = s.copy()
            P0 = Pc.copy()
        r = math.sqrt(min(nis / gate, MAX_INFLATION))
        for i in range(N_BASE):
            for j in range(N_S):
                Pc[i, j] *= r
                Pc[j, i] *= r
        bound_covariance(Pc)
        kalman_update(s, Pc, y, Hm, var, math.inf, BASE_STATES)
        if limited and ((0.0 < step_q2 < abs(s[S_Q2] - s0[S_Q2]))
                        or (0.0 < step_q3 < abs(s[S_Q3] - s0[S_Q3]))):
            s[:] = s0
            Pc[:, :] = P0
    write_base(s, x)
    return nis


@njit(cache=True, nogil=True, error_model='numpy')
def clamp_bristles(s: Array, x: Array, z_max: float) -> None:
    """Keep the bristles inside the LuGre model's invariant set |z| <= mu_s / sigma0 (eq.
    13-14: from inside it z never leaves it); a Kalman correction could put them outside,
    where the friction would drive the slip on instead of resisting it."""
    for i in (S_ZR, S_ZF):
        if s[i] > z_max:
            s[i] = z_max
        elif s[i] < -z_max:
            s[i] = -z_max
    write_base(s, x)


@njit(cache=True, nogil=True, error_model='numpy')
def bound_covariance(Pc: Array) -> None:
    """No state less certain than :data:`MAX_STD` (rows and columns scaled down together, so
    Pc stays positive definite): an inflated covariance cannot grow without bound."""
    for i in range(N_S):
        v = Pc[i, i]
        cap = MAX_STD[i] * MAX_STD[i]
        if v > cap:
            r = math.sqrt(cap / v)
            for j in range(N_S):
                Pc[i, j] *= r
                Pc[j, i] *= r


@njit(cache=True, nogil=True, error_model='numpy')
def predict_covariance(Pc: Array, J: Array, dt: float, q_diag: Array) -> None:
    """Pc <- F Pc F^T + Q dt over ``dt`` in steps of at most COV_STEP, F = I + A h with A the
    base rows: dq2/dt = qd2, dq3/dt = qd3, d(qd1, qd2, qd3, z_r, z_f)/dt = J (ds, dslope) (the
    slope and the bias themselves: random walks). ``q_diag`` (N_S,) are the process noise
    densities."""
    if dt <= 0.0:
        return
    n = int(math.ceil(dt / COV_STEP - 1e-9))
    h = dt / n
    F = np.eye(N_S)
    F[S_Q2, S_QD2] += h
    F[S_Q3, S_QD3] += h
    rows = (S_QD1, S_QD2, S_QD3, S_ZR, S_ZF)
    for i in range(N_DYN):
        for k in range(N_BASE):
            F[rows[i], k] += J[i, k] * h
        F[rows[i], S_SLOPE] += J[i, N_BASE] * h
    for _ in range(n):
        Pn = F @ Pc @ F.T
        for i in range(N_S):
            Pn[i, i] += q_diag[i] * h
        for i in range(N_S):
            for j in range(N_S):
                Pc[i, j] = 0.5 * (Pn[i, j] + Pn[j, i])
