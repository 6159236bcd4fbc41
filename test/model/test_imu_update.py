# SPDX-License-Identifier: Apache-2.0
"""The IMU update of the base filter (``base_observer.imu_update``) against the filter written
out in numpy: a sample inside the gate is the plain Kalman update; one past the gate is applied
with the fading-memory inflation unless, with a step limit set and both edges bearing, it would
step the heave or the pitch further than the limit (then state and covariance stay); one past
``MAX_INFLATION`` x gate is skipped."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

from tipover_monitor.model import base_observer as BO
from tipover_monitor.model import load_machine

GATE = 40.0
R_X, R_Z, G = 0.4, 0.8, 9.81
ROWS = np.array([BO.Z_GYRO, BO.Z_FX, BO.Z_FZ, BO.Z_PITCH])
VAR = np.array([1e-6, 1e-3, 1e-3, 1e-6])
STEP = 5e-3              # the step limit measured on the campaigns (m and rad)


@pytest.fixture(scope='module')
def setup():
    machine = load_machine(payload=3000.0)
    x = np.zeros(18)
    x[0:5] = (0.0, 0.97, 0.002, 0.4, -1.6)
    qdd = np.empty(5)
    J = np.empty((BO.N_DYN, BO.N_JAC))
    assert BO.base_jacobian(x, np.zeros(2), machine.P.copy(), qdd, J, np.empty(BO.N_AUX))
    s = np.zeros(BO.N_S)
    BO.read_base(x, s)
    h = np.empty(4)
    H = np.empty((4, BO.N_S))
    BO.imu_h_and_jacobian(s, qdd, J, R_X, R_Z, G, h, H)
    return x, s, J, qdd, h, H


def covariance(stds, rho):
    """A positive definite Pc: the given standard deviations, correlation rho between every pair
    of the base states."""
    C = np.eye(BO.N_S)
    C[:BO.N_BASE, :BO.N_BASE] += rho * (1.0 - np.eye(BO.N_BASE))
    d = np.asarray(stds)
    return C * np.outer(d, d)


def reference(s, Pc, y, H, var, gate, mask, step):
    """The update as its docstring defines it, in numpy: (s, Pc, nis) after it."""
    S = H @ Pc @ H.T + np.diag(var)
    nis = float(y @ np.linalg.solve(S, y))
    if nis <= gate:
        K = Pc @ H.T @ np.linalg.inv(S) * mask[:, None]
    elif nis <= gate * BO.MAX_INFLATION:
        r = math.sqrt(nis / gate)
        Pi = Pc.copy()
        Pi[:BO.N_BASE, :] *= r
        Pi[:, :BO.N_BASE] *= r
        cap = np.array(BO.MAX_STD) ** 2
        for i in range(BO.N_S):
            if Pi[i, i] > cap[i]:
                k = math.sqrt(cap[i] / Pi[i, i])
                Pi[i, :] *= k
                Pi[:, i] *= k
        S = H @ Pi @ H.T + np.diag(var)
        K = Pi @ H.T @ np.linalg.inv(S) * BO.BASE_STATES[:, None]
        ds = K @ y
        big = step > 0.0 and (abs(ds[BO.S_Q2]) > step or abs(ds[BO.S_Q3]) > step)
        if big and mask[BO.S_SLOPE]:          # both edges bear: a spike, not a drift
            return s, Pc, nis
        Pc = Pi
    else:
        return s, Pc, nis
    IKH = np.eye(BO.N_S) - K @ H
    return s + K @ y, IKH @ Pc @ IKH.T + K @ np.diag(var) @ K.T, nis


@settings(max_examples=300, deadline=None)
@given(st.lists(st.floats(-3.0, 3.0), min_size=4, max_size=4),
       st.floats(-3.0, 1.0), st.floats(-0.15, 0.6), st.booleans(), st.sampled_from([0.0, STEP]))
def test_imu_update_is_the_gated_inflated_kalman_update(setup, y_log, scale_log, rho, bearing,
                                                        step):
    x0, s0, J, qdd, h, H = setup
    stds = np.array([2e-3, 2e-3, 0.05, 0.02, 0.02, 2e-4, 2e-4, 0.01, 1e-3]) * 10.0 ** scale_log
    Pc0 = covariance(stds, rho)
    sd = np.sqrt(np.diag(H @ Pc0 @ H.T) + VAR)
    y = np.sign(y_log) * 10.0 ** np.abs(y_log) * sd * 0.3   # from well inside to far past the gate
    z = h + y
    mask = BO.ALL_STATES if bearing else BO.BASE_STATES
    want_s, want_P, want_nis = reference(s0, Pc0, y, H, VAR, GATE, mask.astype(float), step)
    x, s, Pc = x0.copy(), s0.copy(), Pc0.copy()
    nis = BO.imu_update(x, s, Pc, J, qdd, z, ROWS, VAR, R_X, R_Z, G, GATE, mask, step, step)
    assert nis == pytest.approx(want_nis, rel=1e-6)
    assert np.allclose(s, want_s, rtol=1e-6, atol=1e-9)
    assert np.allclose(Pc, want_P, rtol=1e-6, atol=1e-12 * np.abs(Pc0).max())
    assert np.array_equal(x[list(BO.X_OF_S)], s[:BO.N_BASE])    # the base written back into x


def test_the_step_limit_leaves_a_large_inflated_step_out_only_while_both_edges_bear(setup):
    """The same past-the-gate pitch innovation: a small one is applied in full (the filter
    re-locks); ten times it is not applied at all with the limit set and both edges bearing (a
    spike, not a drift), and applied with an edge unloaded (the re-lock of a landing) or with
    no limit (the default)."""
    x0, s0, J, qdd, h, H = setup
    rows, var = np.array([BO.Z_PITCH]), np.array([1e-10])
    for y, mask, step, moved in ((-0.8 * STEP, BO.ALL_STATES, STEP, True),
                                 (-8.0 * STEP, BO.ALL_STATES, STEP, False),
                                 (-8.0 * STEP, BO.BASE_STATES, STEP, True),
                                 (-8.0 * STEP, BO.ALL_STATES, 0.0, True)):
        sd = abs(y) / math.sqrt(5.0 * GATE)               # nis = 5 gate: inflated
        Pc0 = covariance([1e-4, sd, 0.01, 0.01, 0.01, 1e-5, 1e-5, 1e-6, 1e-6], 0.0)
        x, s, Pc = x0.copy(), s0.copy(), Pc0.copy()
        nis = BO.imu_update(x, s, Pc, J, qdd, np.array([h[BO.Z_PITCH] + y]), rows, var,
                            R_X, R_Z, G, GATE, mask, step, step)
        assert GATE < nis < GATE * BO.MAX_INFLATION
        step_q3 = s[BO.S_Q3] - s0[BO.S_Q3]
        if moved:
            assert step_q3 == pytest.approx(-y, rel=1e-3)  # pitch = -(q3 + slope): q3 opposite
        else:
            assert np.array_equal(s, s0) and np.array_equal(Pc, Pc0)
            assert np.array_equal(x, x0)
