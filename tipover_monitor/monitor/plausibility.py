# SPDX-License-Identifier: Apache-2.0
"""What the state estimator (``monitor/estimator.py``) takes for impossible in its base
estimate, and what it does about it: an unobserved skid rate that ran away is reset; a base
that no standing machine could have drops the state (STALE until it is initialized again)."""

from __future__ import annotations

import math

import numpy as np

from tipover_monitor.model import base_observer as BO
from tipover_monitor.model import kalman as KF

MAX_BASE_RATE = 2.0     # m/s, rad/s: no base moves like this and stands
MAX_SKID_RATE = 1.0     # m/s: beyond it the modelled sliding has run away (bound_skid)
MAX_PITCH = 0.6         # rad: beyond the overturn (0.35) with a slope


def bound_skid(x: np.ndarray, s: np.ndarray, Pc: np.ndarray, initial_std: float) -> bool:
    """The skid rate (x[5], s[S_QD1]) back to rest with its initial uncertainty where it has
    run beyond MAX_SKID_RATE; True if it had. Nothing measures it (no odometry; the
    accelerometer sees its changes, not itself), and on the seed's friction (mu_c 0.03) on a
    slope of a few hundredths the model's sliding runs away from the plant's: the truth slid at
    up to 0.3 m/s where the estimate ran to 2 m/s (MAX_BASE_RATE) and the whole state was
    dropped (STALE). In every 4th of the first 400 standard campaign trials the state was lost
    before the first lift-off 171 times in 42 trials, 75 of 83 of them on the skid rate alone;
    with this bound 21 times in 13 trials (heave or pitch rates). The skid rate moves the
    prediction little (friction forces of a few kN at the ground); the heave and pitch that
    the IMU does see are kept."""
    if abs(x[5]) <= MAX_SKID_RATE or not math.isfinite(x[5]):
        return False
    x[5] = 0.0
    s[BO.S_QD1] = 0.0
    Pc[BO.S_QD1, :] = 0.0
    Pc[:, BO.S_QD1] = 0.0
    Pc[BO.S_QD1, BO.S_QD1] = initial_std ** 2
    return True


def state_problem(x: np.ndarray, Pc: np.ndarray, max_heave: float) -> str | None:
    """What is impossible about the estimate, if anything: a filter that lost the base (a
    violent moment its linearisation could not follow) must not go on predicting."""
    code = KF.state_problem(x, Pc, MAX_BASE_RATE, MAX_PITCH, max_heave)
    if code == 0:
        return None
    if code == 1:
        return 'non-finite state'
    if code == 2:
        return f'base rates {np.round(x[5:8], 3).tolist()} beyond {MAX_BASE_RATE}'
    return f'base heave {x[1]:.3f} m, pitch {x[2]:.3f} rad impossible'
