# SPDX-License-Identifier: Apache-2.0
"""Live vs offline risk timelines: how closely ``bag_analyze`` reproduces a recorded run.

Levels are compared every :data:`COMPARE_DT` s over the window where both timelines hold a valid
level (not STALE/UNKNOWN); a sample agrees within the time tolerance if the offline level equals
the live one somewhere within +/- :data:`TIME_TOL` s.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tipover_monitor.monitor import codes as RK

COMPARE_DT = 0.01
TIME_TOL = 0.25


def valid(level: int) -> bool:
    return level not in (RK.STALE, RK.UNKNOWN)


def step_at(series: list[tuple[float, int]], ts: np.ndarray) -> np.ndarray:
    t = np.array([s[0] for s in series])
    v = np.array([s[1] for s in series])
    idx = np.searchsorted(t, ts, side='right') - 1
    out = np.where(idx >= 0, v[np.clip(idx, 0, None)], RK.UNKNOWN)
    return out


def compare_timelines(live: list[tuple[float, int]], offline: list[tuple[float, int]],
                      tol: float = TIME_TOL, until: float | None = None) -> dict[str, Any]:
    """Agreement of two risk-level step series over the window where both are valid; with
    ``until`` (the first lift-off, same clock) also over the part of it before that: the
    warning's work. After a lift-off a machine often rests near its limit, where the level
    hovers at a threshold and two runs of the same inputs cross it in different cycles."""
    lv = [s for s in live if valid(s[1])]
    ov = [s for s in offline if valid(s[1])]
    if not lv or not ov:
        return {}
    a, b = max(lv[0][0], ov[0][0]), min(live[-1][0], offline[-1][0])
    if b <= a:
        return {}
    ts = np.arange(a, b, COMPARE_DT)
    lv_, of_ = step_at(live, ts), step_at(offline, ts)
    exact = float(np.mean(lv_ == of_))
    k = int(round(tol / COMPARE_DT))
    ok = np.zeros(ts.size, bool)
    for s in range(-k, k + 1):
        ok |= of_ == np.roll(lv_, s)
    # WARNING-or-worse or not: what the operator is told to act on (the exact level also
    # counts SAFE vs CAUTION, which a machine standing near caution_margin flips at instants
    # that depend on the noise the two runs saw)
    warned = (((lv_ >= RK.WARNING) & (lv_ <= RK.TIPPING))
              == ((of_ >= RK.WARNING) & (of_ <= RK.TIPPING)))
    before: dict[str, float] = {}
    if until is not None and until > a:
        sel = ts < until
        before = {'exact_before_lift': float(np.mean(lv_[sel] == of_[sel])),
                  'within_tol_before_lift': float(np.mean(ok[sel])),
                  'warned_before_lift': float(np.mean(warned[sel])),
                  'window_before_lift_s': float(min(until, b) - a)}
    first = {}
    for lev in (RK.CAUTION, RK.WARNING, RK.DANGER, RK.TIPPING):
        tl = ts[(lv_ >= lev) & (lv_ <= RK.TIPPING)]
        to = ts[(of_ >= lev) & (of_ <= RK.TIPPING)]
        if tl.size or to.size:
            first[RK.LEVEL_NAMES[lev]] = (float(tl[0] - a) if tl.size else None,
                                    float(to[0] - a) if to.size else None)
    return {'window_s': float(b - a), 'exact': exact, 'within_tol': float(np.mean(ok)),
            'warned': float(np.mean(warned)),
            'tol_s': tol, 'max_level_live': int(lv_[lv_ <= RK.TIPPING].max(initial=0)),
            'max_level_offline': int(of_[of_ <= RK.TIPPING].max(initial=0)),
            'first_time': first, 't_window_start': float(a), **before}
