# SPDX-License-Identifier: Apache-2.0
"""The campaign's PNG report: the lead-time distribution, what moving ``warning_margin`` /
``danger_time`` would trade (misses against false alarms per hour, from
:mod:`~tipover_monitor.campaign.thresholds`), and the worst trials' timelines (the plant's edge
lifts and true margin against the monitor's risk level)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from tipover_monitor.campaign.thresholds import LATE
from tipover_monitor.campaign.trial import TrialResult
from tipover_monitor.monitor.codes import LEVEL_NAMES, NOT_KNOWN, TIPPING


def _trade_panel(ax: Any, sweeps: dict[str, Any]) -> None:
    for key, style, label in (('warning_margin', 'o-', 'warning_margin (WARNING+)'),
                              ('danger_time', 's--', 'danger_time (DANGER+)')):
        pts = [p for p in sweeps.get(key, []) if p['false_alarms_per_hour'] is not None]
        if not pts:
            continue
        x = [p['false_alarms_per_hour'] for p in pts]
        y = [p['late'] for p in pts]
        ax.plot(x, y, style, label=label)
        for p, xi, yi in zip(pts, x, y, strict=True):
            ax.annotate(f'{p["value"]:g}', (xi, yi), fontsize=7, xytext=(3, 3),
                        textcoords='offset points')
    ax.set_xlabel('false alarms per hour (no limiter)')
    ax.set_ylabel(f'lift-offs warned < {LATE:g} s ahead or missed')
    ax.set_title('Thresholds: misses vs false alarms', fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)


def _timeline(ax: Any, res: TrialResult) -> None:
    tl, t0 = res.timeline, res.t_start
    t = tl[:, 0] - t0
    ax.plot(t, 1e3 * tl[:, 1], label='rear lift (mm)')
    ax.plot(t, 1e3 * tl[:, 2], label='front lift (mm)')
    ax.axhline(0.0, color='k', lw=0.5)
    ax.set_ylabel('edge lift, mm')
    ax2 = ax.twinx()
    ri = res.risk_inputs
    lv = ri[:, 1].astype(int)
    shown = np.where(np.isin(lv, NOT_KNOWN), -1, lv)
    ax2.step(ri[:, 0] - t0, shown, where='post', color='tab:red', lw=0.8, label='risk level')
    ax2.plot(t, 4 * tl[:, 3], color='tab:green', lw=0.8, label='true margin x4')
    ax2.set_yticks([-1, *range(TIPPING + 1)],
                   ['STALE/UNK', *[LEVEL_NAMES[k] for k in range(TIPPING + 1)]], fontsize=6)
    row = res.row
    lead = row['lead_s']
    ax.set_title(f'trial {row["id"]} {row["scenario"]} {"limiter" if row["limiter"] else ""}'
                 f' lift {row["first_lift_s"]} s, lead {lead} s, FA {row["false_alarms"]}',
                 fontsize=8)
    ax.set_xlabel('s from the profile start')
    ax.legend(fontsize=6, loc='upper left')


def write_report(path: Path, results: list[TrialResult], summary: dict[str, Any],
                 worst: list[str]) -> None:
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    by_id = {r.trial.id: r for r in results}
    shown = [by_id[i] for i in worst if i in by_id]
    rows = 1 + (len(shown) + 1) // 2
    fig = plt.figure(figsize=(12, 3.6 * rows))
    ax = fig.add_subplot(rows, 2, 1)
    leads = [r.row['lead_s'] for r in results if r.row['detected']]
    ax.hist(leads, bins=20 if len(leads) > 20 else 10, color='tab:blue')
    ax.axvline(1.5, color='tab:red', ls='--', lw=1, label='target median 1.5 s')
    lt = summary['lead_time_s']
    ax.set_title(f'Warning lead at lift-off: {len(leads)} detected of '
                 f'{summary["lift_off_trials"]} lift-offs; p5/p50/p95 {lt["p5"]}/{lt["p50"]}/'
                 f'{lt["p95"]} s', fontsize=9)
    ax.set_xlabel('lead, s')
    ax.legend(fontsize=7)
    _trade_panel(fig.add_subplot(rows, 2, 2), summary.get('thresholds', {}))
    for k, res in enumerate(shown):
        _timeline(fig.add_subplot(rows, 2, 3 + k), res)
    part = ' (PARTIAL)' if summary['partial'] else ''
    fig.suptitle(f'Campaign {summary.get("campaign", "")}: {summary["trials"]} trials{part}',
                 fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
