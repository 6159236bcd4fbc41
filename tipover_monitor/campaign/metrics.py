# SPDX-License-Identifier: Apache-2.0
"""The campaign's figures over its trial records (``summary.json``).

Detection figures count every trial; the false-alarm rate counts the trials without the
limiter only (with it, a warning that made the limiter hold the machine down has no unload to
show for it by design); ``overturned`` is over the trials without the limiter,
``overturned_with_limiter`` over those with it; ``motion_delivered`` is over the trials with
the limiter (without it is 1 by definition). Times in s, the payload error in % of the truth.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from tipover_monitor.monitor.codes import NOT_KNOWN, TIPPING, WARNING

WORST = 10   # trials listed per kind


def percentiles(v: list[float] | np.ndarray, ps: tuple[int, ...] = (5, 50, 95)
                ) -> dict[str, float | None]:
    a = np.array([x for x in v if x is not None and math.isfinite(x)], dtype=float)
    return {f'p{p}': (round(float(np.percentile(a, p)), 4) if a.size else None) for p in ps}


def _rate(rows: list[dict[str, Any]]) -> dict[str, Any]:
    hours = sum(r['operation_s'] for r in rows) / 3600.0
    n = sum(r['false_alarms'] for r in rows)
    nm = sum(r['false_alarms_margin'] for r in rows)
    return {'false_alarms': n, 'hours': round(hours, 4),
            'per_hour': round(n / hours, 2) if hours > 0 else None,
            'false_alarms_margin': nm,
            'per_hour_margin': round(nm / hours, 2) if hours > 0 else None,
            'trials': len(rows)}


def _losses(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The estimator's state losses over the trials that record them (older records do not)."""
    rec = [r for r in rows if r.get('state_losses') is not None]
    return {'trials_recorded': len(rec),
            'losses': sum(r['state_losses'] for r in rec),
            'trials_with_losses': sum(r['state_losses'] > 0 for r in rec),
            'before_lift_off': sum(r['state_losses_before_lift'] for r in rec),
            'trials_before_lift_off': sum(r['state_losses_before_lift'] > 0 for r in rec),
            'skid_resets': sum(r['skid_resets'] for r in rec),
            'ids': [r['id'] for r in sorted(rec, key=lambda r: (-r['state_losses'], r['id']))
                    if r['state_losses'] > 0][:WORST]}


def summarize(rows: list[dict[str, Any]], *, planned: int, partial: bool,
              throughput: dict[str, Any] | None = None) -> dict[str, Any]:
    """``summary.json`` of the finished trials' rows (see the module docstring); ``partial``:
    the run was interrupted (Ctrl-C) before every planned trial had run."""
    lifts = [r for r in rows if r['class'] == 'lift_off']
    free = [r for r in rows if not r['limiter']]
    limited = [r for r in rows if r['limiter']]
    by_class = {c: _rate([r for r in free if r['class'] == c])
                for c in ('lift_off', 'near_limit', 'clear')}
    by_scenario = {s: _rate([r for r in free if r['scenario'] == s])
                   for s in sorted({r['scenario'] for r in free if r['source'] != 'generated'})}
    missable = [r for r in lifts if r['lift_delay_s'] is not None and
                r['lift_delay_s'] > 1.0]
    n = max(len(rows), 1)

    def ids(sel: list[dict[str, Any]], key: str, reverse: bool) -> list[dict[str, Any]]:
        sel = [r for r in sel if r[key] is not None]
        sel.sort(key=lambda r: (r[key], r['id']), reverse=reverse)
        return [{'id': r['id'], key: r[key], 'scenario': r['scenario']} for r in sel[:WORST]]

    fa = _rate(free)
    return {
        'partial': partial, 'trials': len(rows), 'trials_planned': planned,
        'trials_with_limiter': len(limited),
        'lift_off_trials': len(lifts),
        'shares': {c: round(sum(r['class'] == c for r in rows) / n, 4)
                   for c in ('lift_off', 'near_limit', 'clear')},
        'detected': sum(r['detected'] for r in lifts),
        'missable': len(missable),
        'missed': sum(r['missed'] for r in rows),
        'missed_any': sum(r['missed_any'] for r in rows),
        'lead_time_s': percentiles([r['lead_s'] for r in lifts if r['detected']]),
        'level_at_lift_off': {
            'warning_or_worse': sum(WARNING <= r['level_at_lift'] <= TIPPING for r in lifts),
            'stale_or_unknown': sum(r['level_at_lift'] in NOT_KNOWN for r in lifts),
            'below_warning': sum(0 <= r['level_at_lift'] < WARNING for r in lifts),
            'ids_not_warning': [r['id'] for r in lifts
                                if not WARNING <= r['level_at_lift'] <= TIPPING][:WORST]},
        'false_alarm_rate_per_hour': fa['per_hour'],
        'false_alarms': fa,
        'false_alarm_rate_by_class': by_class,
        'false_alarm_rate_by_scenario': by_scenario,
        'overturned': sum(r['overturned'] for r in free),
        'overturned_with_limiter': sum(r['overturned'] for r in limited),
        'lift_off_with_limiter': sum(r['class'] == 'lift_off' for r in limited),
        'motion_delivered': percentiles([r['motion_delivered'] for r in limited]),
        'payload_error': {**percentiles([r['payload_error_pct'] for r in rows]),
                          'abs_p95': percentiles([abs(r['payload_error_pct']) for r in rows
                                                  if r['payload_error_pct'] is not None],
                                                 (95,))['p95'], 'unit': '%'},
        'state_losses': _losses(rows),
        'compute_ms': {'mean': percentiles([r['compute_mean_ms'] for r in rows], (50,))['p50'],
                       'p99': percentiles([r['compute_p99_ms'] for r in rows], (50, 95))},
        'worst': {
            'missed': ids([r for r in rows if r['missed_any']], 'lift_delay_s', True),
            'shortest_lead': ids([r for r in lifts if r['detected']], 'lead_s', False),
            'most_false_alarms': ids([r for r in free if r['false_alarms']], 'false_alarms',
                                     True),
            'lift_with_limiter': ids([r for r in limited if r['class'] == 'lift_off'],
                                     'max_rear_lift_mm', True),
            'least_motion': ids(limited, 'motion_delivered', False),
            'payload_error': ids([{**r, 'abs_payload_error_pct': abs(r['payload_error_pct'])}
                                  for r in rows if r['payload_error_pct'] is not None],
                                 'abs_payload_error_pct', True),
        },
        'throughput': throughput or {},
    }


def worst_ids(summary: dict[str, Any], n: int = 4) -> list[str]:
    """The trials whose timelines the report draws: misses first, then the shortest leads,
    the most false alarms, lifts with the limiter."""
    out: list[str] = []
    for key in ('missed', 'shortest_lead', 'most_false_alarms', 'lift_with_limiter'):
        for w in summary['worst'][key]:
            if w['id'] not in out:
                out.append(w['id'])
                break
    for key in ('missed', 'shortest_lead'):
        for w in summary['worst'][key]:
            if len(out) < n and w['id'] not in out:
                out.append(w['id'])
    return out[:n]
