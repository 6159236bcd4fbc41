# SPDX-License-Identifier: Apache-2.0
"""``docs/campaign_results.md`` from campaign output directories: every number of the page is
read from the ``summary.json`` and ``trials.csv`` the runs wrote (``scripts/campaigns`` runs
them all and then this). ``docs/campaigns.md`` explains what the figures mean.

    python -m tipover_monitor.campaign.results -o docs/campaign_results.md \\
        --campaign standard=out/campaigns/standard --campaign stress=out/campaigns/stress \\
        --model-form nominal=out/campaigns/mf/nominal --model-form ground_eq17=...

A model-form study is the same scenarios and sensor seeds on several plants (``--plant``,
``--limiter off``); the first ``--model-form`` is the reference the others are paired with.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
import datetime
import json
import math
from pathlib import Path
import sys
from typing import Any

import numpy as np

from tipover_monitor.campaign.outputs import typed_rows
from tipover_monitor.report.formatting import cell

REPO = Path(__file__).resolve().parents[2]


@dataclass(frozen=True)
class Run:
    label: str
    path: Path
    summary: dict[str, Any]
    rows: list[dict[str, Any]]


def load_run(label: str, path: Path) -> Run:
    """A campaign output directory; ValueError naming what is missing."""
    s, t = path / 'summary.json', path / 'trials.csv'
    if not s.is_file() or not t.is_file():
        raise ValueError(f'{label}={path}: no summary.json and trials.csv of a campaign run')
    return Run(label, path, json.loads(s.read_text(encoding='utf-8')), typed_rows(t))


def _shown(path: str) -> str:
    """A campaign file as the page shows it: relative to the repository when inside it."""
    p = Path(path)
    try:
        return str(p.resolve().relative_to(REPO))
    except ValueError:
        return path


def _pct(d: dict[str, Any], fmt: str = '.2f') -> str:
    return ' / '.join(cell(d.get(k), fmt) for k in ('p5', 'p50', 'p95'))


def _losses_cell(s: dict[str, Any]) -> str:
    lo = s.get('state_losses')
    if not lo or not lo['trials_recorded']:
        return '- (not recorded by this run)'
    return (f'{lo["losses"]} times in {lo["trials_with_losses"]} trials; before a lift-off '
            f'{lo["before_lift_off"]} in {lo["trials_before_lift_off"]}; '
            f'{lo["skid_resets"]} skid rates reset instead')


def campaign_section(r: Run) -> list[str]:
    """The figures of one campaign run as a markdown table."""
    s = r.summary
    sh, fa, lv, tp = s['shares'], s['false_alarms'], s['level_at_lift_off'], s['throughput']
    n_lim = s['trials_with_limiter']
    by_file = s.get('false_alarm_rate_by_scenario', {})
    part = ' (PARTIAL: interrupted)' if s['partial'] else ''
    rows = [
        ('trials run / planned', f'{s["trials"]} / {s["trials_planned"]}{part}; '
         f'{s["trials_failed"]} refused by the plant'),
        ('classes', ', '.join(f'{k} {100 * v:.0f} %' for k, v in sh.items())),
        ('lift-off trials', s['lift_off_trials']),
        ('lift-offs > 1 s after their cause (missable)', s['missable']),
        ('**detected**', f'**{s["detected"]} of {s["lift_off_trials"]}**'),
        ('**missed** (of the missable) / missed_any', f'**{s["missed"]}** / {s["missed_any"]}'),
        ('lead p5 / **p50** / p95 (s)', _pct(s['lead_time_s'])),
        ('level at the lift-off', f'WARNING-or-worse {lv["warning_or_worse"]}, STALE/UNKNOWN '
         f'{lv["stale_or_unknown"]}, below WARNING {lv["below_warning"]}'),
        ('overturned without / with the limiter', f'{s["overturned"]} / '
         f'**{s["overturned_with_limiter"]} of {n_lim}**'),
        ('lifted an edge with the limiter', f'{s.get("lift_off_with_limiter", "-")} of {n_lim}'),
        ('motion delivered with the limiter p5 / p50 / p95', _pct(s['motion_delivered'])),
        ('payload estimate error p5 / p50 / p95 (%)', _pct(s['payload_error'], '.1f')),
        ('false alarms per hour, no limiter', f'{cell(fa["per_hour"], ".0f")} /h over '
         f'{cell(fa["hours"], ".2f")} h; {cell(fa["per_hour_margin"], ".0f")} /h against the true '
         'margin'),
        *((f'... {name}', f'{cell(fr["per_hour"], ".0f")} /h ({fr["false_alarms"]} '
           f'stretches, {fr["trials"]} trials, {cell(fr["hours"], ".2f")} h); '
           f'{cell(fr["per_hour_margin"], ".0f")} /h against the true margin')
          for name, fr in sorted(by_file.items())),
        ('estimator state lost (STALE until re-initialized)', _losses_cell(s)),
        ('throughput', f'{cell(tp.get("sim_s_per_wall_s"))} x real time, '
         f'{cell(tp.get("sim_s_per_wall_s_per_core"))} x per core ({tp.get("workers")} '
         f'worker(s), {cell(tp.get("wall_s"), ".0f")} s wall)'),
    ]
    out = [f'### {r.label}: `{s["campaign"]}` ({_shown(s["campaign_file"])})', '',
           '| figure | value |', '|---|---|']
    out += [f'| {k} | {v} |' for k, v in rows]
    worst = s.get('worst', {})
    if worst.get('missed'):
        out += ['', 'Missed: ' + ', '.join(f'{w["id"]} ({w["scenario"]})'
                                           for w in worst['missed'])]
    if s.get('errors'):
        out += ['', f'Refused by the plant ({len(s["errors"])}): '
                + '; '.join(str(e) for e in s['errors'][:6])
                + (' ...' if len(s['errors']) > 6 else '')]
    return out + [''] + threshold_section(s)


def threshold_section(s: dict[str, Any]) -> list[str]:
    out = []
    for key, sweep in s.get('thresholds', {}).items():
        if not sweep:
            continue
        out += [f'| `{key}` | ' + ' | '.join(cell(p['value'], 'g') for p in sweep) + ' |',
                '|---|' + '---|' * len(sweep)]
        for what, k, fmt in (('warned < 1 s ahead or missed', 'late', 'd'),
                             ('missed (any)', 'missed_any', 'd'),
                             ('false alarms /h', 'false_alarms_per_hour', '.0f'),
                             ('median lead s', 'lead_p50_s', '.2f')):
            out.append(f'| {what} | ' + ' | '.join(cell(p.get(k), fmt) for p in sweep) + ' |')
        out.append('')
    return out


def _lift(row: dict[str, Any]) -> float:
    """The larger edge lift of a trial, mm."""
    return float(max(row['max_rear_lift_mm'], row['max_front_lift_mm']))


def _by_scenario(r: Run) -> dict[str, dict[str, Any]]:
    return {row['scenario']: row for row in r.rows if not row['limiter']}


def model_form_section(runs: list[Run]) -> list[str]:
    """Per plant: the campaign figures; against the first: the paired shifts."""
    out = ['| plant | lift-offs | detected | missed (missable) | lead p5 / p50 / p95 s | '
           'median max lift mm | overturned | false alarms /h (true margin) | first lift-off '
           'shift median / max abs s | lead shift median s | max lift change median / p95 abs '
           '% | lift on one side only |',
           '|---|---|---|---|---|---|---|---|---|---|---|---|']
    ref = _by_scenario(runs[0])
    for r in runs:
        s = r.summary
        lifts = [_lift(row) for row in r.rows if row['class'] == 'lift_off']
        mine = _by_scenario(r)
        both = [k for k in ref if k in mine and ref[k]['first_lift_s'] is not None
                and mine[k]['first_lift_s'] is not None]
        d_lift = [mine[k]['first_lift_s'] - ref[k]['first_lift_s'] for k in both]
        d_lead = [mine[k]['lead_s'] - ref[k]['lead_s'] for k in both
                  if mine[k]['lead_s'] is not None and ref[k]['lead_s'] is not None]
        d_max = [100.0 * (_lift(mine[k]) - _lift(ref[k])) / _lift(ref[k]) for k in both
                 if _lift(ref[k]) > 1.0 and not (ref[k]['overturned'] or mine[k]['overturned'])]
        one = sorted(k for k in ref if k in mine and (ref[k]['first_lift_s'] is None)
                     != (mine[k]['first_lift_s'] is None))
        fa = s['false_alarms']
        shift = ('(reference)' if r is runs[0] else
                 f'{cell(float(np.median(d_lift)) if d_lift else math.nan, "+.3f")} / '
                 f'{cell(max(map(abs, d_lift)) if d_lift else math.nan, ".3f")}')
        lead = '-' if r is runs[0] or not d_lead else cell(float(np.median(d_lead)), '+.3f')
        dmax = '-' if r is runs[0] or not d_max else (
            f'{cell(float(np.median(d_max)), "+.1f")} / '
            f'{cell(float(np.percentile(np.abs(d_max), 95)), ".1f")}')
        out.append(
            f'| {r.label} | {s["lift_off_trials"]} | {s["detected"]} | {s["missed"]} '
            f'({s["missable"]}) | {_pct(s["lead_time_s"])} | '
            f'{cell(float(np.median(lifts)) if lifts else math.nan, ".1f")} | {s["overturned"]} | '
            f'{cell(fa["per_hour"], ".0f")} ({cell(fa["per_hour_margin"], ".0f")}) | {shift} | '
            f'{lead} | {dmax} | {"-" if r is runs[0] else (", ".join(one) or "none")} |')
    return out + ['']


def write_page(path: Path, campaigns: list[Run], model_form: list[Run], rev: str) -> Path:
    today = datetime.date.today().isoformat()
    lines = ['# Campaign results (generated)', '',
             f'Generated by `python -m tipover_monitor.campaign.results` (`scripts/campaigns` '
             f'runs the campaigns and then this) at commit {rev} on {today}. Every number comes '
             'from the output directories named below; `docs/campaigns.md` says what each '
             'figure means and what the numbers show.', '']
    for r in campaigns:
        code = (f'the code of commit {r.summary["code"]}' if r.summary.get('code') else
                'its code not recorded: a run from before summary.json kept it')
        lines += campaign_section(r) + [f'(from `{r.path}`; {code})', '']
    if model_form:
        lines += ['### Model-form study: the same scenarios and sensor seeds on other plants '
                  '(no limiter)', '',
                  f'Reference: `{model_form[0].label}`; each row is '
                  f'`tipover_campaign {model_form[0].summary["campaign"].split("+")[0]} --plant '
                  f'PLANT --limiter off --limit {model_form[0].summary["trials"]}`. Shifts are '
                  'the plant minus the reference, over the scenarios that lift on both (the '
                  'largest lift: those that lift more than 1 mm and overturn on neither; an '
                  'overturn ends the run, its lift is where it stopped).', '']
        lines += model_form_section(model_form)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text('\n'.join(lines) + '\n', encoding='utf-8')
    return path


def _pairs(items: list[str], flag: str) -> list[tuple[str, Path]]:
    out = []
    for it in items:
        label, sep, p = it.partition('=')
        if not sep or not label or not p:
            raise ValueError(f'{flag} {it!r}: expected LABEL=DIR')
        out.append((label, Path(p)))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='python -m tipover_monitor.campaign.results',
                                 description='Write the generated campaign results page from '
                                 'campaign output directories.')
    ap.add_argument('-o', '--out', type=Path, default=Path('docs/campaign_results.md'))
    ap.add_argument('--campaign', action='append', default=[], metavar='LABEL=DIR')
    ap.add_argument('--model-form', action='append', default=[], metavar='LABEL=DIR',
                    help='the first is the reference')
    args = ap.parse_args(argv)
    from tipover_monitor.revision import git_rev

    try:
        camps = [load_run(a, b) for a, b in _pairs(args.campaign, '--campaign')]
        mf = [load_run(a, b) for a, b in _pairs(args.model_form, '--model-form')]
    except (ValueError, KeyError, json.JSONDecodeError) as exc:
        print(f'campaign results: error: {exc}', file=sys.stderr)
        return 2
    if not camps and not mf:
        print('campaign results: error: nothing to write (no --campaign, no --model-form)',
              file=sys.stderr)
        return 2
    print(f'wrote {write_page(args.out, camps, mf, git_rev())}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
