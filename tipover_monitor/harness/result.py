# SPDX-License-Identifier: Apache-2.0
"""What one closed-loop run measured, and the figures derived from it.

Truth is the plant's (edge lifts above the undeformed spring line, negative while in contact;
normal forces; overturn), never the monitor's estimate. ``motion_delivered`` is the share of
the operator's commanded valve opening that reached the plant (the operator profile is played
open loop, so a limiter cuts motion rather than stretching time), as the demo reports it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
from typing import Any

import numpy as np

from tipover_monitor.monitor.codes import TIPPING, WARNING


@dataclass
class RunResult:
    """Timelines (numpy arrays, s on the run's clock; the operator profile starts at
    ``t_start``) and per-cycle figures of one run."""

    scenario: str
    limiter: bool
    t_start: float
    duration: float                 # of the operator profile, s
    t: np.ndarray                   # plant ticks
    fn_rear: np.ndarray             # N
    fn_front: np.ndarray
    lift_rear: np.ndarray           # m above the undeformed spring line
    lift_front: np.ndarray
    u_applied: np.ndarray           # (n, 2) the command the plant held in each tick
    u_operator: np.ndarray          # (n, 2) the operator's command at the tick
    status: np.ndarray              # plant status per tick (0 ok)
    profile_abs: float              # int |u_boom| + |u_stick| dt of the profile, s
    risk_t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    risk_level: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    risk_margin: np.ndarray = field(default_factory=lambda: np.zeros(0))
    limits: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))  # boom lo/hi, stick
    no_safe_stop: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    # per risk output: stamp, level, margin_now, min_margin, time_to_unload, overturn (0/1),
    # payload estimate (kg) of the prediction it rests on (NaN: none), the hold rollout's min
    # margin -- what the risk tracker read, so the levels can be recomputed under other
    # thresholds
    risk_inputs: np.ndarray = field(default_factory=lambda: np.zeros((0, 8)))
    compute_s: np.ndarray = field(default_factory=lambda: np.zeros(0))    # per predictor cycle
    compute_cpu_s: np.ndarray = field(default_factory=lambda: np.zeros(0))  # its thread CPU
    # receive times (s) of the samples at which the estimator dropped its state (STALE until
    # it re-initializes), and its count of runaway skid rates reset to rest
    state_losses: np.ndarray = field(default_factory=lambda: np.zeros(0))
    skid_resets: int = 0
    wall_s: float = 0.0

    # --- figures --------------------------------------------------------------------------
    @property
    def upright(self) -> bool:
        return bool(np.all(self.status == 0))

    @property
    def max_rear_lift(self) -> float:
        return float(self.lift_rear.max())

    @property
    def max_front_lift(self) -> float:
        return float(self.lift_front.max())

    @property
    def min_margin(self) -> float:
        """Smallest true load-transfer margin (``ground.load_margin``) of the run."""
        from tipover_monitor.model.ground import load_margin

        return float(min(load_margin(float(r), float(f))
                         for r, f in zip(self.fn_rear, self.fn_front, strict=True)))

    def first_lift(self) -> float:
        """First tick (s from the profile start) an edge is above the spring line; NaN."""
        up = (self.lift_rear > 0.0) | (self.lift_front > 0.0)
        return float(self.t[up][0] - self.t_start) if up.any() else math.nan

    def first_warning(self) -> float:
        """First risk output at WARNING..TIPPING after the profile start (s from it); NaN."""
        w = (self.risk_level >= WARNING) & (self.risk_level <= TIPPING) & \
            (self.risk_t >= self.t_start)
        return float(self.risk_t[w][0] - self.t_start) if w.any() else math.nan

    def warning_lead(self) -> float:
        fl, fw = self.first_lift(), self.first_warning()
        return fl - fw if math.isfinite(fl) and math.isfinite(fw) and fw <= fl else math.nan

    def motion_delivered(self) -> float:
        """int |applied| dt / int |profile| dt (0-1); NaN after an overturn."""
        if not self.upright or self.profile_abs <= 0.0:
            return math.nan
        dt = np.diff(self.t, prepend=self.t[0])
        applied = float(np.sum(np.abs(self.u_applied).sum(axis=1) * dt))
        return min(applied / self.profile_abs, 1.0)

    def first_intervention(self, eps: float = 1e-3) -> float:
        """First tick the plant got less than the operator asked (s on the run's clock)."""
        cut = np.any(np.abs(self.u_applied) < np.abs(self.u_operator) - eps, axis=1)
        return float(self.t[cut][0]) if cut.any() else math.nan

    def fn_oscillation(self, t_from: float, window: float = 1.0) -> float:
        """Amplitude (N, half the peak-to-peak) of the rear normal force about its moving
        average over ``window`` s, from ``t_from`` on (the rocking a limit can excite)."""
        keep = self.t >= t_from
        if keep.sum() < 3:
            return math.nan
        dt = float(np.median(np.diff(self.t)))
        k = max(1, int(round(window / dt)))
        fn = self.fn_rear
        kernel = np.ones(k) / k
        pad = np.pad(fn, (k // 2, k - 1 - k // 2), mode='edge')
        trend = np.convolve(pad, kernel, mode='valid')
        r = (fn - trend)[keep]
        return float(0.5 * (r.max() - r.min()))

    def compute_p99(self, cpu: bool = False) -> float:
        """99th percentile of a predictor cycle (s): wall time, or the thread's CPU time (what
        one core spends, whatever else the machine runs)."""
        a = self.compute_cpu_s if cpu else self.compute_s
        return float(np.percentile(a, 99)) if a.size else math.nan

    def summary(self) -> dict[str, Any]:
        """The demo's ``summary.json`` row (lifts in mm, times in s from the profile start)."""
        def num(v: float, scale: float = 1.0) -> float | None:
            return float(v * scale) if math.isfinite(v) else None
        return {'scenario': self.scenario, 'limiter': self.limiter,
                'max_rear_lift_mm': num(self.max_rear_lift, 1e3),
                'max_front_lift_mm': num(self.max_front_lift, 1e3),
                'upright': self.upright, 'motion_delivered': num(self.motion_delivered()),
                'first_lift_s': num(self.first_lift()),
                'first_warning_s': num(self.first_warning()),
                'warning_lead_s': num(self.warning_lead())}
