# SPDX-License-Identifier: Apache-2.0
"""Linearisation of the full model about a state: Jacobian and the vertical (heave) mode."""

from __future__ import annotations

import numpy as np

from .machine import Machine
from .rhs import N_AUX, make_work, rhs
from .state import N_X

# central-difference steps per state (m, rad, m/s, rad/s, bristle m, spool, Pa)
STEPS = np.array([1e-6] * 10 + [1e-9] * 2 + [1e-6] * 2 + [10.0] * 4)
# the LuGre bristle states are left out of modal analysis: |v| is not differentiable at v = 0
NO_BRISTLES = [1, 2, 3, 4, 6, 7, 8, 9, 12, 13, 14, 15, 16, 17]


def state_jacobian(machine: Machine, x0: np.ndarray, u: np.ndarray | None = None) -> np.ndarray:
    """d f / d x at (x0, u) by central differences, (18, 18)."""
    P = machine.P
    uu = np.zeros(2) if u is None else np.asarray(u, float)
    xd, jd, aux, W = np.empty(N_X), np.empty(N_X), np.empty(N_AUX), make_work()

    def f(x: np.ndarray) -> np.ndarray:
        rhs(np.ascontiguousarray(x), uu, P, xd, jd, aux, W)
        return xd.copy()

    A = np.empty((N_X, N_X))
    for j in range(N_X):
        d = np.zeros(N_X)
        d[j] = STEPS[j]
        A[:, j] = (f(x0 + d) - f(x0 - d)) / (2 * STEPS[j])
    return A


def heave_mode(machine: Machine, x0: np.ndarray) -> tuple[float, float]:
    """Frequency (Hz) and damping ratio of the vertical mode of the linearised full model at
    rest: the oscillatory eigenvalue whose eigenvector has the largest heave (q2) share."""
    A = state_jacobian(machine, x0)
    w, V = np.linalg.eig(A[np.ix_(NO_BRISTLES, NO_BRISTLES)])
    k = max((i for i in range(len(w)) if abs(w[i].imag) > 1e-6), key=lambda i: abs(V[0, i]))
    lam = w[k]
    return float(abs(lam) / (2 * np.pi)), float(-lam.real / abs(lam))
