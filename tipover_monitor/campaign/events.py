# SPDX-License-Identifier: Apache-2.0
"""What counts in a trial, from its risk timeline and the plant's truth (one definition, used
by the trial record and by the threshold sweep alike).

* *warning stretch*: consecutive risk outputs at WARNING..TIPPING (STALE/UNKNOWN are not a
  warning); ``(start, end)`` on the run's clock, ``end`` the first output below again;
* *detected*: a warning stretch within one prediction horizon before the plant's first
  lift-off (it overlaps ``[t_lift - horizon, t_lift]``: the monitor said "an edge unloads
  within the horizon" or "the margin falls below the warning margin" in time); the *lead*
  counts from the start of the last such stretch (the latest onset: a warning that came and
  went and came back counts from its last coming; not before the operator profile starts).
  The level at the lift-off itself is kept too (``level_at``): a prediction that fails or
  jumps for one cycle just as the edge leaves is a finding of its own, not a miss;
* *false alarm*: a stretch with no true unload (an edge's normal force at zero, or lifted)
  from its start to ``horizon`` s after its end.
"""

from __future__ import annotations

import math

import numpy as np

from tipover_monitor.monitor.codes import TIPPING, WARNING


def stretches(t: np.ndarray, level: np.ndarray, lo: int = WARNING) -> np.ndarray:
    """(n, 2) start/end times of the runs of outputs with ``lo <= level <= TIPPING`` (the end
    of a run still on at the last output is that output's time)."""
    on = (level >= lo) & (level <= TIPPING)
    if not on.any():
        return np.zeros((0, 2))
    d = np.diff(np.concatenate([[0], on.astype(np.int8), [0]]))
    i0, i1 = np.flatnonzero(d == 1), np.flatnonzero(d == -1)
    ends = np.where(i1 < len(t), t[np.minimum(i1, len(t) - 1)], t[-1])
    return np.column_stack([t[i0], ends])


def intervals(t: np.ndarray, on: np.ndarray) -> np.ndarray:
    """(n, 2) start/end times of the runs of ``on`` in a timeline sampled at ``t``."""
    if not on.any():
        return np.zeros((0, 2))
    d = np.diff(np.concatenate([[0], on.astype(np.int8), [0]]))
    i0, i1 = np.flatnonzero(d == 1), np.flatnonzero(d == -1) - 1
    return np.column_stack([t[i0], t[i1]])


def lead_at(st: np.ndarray, t_lift: float, t_start: float, window: float) -> float:
    """Lead (s) to ``t_lift`` of the last stretch overlapping ``[t_lift - window, t_lift]``;
    NaN if none does (a miss) or no lift."""
    if not math.isfinite(t_lift):
        return math.nan
    on = (st[:, 0] <= t_lift) & (st[:, 1] >= t_lift - window) if st.size else \
        np.zeros(0, bool)
    if not on.any():
        return math.nan
    return float(t_lift - max(float(st[on][-1, 0]), t_start))


def level_at(t: np.ndarray, level: np.ndarray, t_event: float) -> int:
    """The level of the last output at or before ``t_event`` (-1: none, or no event)."""
    if not math.isfinite(t_event):
        return -1
    i = int(np.searchsorted(t, t_event, side='right')) - 1
    return int(level[i]) if i >= 0 else -1


def false_alarms(st: np.ndarray, unloads: np.ndarray, horizon: float,
                 t_from: float = -math.inf) -> int:
    """Stretches ending at or after ``t_from`` with no unload interval overlapping
    ``[start, end + horizon]``."""
    n = 0
    for a, b in st:
        if b < t_from:
            continue
        hit = unloads.size and np.any((unloads[:, 0] <= b + horizon) & (unloads[:, 1] >= a))
        n += 0 if hit else 1
    return n
