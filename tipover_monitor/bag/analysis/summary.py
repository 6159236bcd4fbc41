# SPDX-License-Identifier: Apache-2.0
"""The summary ``bag_analyze`` prints (and writes as JSON): predictions, first lift-off, minimum
margin, warning lead time, and the live run's agreement when the bag holds one.

Lift-off is measured, never predicted: from the base pose in ``base_odom`` (the seed's
h_A = q2 - b_r sin q3, h_B = q2 + b_f sin q3 above the undeformed spring line x0), else from the
lift fields of ``sim/ground_truth``; a bag with neither says "no truth recorded".
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tipover_monitor.bag.analysis.compare import compare_timelines, valid
from tipover_monitor.bag.analysis.inputs import Inputs
from tipover_monitor.monitor import codes as RK
from tipover_monitor.monitor.codes import STATUS_FAILED, STATUS_OK
from tipover_monitor.monitor.outcomes import PredictionOutcome, RiskOutcome

NO_TRUTH = 'no truth recorded (no base_odom, no sim/ground_truth)'


@dataclass
class Summary:
    bag: str
    duration: float
    wall_time: float = 0.0       # the whole analyze() call: read, analysis, outputs
    read_time: float = 0.0       # decoding and checking the bag's inputs
    analysis_time: float = 0.0   # predictor (estimator, schedule, rollouts) + warning
    speedup: float = 0.0
    output_time: float = 0.0     # output bag + PNG report
    workers: int = 1
    n_predictions: int = 0
    n_rollouts: int = 0
    n_failed: int = 0
    n_stale: int = 0
    first_lift_off: float | None = None          # s from bag start
    lift_off_edge: str = ''
    max_lift: float = 0.0                        # m above the undeformed spring line
    min_margin: float | None = None
    min_margin_time: float | None = None
    max_level: str = ''
    first_warning: float | None = None
    warning_lead: float | None = None
    live_first_warning: float | None = None
    live_warning_lead: float | None = None
    live_vs_offline: dict[str, Any] = field(default_factory=dict)
    outputs: list[str] = field(default_factory=list)
    invalid_dropped: int = 0
    rejected_commands: int = 0
    not_copied: list[str] = field(default_factory=list)   # topics of older type definitions
    lift_source: str = ''                        # base_odom, sim/ground_truth or NO_TRUTH
    measured: list[str] = field(default_factory=list)     # measurement topics fed
    refused: dict[str, int] = field(default_factory=dict)  # 'stream/reason' -> samples
    warnings: dict[str, int] = field(default_factory=dict)  # kind -> how many (3 printed)

    def text(self) -> str:
        def f(v: float | None, fmt: str = '.2f', unit: str = ' s') -> str:
            return '-' if v is None else f'{v:{fmt}}{unit}'
        lines = [
            f'bag            {self.bag} ({self.duration:.1f} s); inputs '
            f'{", ".join(self.measured) or "none"}',
            f'analysis       {self.wall_time:.2f} s wall ({self.speedup:.1f}x real time): read '
            f'{self.read_time:.2f} s, predictor + warning {self.analysis_time:.2f} s '
            f'({self.duration / max(self.analysis_time, 1e-9):.1f}x; {self.workers} rollout '
            f'thread(s)), outputs {self.output_time:.2f} s',
            f'predictions    {self.n_predictions}, {self.n_rollouts} with rollouts, '
            f'{self.n_failed} failed, {self.n_stale} stale/no-state',
            self._lift_line(f),
            f'min margin     {f(self.min_margin, ".3f", "")} at {f(self.min_margin_time)}',
            f'max risk level {self.max_level}; first WARNING {f(self.first_warning)}; '
            f'warning lead time {f(self.warning_lead)}',
        ]
        if self.live_vs_offline:
            c = self.live_vs_offline
            lines.append(f'live run       first WARNING {f(self.live_first_warning)}; lead time '
                         f'{f(self.live_warning_lead)}')
            firsts = ', '.join(f'{k} {f(v[0])}/{f(v[1])}' for k, v in c['first_time'].items())
            lines.append(f'live vs offline risk level: {100 * c["exact"]:.1f} % of '
                         f'{c["window_s"]:.1f} s equal, {100 * c["within_tol"]:.1f} % within '
                         f'+/-{c["tol_s"]:.2f} s, WARNING-or-not {100 * c["warned"]:.1f} %; '
                         f'first time at level (live/offline from window start): {firsts}')
            if 'exact_before_lift' in c:
                lines.append(f'  before the first lift-off ({c["window_before_lift_s"]:.1f} s): '
                             f'{100 * c["exact_before_lift"]:.1f} % equal, '
                             f'{100 * c["within_tol_before_lift"]:.1f} % within '
                             f'+/-{c["tol_s"]:.2f} s, WARNING-or-not '
                             f'{100 * c["warned_before_lift"]:.1f} %')
        if self.refused:
            lines.append('refused        by the predictor\'s input gate: ' + ', '.join(
                f'{k} {n}' for k, n in sorted(self.refused.items())))
        if self.invalid_dropped or self.rejected_commands:
            lines.append(f'dropped        {self.invalid_dropped} invalid measurements, '
                         f'{self.rejected_commands} rejected valve commands')
        if self.not_copied:
            lines.append(f'not copied     {", ".join(self.not_copied)}: recorded with an older '
                         'tipover_msgs definition (one bag holds one definition per type)')
        for k, n in sorted(self.warnings.items()):
            lines.append(f'warnings       {n} x {k}')
        for o in self.outputs:
            lines.append(f'wrote          {o}')
        return '\n'.join(lines)

    def _lift_line(self, f: Any) -> str:
        if self.lift_source == NO_TRUTH:
            return f'first lift-off - ({NO_TRUTH})'
        return (f'first lift-off {f(self.first_lift_off)} {self.lift_off_edge} (max lift '
                f'{1e3 * self.max_lift:.1f} mm above the spring line; from {self.lift_source})')


def lift_series(inp: Inputs, kin: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, str] | None:
    """Times from the bag start and rear/front edge heights above the undeformed spring line
    (m), with their source; None if the bag records neither (see module doc)."""
    if inp.odom:
        t = np.array([o[0] for o in inp.odom]) - inp.t0
        q = np.array([o[1] for o in inp.odom])
        s3 = np.sin(q[:, 2])
        return t, q[:, 1] - kin.br * s3 - kin.x0, q[:, 1] + kin.bf * s3 - kin.x0, 'base_odom'
    truth = inp.truth()
    if truth is not None and len(truth):
        return truth.t - inp.t0, truth['lift_rear'], truth['lift_front'], 'sim/ground_truth'
    return None


def summarize(inp: Inputs, preds: list[PredictionOutcome], risks: list[RiskOutcome], kin: Any,
              bag: str, duration: float) -> Summary:
    s = Summary(bag=bag, duration=duration, invalid_dropped=inp.n_invalid,
                rejected_commands=inp.n_rejected_cmd)
    s.n_predictions = len(preds)
    s.n_rollouts = sum(p.status in (STATUS_OK, STATUS_FAILED) for p in preds)
    s.n_failed = sum(p.status == STATUS_FAILED for p in preds)
    s.n_stale = sum(p.status not in (STATUS_OK, STATUS_FAILED) for p in preds)
    s.measured = list(inp.measured)
    lift = lift_series(inp, kin)
    if lift is None:
        s.lift_source = NO_TRUTH
    else:
        t, hr, hf, s.lift_source = lift
        lifted = np.flatnonzero((hr > 0) | (hf > 0))
        s.max_lift = float(max(np.nanmax(hr, initial=0.0), np.nanmax(hf, initial=0.0)))
        if lifted.size:
            i = lifted[0]
            s.first_lift_off = float(t[i])
            s.lift_off_edge = 'rear' if hr[i] > 0 else 'front'
    ok = [p for p in preds if p.status == STATUS_OK]
    if ok:
        j = int(np.argmin([p.min_margin for p in ok]))
        s.min_margin, s.min_margin_time = ok[j].min_margin, ok[j].stamp - inp.t0
    levels = [r.level for r in risks if valid(r.level)]
    s.max_level = RK.LEVEL_NAMES[max(levels)] if levels else 'none valid'

    def first_warning(series: list[tuple[float, int]]) -> float | None:
        w = [tt for tt, lv in series if RK.WARNING <= lv <= RK.TIPPING]
        return (w[0] - inp.t0) if w else None

    s.first_warning = first_warning([(r.stamp, r.level) for r in risks])
    if s.first_lift_off is not None and s.first_warning is not None:
        s.warning_lead = s.first_lift_off - s.first_warning
    if inp.live_risk:
        s.live_first_warning = first_warning(inp.live_risk)
        if s.first_lift_off is not None and s.live_first_warning is not None:
            s.live_warning_lead = s.first_lift_off - s.live_first_warning
        s.live_vs_offline = compare_timelines(
            inp.live_risk, [(r.stamp, r.level) for r in risks],
            until=None if s.first_lift_off is None else s.first_lift_off + inp.t0)
    return s


