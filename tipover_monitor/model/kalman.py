# SPDX-License-Identifier: Apache-2.0
"""Kalman filter algebra of the estimator (compiled), the arm tracker (a
constant-acceleration filter per joint on the measured angles and controller rates) and its
write-back into the model's state."""

from __future__ import annotations

from numba import njit
import numpy as np

from ._jit import Array
from .planar_dynamics import mcg, solve_spd

ALL3 = np.array([True, True, True])


@njit(cache=True, nogil=True, error_model='numpy')
def kalman_update(s: Array, Pc: Array, y: Array, H: Array, R_diag: Array,
                  gate: float, updated: Array) -> float:
    """One update with innovation y = z - h (m,), H (m, n), diagonal R; Joseph form (valid
    for any gain), the gain's rows of the states not ``updated`` set to zero (Schmidt's
    consider states: their uncertainty still weighs the update, their values are left alone).

    Returns the normalized innovation squared; the update is skipped (state and covariance
    unchanged) if it exceeds ``gate`` (an outlier)."""
    m = y.shape[0]
    n = s.shape[0]
    Sm = H @ Pc @ H.T
    for i in range(m):
        Sm[i, i] += R_diag[i]
    Si = np.linalg.inv(Sm)
    nis = 0.0
    for i in range(m):
        for j in range(m):
            nis += y[i] * Si[i, j] * y[j]
    if not nis <= gate:
        return nis
    K = Pc @ H.T @ Si
    for i in range(n):
        if not updated[i]:          # a consider state (Schmidt): covariance kept, mean not
            for k in range(m):
                K[i, k] = 0.0
    ds = K @ y
    for i in range(n):
        s[i] += ds[i]
    IKH = np.eye(n) - K @ H
    Pn = IKH @ Pc @ IKH.T
    for i in range(n):
        for j in range(n):
            acc = 0.0
            for k in range(m):
                acc += K[i, k] * R_diag[k] * K[j, k]
            Pc[i, j] = Pn[i, j] + acc
    return nis


def odom_update(s: Array, Pc: Array, z: Array, var: Array) -> None:
    """Update of the base filter (``base_observer``: s[0:5] = heave, pitch, skid rate, heave
    rate, pitch rate) with odometry z = (q2, q3, qd1, qd2, qd3) of variances ``var``."""
    H = np.zeros((5, s.shape[0]))
    for i in range(5):
        H[i, i] = 1.0
    kalman_update(s, Pc, z - s[:5], H, var, np.inf, np.ones(s.shape[0], dtype=np.bool_))


@njit(cache=True, nogil=True, error_model='numpy')
def joint_predict(js: Array, Jp: Array, dt: float, jerk_psd: float) -> None:
    """js (2, 3): (q, qd, qdd) of boom and stick; Jp (2, 3, 3) covariances; white jerk of
    density ``jerk_psd`` (rad^2/s^5)."""
    if dt <= 0.0:
        return
    F = np.array([[1.0, dt, 0.5 * dt * dt], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    d2, d3, d4, d5 = dt * dt, dt ** 3, dt ** 4, dt ** 5
    Q = jerk_psd * np.array([[d5 / 20.0, d4 / 8.0, d3 / 6.0], [d4 / 8.0, d3 / 3.0, d2 / 2.0],
                             [d3 / 6.0, d2 / 2.0, dt]])
    for j in range(2):
        js[j] = F @ js[j]
        Jp[j] = F @ Jp[j] @ F.T + Q


@njit(cache=True, nogil=True, error_model='numpy')
def joint_update(js: Array, Jp: Array, q: Array, qd: Array, has_qd: bool, var_q: float,
                 var_qd: float) -> None:
    """Update both joints with measured angles q (2,) and, if ``has_qd``, rates qd (2,)."""
    for j in range(2):
        if has_qd:
            H = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
            y = np.array([q[j] - js[j, 0], qd[j] - js[j, 1]])
            R = np.array([var_q, var_qd])
        else:
            H = np.array([[1.0, 0.0, 0.0]])
            y = np.array([q[j] - js[j, 0]])
            R = np.array([var_q])
        s = js[j].copy()
        P = Jp[j].copy()
        kalman_update(s, P, y, H, R, np.inf, ALL3)
        js[j] = s
        Jp[j] = P


@njit(cache=True, nogil=True, error_model='numpy')
def write_arm(js: Array, x: Array, strokes: Array) -> None:
    """The arm tracker's angles and rates (``js[j] = q, qd, qdd``) into the state (q4, q5 at
    x[3:5], their rates at x[8:10]), each angle clamped to its cylinder's stroke
    (``strokes[j] = lo, hi`` rad) and a rate into the stop set to zero.

    A joint the tracker holds at or beyond one of its stops whose model joint is in that stop
    keeps the model's angle and rate: the model's stop spring carries what the measured
    pressures push against it (where the plant's stop lies a few mrad beyond the model's, as on
    the campaign's drawn cylinder geometries, the model's joint stays short of the plant's). A
    cylinder held against its stop (a stick fully in, a boom fully up) carries the load in the
    stop, and its pressures (up to the relief) no longer balance the arm; clamped to the stop's
    edge at every sample, the model's spring was relaxed, the pressures alone accelerated the
    model's arm at up to 12 rad/s^2, and the reaction rocked the modelled base off an edge
    while the machine stood still (campaign trial standard 00021: 18 state losses at rest). A
    tracker just inside the edge is written as tracked: allowing it 3 std (2.7 mrad) kept the
    boom of standard 00532 in the model's stop 3 mrad from the plant's, which rested outside it,
    and the state was lost four times before the lift-off. The stop includes its edge: the
    clamp puts a joint exactly there, and a strict "beyond the edge" then clamped it there at
    every later sample, its stop spring relaxed under the relief pressure (seen on standard
    00034, a perfect twin, as the stick pinned to its edge after its stop impact)."""
    for j in range(2):
        lo, hi = strokes[j, 0], strokes[j, 1]
        q, qd = js[j, 0], js[j, 1]
        if (q >= hi and x[3 + j] >= hi) or (q <= lo and x[3 + j] <= lo):
            continue
        if q < lo or q > hi:
            q = min(max(q, lo), hi)
            if (q == lo and qd < 0.0) or (q == hi and qd > 0.0):
                qd = 0.0
        x[3 + j] = q
        x[8 + j] = qd


@njit(cache=True, nogil=True, error_model='numpy')
def state_problem(x: Array, Pc: Array, max_rate: float, max_pitch: float,
                  max_heave: float) -> int:
    """0 if the base estimate is possible, else what is not: 1 a non-finite state or
    covariance, 2 a base rate (x[5:8]) beyond ``max_rate``, 3 the pitch beyond ``max_pitch``
    or the heave outside (0, ``max_heave``)."""
    for v in x:
        if not np.isfinite(v):
            return 1
    for v in Pc.ravel():
        if not np.isfinite(v):
            return 1
    for i in range(5, 8):
        if abs(x[i]) > max_rate:
            return 2
    if abs(x[2]) > max_pitch or not 0.0 < x[1] < max_heave:
        return 3
    return 0


@njit(cache=True, nogil=True, error_model='numpy')
def write_arm_conserving(js: Array, x: Array, strokes: Array, P: Array) -> None:
    """The arm tracker's angles and rates into x (``kalman.write_arm``), the base rates changed
    so that the base rows (q1-q3) of the generalized momentum M(q) qd (seed eq. 4) stay what
    the model had.

    Between two samples the model's arm moves under the measured pressures; where it moves
    otherwise than the tracker says (a payload or a pressure a little off, a sample late), the
    model's base took the reaction of the model's arm. The cylinders act on q4 and q5 alone,
    so they leave the base rows of M qd unchanged: correcting the arm's rates with the base's
    held (``kalman.write_arm`` alone) keeps the reaction to an arm motion that did not happen,
    and on the seed's low friction (mu_s 0.05) a standing machine's modelled skid ran away to
    1-2 m/s within a second (campaign trial standard 00148: the estimate then lost at the
    lift-off)."""
    qd4, qd5 = x[8], x[9]
    write_arm(js, x, strokes)
    d4, d5 = x[8] - qd4, x[9] - qd5
    if d4 == 0.0 and d5 == 0.0:
        return
    M = np.empty((5, 5))
    mcg(x[0:5], x[5:10], P, np.empty((7, 2)), M, np.empty(5), np.empty(5))
    b = np.empty(3)
    for i in range(3):
        b[i] = -(M[i, 3] * d4 + M[i, 4] * d5)
    dqb = np.empty(3)
    if solve_spd(M, b, 3, dqb, np.empty((5, 5)), np.empty(5)):
        for i in range(3):
            x[5 + i] += dqb[i]
