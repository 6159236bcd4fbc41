# SPDX-License-Identifier: Apache-2.0
"""What a campaign leaves in its output directory:

* ``summary.json``: :func:`~tipover_monitor.campaign.metrics.summarize` + the threshold sweeps
  + the throughput + what was run (campaign file, seed, trials, ``partial``);
* ``trials.csv``: one row per finished trial (:mod:`~tipover_monitor.campaign.trial`);
* ``timelines.npz``: per trial its risk-tracker inputs, true unload intervals and decimated
  timeline (``<id>/risk_inputs`` ...), enough to redraw and re-threshold without re-running;
* ``report.png``: :mod:`~tipover_monitor.campaign.report`.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from tipover_monitor.campaign.engine import RunInfo
from tipover_monitor.campaign.metrics import summarize, worst_ids
from tipover_monitor.campaign.spec import CampaignSpec
from tipover_monitor.campaign.thresholds import sweeps
from tipover_monitor.campaign.trial import TrialResult, detection

# the columns that depend on where and when a trial ran, not on what it computed
TIMING_COLUMNS = ('wall_s', 'compute_mean_ms', 'compute_p99_ms')


def write_outputs(out: Path, spec: CampaignSpec, results: list[TrialResult], info: RunInfo, *,
                  planned: int, report: bool = True, code: str = '') -> dict[str, Any]:
    """``code``: the commit the trials ran from (``revision.git_rev`` of the package and
    its config when the run started; '' if not known), recorded in summary.json."""
    out.mkdir(parents=True, exist_ok=True)
    rows = [r.row for r in results]
    summary = {'campaign': spec.name, 'campaign_file': spec.source, 'seed': spec.seed,
               'sensor_profile': spec.sensor_profile, 'plants': list(spec.plants),
               'trials_in_campaign': spec.n_trials, 'code': code,
               **summarize(rows, planned=planned, partial=info.interrupted,
                           throughput=info.throughput(results)),
               'trials_failed': len(info.errors), 'errors': info.errors}
    summary['thresholds'] = sweeps(results) if results else {}
    (out / 'summary.json').write_text(json.dumps(summary, indent=2, allow_nan=False) + '\n',
                                      encoding='utf-8')
    if rows:
        with (out / 'trials.csv').open('w', newline='', encoding='utf-8') as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
        arrays: dict[str, np.ndarray] = {}
        for r in results:
            arrays[f'{r.trial.id}/risk_inputs'] = r.risk_inputs
            arrays[f'{r.trial.id}/unloads'] = r.unloads
            arrays[f'{r.trial.id}/timeline'] = r.timeline
        np.savez_compressed(out / 'timelines.npz', **arrays)   # type: ignore[arg-type]
        if report:
            from tipover_monitor.campaign.report import write_report

            write_report(out / 'report.png', results, summary, worst_ids(summary))
    return summary


def read_rows(path: Path) -> list[dict[str, str]]:
    """The rows of a ``trials.csv`` (as text)."""
    with path.open(newline='', encoding='utf-8') as fh:
        return list(csv.DictReader(fh))


TEXT_COLUMNS = ('id', 'scenario', 'source', 'plant', 'lift_edge', 'class')


def _value(key: str, text: str) -> Any:
    if key in TEXT_COLUMNS:
        return text
    if text == '':
        return None
    if text in ('True', 'False'):
        return text == 'True'
    f = float(text)
    return int(f) if f.is_integer() and '.' not in text and 'e' not in text else f


def typed_rows(path: Path) -> list[dict[str, Any]]:
    """The rows of a ``trials.csv`` with their values typed as the trials wrote them."""
    return [{k: _value(k, v) for k, v in text.items()} for text in read_rows(path)]


def load_results(out: Path, spec: CampaignSpec) -> list[TrialResult]:
    """The trial results a campaign run left in ``out`` (``trials.csv`` + ``timelines.npz``),
    their trials re-made from the campaign file by index; ValueError naming the file if the
    directory does not hold them or they do not belong to ``spec``."""
    from tipover_monitor.campaign.generate import make_trial
    from tipover_monitor.harness.loop import LoopTiming
    from tipover_monitor.monitor.config import PredictorConfig

    csv_path, npz_path = out / 'trials.csv', out / 'timelines.npz'
    if not csv_path.is_file() or not npz_path.is_file():
        raise ValueError(f'{out}: no trials.csv and timelines.npz of a campaign run')
    t_start, horizon = LoopTiming().lead_in, PredictorConfig().horizon
    results = []
    with np.load(npz_path) as z:
        for row in typed_rows(csv_path):
            trial = make_trial(spec, int(row['id']))
            if trial.name != row['scenario'] or trial.seed != row['seed']:
                raise ValueError(f'{csv_path}: trial {row["id"]} is not trial {trial.id} of '
                                 f'{spec.source}')
            i = row['id']
            ri = z[f'{i}/risk_inputs']
            lift = row['first_lift_s']   # the detection figures as defined now
            row.update(detection(ri, lift + t_start if lift is not None else math.nan,
                                 row['lift_delay_s'] if row['lift_delay_s'] is not None
                                 else math.nan, t_start, horizon))
            results.append(TrialResult(trial, row, ri, z[f'{i}/unloads'], z[f'{i}/timeline'],
                                       t_start, horizon))
    return results
