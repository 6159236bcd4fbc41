# SPDX-License-Identifier: Apache-2.0
"""What moving the warning thresholds would trade, without re-simulating.

Without the limiter the risk level feeds nothing back into the loop, so the levels under other
thresholds follow from the recorded inputs of the risk tracker (``RunResult.risk_inputs``: per
output the failure level, or margin now, min margin, time to unload, overturn, payload, and
the hold rollout's min margin) replayed
through :class:`~tipover_monitor.monitor.risk.RiskTracker` with the changed
:class:`~tipover_monitor.monitor.risk.RiskConfig`; the default settings reproduce the
recorded levels exactly (tested). Two sweeps: ``warning_margin`` (WARNING-or-worse: the
detection figures of the summary) and ``danger_time`` (DANGER-or-worse).
"""

from __future__ import annotations

from dataclasses import replace
import math
from typing import Any

import numpy as np

from tipover_monitor.campaign import events as EV
from tipover_monitor.campaign.trial import MISS_DELAY, TrialResult
from tipover_monitor.monitor.codes import DANGER, NOT_KNOWN, WARNING
from tipover_monitor.monitor.risk import PredictionSummary, RiskConfig, RiskTracker

WARNING_MARGINS = (0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35)
DANGER_TIMES = (0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0)
LATE = 1.0   # s: a lift-off warned less than this ahead (or not at all) is "late"


def replay_levels(risk_inputs: np.ndarray, cfg: RiskConfig) -> np.ndarray:
    """The level of every recorded output under ``cfg``."""
    tr = RiskTracker(cfg)
    out = np.empty(len(risk_inputs), dtype=int)
    for i, (t, lvl, m_now, m_min, t_unl, ovt, _pay, m_hold) in enumerate(risk_inputs):
        if int(lvl) in NOT_KNOWN:
            out[i] = tr.fail(int(lvl), float(t))
        else:
            out[i] = tr.update(PredictionSummary(float(m_now), float(m_min), float(t_unl),
                                                 bool(ovt), float(m_hold)), float(t))
    return out


def trade(results: list[TrialResult], cfg: RiskConfig, lo: int) -> dict[str, Any]:
    """Misses (lift-offs more than MISS_DELAY s after their cause with no level >= ``lo`` at
    the lift-off), all misses, late ones (lead < LATE s, misses included: at the lift-off
    itself the current margin is zero, TIPPING, so DANGER-or-worse is rarely missed outright),
    and false alarms per hour, over the trials without limiter."""
    missed = missed_any = late = fa = 0
    hours = 0.0
    leads: list[float] = []
    for res in results:
        if res.trial.limiter:
            continue
        ri = res.risk_inputs
        st = EV.stretches(ri[:, 0], replay_levels(ri, cfg), lo)
        row = res.row
        t_lift = (row['first_lift_s'] + res.t_start if row['first_lift_s'] is not None
                  else math.nan)
        lead = EV.lead_at(st, t_lift, res.t_start, res.horizon)
        if math.isfinite(t_lift):
            late += int(not lead >= LATE)
            if math.isfinite(lead):
                leads.append(lead)
            else:
                missed_any += 1
                missed += int(row['lift_delay_s'] is not None and
                              row['lift_delay_s'] > MISS_DELAY)
        fa += EV.false_alarms(st, res.unloads, res.horizon, t_from=res.t_start)
        hours += row['operation_s'] / 3600.0
    return {'missed': missed, 'missed_any': missed_any, 'late': late,
            'false_alarms_per_hour': round(fa / hours, 2) if hours > 0 else None,
            'lead_p50_s': round(float(np.median(leads)), 3) if leads else None}


def sweeps(results: list[TrialResult], base: RiskConfig | None = None) -> dict[str, Any]:
    """Both sweeps (a value that breaks the config's order, e.g. a warning margin above the
    caution margin, takes the caution margin along)."""
    base = base or RiskConfig()
    out: dict[str, Any] = {'warning_margin': [], 'danger_time': []}
    for wm in WARNING_MARGINS:
        cfg = replace(base, warning_margin=wm,
                      caution_margin=max(base.caution_margin, wm + 0.01))
        out['warning_margin'].append({'value': wm, **trade(results, cfg, WARNING)})
    for dt in DANGER_TIMES:
        out['danger_time'].append({'value': dt, **trade(results, replace(base, danger_time=dt),
                                                        DANGER)})
    return out
