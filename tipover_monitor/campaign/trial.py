# SPDX-License-Identifier: Apache-2.0
"""One trial through the closed-loop harness on the plant package's simulation
(:class:`~tipover_monitor.harness.plants.SimulatedPlant`), and its record.

The record's times are seconds from the start of the operator's profile (the harness's
``lead_in`` before it the machine settles and the monitor starts). Truth is the plant's:
*lift-off* an edge above its undeformed spring line, *unload* an edge's normal force at zero
(or lifted), *overturned* the plant's overturn status. The *causing command change* of a
lift-off is the last instant before it that the operator's command started to change
(:meth:`Trial.change_starts`); ``missed`` counts only lift-offs more than
``MISS_DELAY`` s after it (the monitor cannot be asked to warn of what the operator does
less than a second before). ``false_alarms_margin`` is the stricter count of the warning
stretches during which (to a horizon after) the *true* margin never fell below the warning
margin either: warnings that the truth did not bear out even as "near the limit".
``state_losses`` counts the estimator dropping its state (STALE until it re-initializes;
``..._before_lift``: before the first lift-off, all of them in a trial without one),
``skid_resets`` the runaway skid rates it reset to rest instead (``monitor/plausibility``).
"""

from __future__ import annotations

from dataclasses import dataclass
import math
import time
from typing import Any

import numpy as np

from tipover_monitor.campaign import events as EV
from tipover_monitor.campaign.generate import Trial

MISS_DELAY = 1.0        # s, command change -> lift-off for a miss to count
NEAR_LIMIT = 0.3        # true load-transfer margin below which a non-lifting trial is near
TIMELINE_DT = 0.05      # s, the decimated timeline kept for the report


@dataclass
class TrialResult:
    trial: Trial
    row: dict[str, Any]          # the per-trial table's row
    risk_inputs: np.ndarray      # (n, 8) harness RunResult.risk_inputs
    unloads: np.ndarray          # (m, 2) true unload intervals, s on the run's clock
    timeline: np.ndarray         # (k, 6) t, lift rear/front (m), true margin, applied u
    t_start: float               # s, the profile's start on the run's clock
    horizon: float               # s, the predictor's


def _num(v: float, nd: int = 4) -> float | None:
    return round(float(v), nd) if math.isfinite(v) else None


def true_margin(fn_r: np.ndarray, fn_f: np.ndarray) -> np.ndarray:
    """``ground.load_margin`` of every tick (vectorised)."""
    s = fn_r + fn_f
    m = np.where(s > 0.0, 2.0 * np.minimum(fn_r, fn_f) / np.where(s > 0.0, s, 1.0), 0.0)
    return np.clip(m, 0.0, None)


def detection(ri: np.ndarray, t_lift: float, delay: float, t_start: float,
              horizon: float) -> dict[str, Any]:
    """The detection columns of a record from the risk outputs (``events``; times on the
    run's clock): lead, detected, missed (more than MISS_DELAY s after the cause), missed_any,
    the level at the lift-off."""
    st = EV.stretches(ri[:, 0], ri[:, 1].astype(int))
    lead = EV.lead_at(st, t_lift, t_start, horizon)
    lift = math.isfinite(t_lift)
    return {'lead_s': _num(lead, 3), 'detected': bool(lift and math.isfinite(lead)),
            'missed': bool(lift and not math.isfinite(lead) and delay > MISS_DELAY),
            'missed_any': bool(lift and not math.isfinite(lead)),
            'level_at_lift': EV.level_at(ri[:, 0], ri[:, 1].astype(int), t_lift)}


def run_trial(trial: Trial) -> TrialResult:
    """Run ``trial`` (deterministic: its seed fixes the plant draw and the sensor noise)."""
    from tipover_monitor.harness.loop import ClosedLoop
    from tipover_monitor.harness.plants import SimulatedPlant
    from tipover_monitor.plant.config import SimulatorConfig

    wall0 = time.perf_counter()
    plant = SimulatedPlant(SimulatorConfig(
        initial_boom=trial.q4, initial_stick=trial.q5, payload=trial.payload,
        friction=trial.friction or 'nominal', slope=trial.slope, plant=trial.plant,
        sensor_profile=trial.sensor_profile, seed=trial.seed))
    loop = ClosedLoop(trial.scenario(), limiter=trial.limiter, plant=plant)
    r = loop.run()
    wall = time.perf_counter() - wall0
    t0 = r.t_start
    margin = true_margin(r.fn_rear, r.fn_front)
    lifted = (r.lift_rear > 0.0) | (r.lift_front > 0.0)
    unl = lifted | (r.fn_rear <= 0.0) | (r.fn_front <= 0.0)
    unloads = EV.intervals(r.t, unl)
    t_lift = float(r.t[lifted][0]) if lifted.any() else math.nan
    edge = '' if not lifted.any() else ('rear' if r.lift_rear[lifted][0] > 0.0 else 'front')
    ri = r.risk_inputs
    st = EV.stretches(ri[:, 0], ri[:, 1].astype(int))
    changes = trial.change_starts() + t0
    before = changes[changes <= t_lift] if math.isfinite(t_lift) else changes[:0]
    cause = float(before[-1]) if before.size else math.nan
    delay = t_lift - cause if math.isfinite(cause) else math.nan
    pay = ri[np.isfinite(ri[:, 6]), 6]
    pay_est = float(pay[-1]) if pay.size else math.nan
    n_fa = EV.false_alarms(st, unloads, loop.pcfg.horizon, t_from=t0)
    low = EV.intervals(r.t, margin < loop.warn.cfg.risk.warning_margin)
    n_fa_margin = EV.false_alarms(st, low, loop.pcfg.horizon, t_from=t0)
    is_lift = math.isfinite(t_lift)
    near = not is_lift and float(margin[r.t >= t0].min()) < NEAR_LIMIT
    row: dict[str, Any] = {
        'id': trial.id, 'scenario': trial.name, 'source': trial.source,
        'limiter': trial.limiter, 'plant': trial.plant, 'seed': trial.seed,
        'q4': trial.q4, 'q5': trial.q5, 'payload_kg': trial.payload, 'slope_rad': trial.slope,
        'abrupt_stop': trial.abrupt_stop, 'reversal': trial.reversal,
        'start_redraws': trial.redraws,
        'class': 'lift_off' if is_lift else ('near_limit' if near else 'clear'),
        'sim_s': _num(float(r.t[-1] - r.t[0]), 3), 'operation_s': _num(float(r.t[-1] - t0), 3),
        'wall_s': _num(wall, 3), 'cycles': int(r.compute_s.size),
        'compute_mean_ms': _num(1e3 * float(np.mean(r.compute_s)) if r.compute_s.size
                                else math.nan, 2),
        'compute_p99_ms': _num(1e3 * r.compute_p99(), 2),
        'first_lift_s': _num(t_lift - t0, 3), 'lift_edge': edge,
        'max_rear_lift_mm': _num(1e3 * r.max_rear_lift, 2),
        'max_front_lift_mm': _num(1e3 * r.max_front_lift, 2),
        'min_margin': _num(float(margin[r.t >= t0].min()), 4),
        'unloaded': bool(unl.any()), 'overturned': not r.upright,
        'cause_s': _num(cause - t0, 3), 'lift_delay_s': _num(delay, 3),
        'first_warning_s': _num(float(st[st[:, 1] >= t0][0, 0]) - t0
                                if (st[:, 1] >= t0).any() else math.nan, 3),
        **detection(ri, t_lift, delay, t0, loop.pcfg.horizon),
        'warning_stretches': int((st[:, 1] >= t0).sum()) if st.size else 0,
        'false_alarms': n_fa, 'false_alarms_margin': n_fa_margin,
        'payload_true_kg': _num(plant.payload, 1), 'payload_est_kg': _num(pay_est, 1),
        'payload_error_pct': _num(100.0 * (pay_est - plant.payload) / max(plant.payload, 1.0),
                                  2),
        'motion_delivered': _num(r.motion_delivered(), 4),
        'state_losses': int(r.state_losses.size),
        'state_losses_before_lift': int((r.state_losses < t_lift).sum())
        if is_lift else int(r.state_losses.size),
        'skid_resets': int(r.skid_resets),
    }
    k = max(1, int(round(TIMELINE_DT / float(np.median(np.diff(r.t))))))
    tl = np.column_stack([r.t, r.lift_rear, r.lift_front, margin, r.u_applied])[::k]
    return TrialResult(trial, row, ri, unloads, tl, t0, loop.pcfg.horizon)
