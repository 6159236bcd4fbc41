# SPDX-License-Identifier: Apache-2.0
"""``bag_analyze --fleet FOLDER -o OUT_DIR``: the offline analysis of every bag under FOLDER (a
fleet's day), one task per bag on the campaign's engine (:mod:`tipover_monitor.distributed_tasks`:
in this process, a loopback LocalCluster or a given scheduler), and one summary across them.

A bag is a directory holding ``metadata.yaml`` (found recursively; a bag's own subdirectories,
OUT_DIR and ``*_analysis`` outputs are not searched). Each bag's usual outputs go to
``OUT_DIR/<bag path relative to FOLDER>_analysis`` (+ ``.png``, ``.json``); OUT_DIR/
fleet_summary.json holds one record per bag and the totals. A bag that fails (any
:class:`~tipover_monitor.bag.errors.BagError`: damaged, missing topic, bad data...) is listed
with its exit code and message, and the others go on. A bag's record is a pure function of the
bag and the options: identical in-process and on a cluster (tested); only ``wall_s`` differs.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass
import json
import os
from pathlib import Path
import sys
from typing import Any

from tipover_monitor.bag.errors import (
    EXIT_FAILURE,
    EXIT_INTERRUPTED,
    EXIT_OK,
    BagError,
    BagOpenError,
    BagUsageError,
    Interrupted,
)
from tipover_monitor.distributed_tasks import RunInfo, run_info, run_tasks

SUMMARY = 'fleet_summary.json'
OUTPUT_SUFFIX = '_analysis'
# options of a single bag's analysis that the fleet sets itself, per bag
PER_BAG = ('output', 'report', 'json')


def find_bags(folder: Path, out: Path) -> list[Path]:
    """Every bag directory under ``folder`` (sorted; see the module docstring)."""
    if not folder.is_dir():
        raise BagOpenError(f'{folder}: --fleet expects a folder of bags')
    out_r = out.resolve()
    found: list[Path] = []
    for root, dirs, files in os.walk(folder):
        here = Path(root)
        if here.resolve() == out_r:
            dirs[:] = []
            continue
        if 'metadata.yaml' in files:
            found.append(here)
            dirs[:] = []                 # a bag's subdirectories are not bags of the fleet
            continue
        dirs[:] = sorted(d for d in dirs if not d.endswith(OUTPUT_SUFFIX))
    return sorted(found)


@dataclass(frozen=True)
class BagJob:
    bag: str          # path
    rel: str          # relative to the fleet folder: the record's name and the output prefix
    args: argparse.Namespace
    analyze: Callable[[argparse.Namespace], Any]   # bag.analyze.analyze (passed: no cycle)


def _record(rel: str, s: Any) -> dict[str, Any]:
    c = s.live_vs_offline or {}
    return {
        'bag': rel, 'duration_s': round(s.duration, 3), 'predictions': s.n_predictions,
        'stale_share': round(s.n_stale / s.n_predictions, 4) if s.n_predictions else None,
        'failed_predictions': s.n_failed, 'first_lift_off_s': s.first_lift_off,
        'lift_off_edge': s.lift_off_edge, 'lift_source': s.lift_source,
        'first_warning_s': s.first_warning, 'warning_lead_s': s.warning_lead,
        'max_level': s.max_level,
        'live_agreement_before_lift_off': (
            {'exact': c['exact_before_lift'], 'within_tol': c['within_tol_before_lift'],
             'window_s': c['window_before_lift_s'], 'tol_s': c['tol_s']}
            if 'exact_before_lift' in c else None),
        'live_agreement': ({'exact': c['exact'], 'within_tol': c['within_tol'],
                            'window_s': c['window_s']} if c else None),
        'warnings': dict(s.warnings), 'outputs': list(s.outputs),
        'error': None, 'exit_code': EXIT_OK,
    }


def analyze_bag(job: BagJob) -> dict[str, Any]:
    """One bag's record (a dask task: never raises for a bad bag, it says what was wrong)."""
    import time

    t0 = time.perf_counter()
    try:
        rec = _record(job.rel, job.analyze(job.args))
    except Interrupted as exc:          # Ctrl-C: the run stops (the engine keeps the others)
        raise KeyboardInterrupt from exc
    except BagError as exc:
        rec = {'bag': job.rel, 'error': f'{job.bag}: {exc}' if job.bag not in str(exc)
               else str(exc), 'exit_code': exc.exit_code}
    except Exception as exc:  # noqa: BLE001 -- a bug in one bag's analysis: keep the others
        rec = {'bag': job.rel, 'error': f'{job.bag}: internal error: {type(exc).__name__}: '
               f'{exc}', 'exit_code': EXIT_FAILURE}
    rec['wall_s'] = round(time.perf_counter() - t0, 3)
    return rec


def jobs_of(args: argparse.Namespace, folder: Path, out: Path,
            analyze: Callable[[argparse.Namespace], Any]) -> list[BagJob]:
    jobs = []
    for bag in find_bags(folder, out):
        rel = bag.relative_to(folder).as_posix()
        rel = folder.resolve().name if rel == '.' else rel
        base = out / (rel + OUTPUT_SUFFIX)
        a = argparse.Namespace(**vars(args))
        a.bag, a.output, a.fleet = str(bag), str(base), None
        a.report, a.json, a.quiet = str(base) + '.png', str(base) + '.json', True
        a.jobs = args.jobs or 1        # the bags run in parallel: one rollout thread each
        jobs.append(BagJob(str(bag), rel, a, analyze))
    return jobs


def summarize_fleet(folder: str, records: list[dict[str, Any]], info: RunInfo,
                    planned: int) -> dict[str, Any]:
    """The fleet's totals over the per-bag records (sorted by bag)."""
    from tipover_monitor.campaign.metrics import percentiles

    records = sorted(records, key=lambda r: r['bag'])
    ok = [r for r in records if r['error'] is None]
    lifts = [r for r in ok if r['first_lift_off_s'] is not None]
    warned = [r for r in lifts if r['warning_lead_s'] is not None and r['warning_lead_s'] > 0]
    bag_s = sum(r['duration_s'] for r in ok)
    rate = bag_s / info.wall_s if info.wall_s > 0 else None
    failed = [{'bag': r['bag'], 'exit_code': r['exit_code'], 'error': r['error']}
              for r in records if r['error'] is not None]
    failed += [{'bag': e.split(':', 1)[0], 'exit_code': EXIT_FAILURE, 'error': e}
               for e in info.errors]       # a task lost on the cluster (worker died)
    return {
        'folder': folder, 'bags': planned, 'analysed': len(ok), 'failed': len(failed),
        'partial': info.interrupted,
        'hours_analysed': round(bag_s / 3600.0, 4),
        'lift_offs': len(lifts), 'warned_before_lift_off': len(warned),
        'missed': len(lifts) - len(warned),
        'no_truth': sum(r['first_lift_off_s'] is None and r['lift_source'].startswith('no ')
                        for r in ok),
        'lead_time_s': percentiles([r['warning_lead_s'] for r in warned]),
        'bags_failed': failed,
        'throughput': {'mode': info.mode, 'workers': info.workers, 'cores': info.cores,
                       'bag_s': round(bag_s, 2), 'wall_s': round(info.wall_s, 2),
                       'bag_s_per_wall_s': round(rate, 3) if rate else None,
                       'bags_wall_s': round(sum(r['wall_s'] for r in records), 2)},
        'per_bag': records,
    }


def fleet_text(s: dict[str, Any]) -> str:
    lt, tp = s['lead_time_s'], s['throughput']
    lines = [f'fleet {s["folder"]}: {s["analysed"]}/{s["bags"]} bags analysed, '
             f'{s["hours_analysed"]:.3f} h{" (PARTIAL: interrupted)" if s["partial"] else ""}; '
             f'lift-offs {s["lift_offs"]}: warned before {s["warned_before_lift_off"]}, missed '
             f'{s["missed"]}; lead p5/p50/p95 {lt["p5"]}/{lt["p50"]}/{lt["p95"]} s; '
             f'{tp["bag_s"]} bag-s in {tp["wall_s"]} s wall on {tp["workers"]} worker(s) '
             f'({tp["mode"]}): {tp["bag_s_per_wall_s"]} bag-s per wall-s']
    lines += [f'failed {f["bag"]} (exit {f["exit_code"]}): {f["error"]}'
              for f in s['bags_failed']]
    return '\n'.join(lines)


def run_fleet(args: argparse.Namespace, analyze: Callable[[argparse.Namespace], Any]) -> int:
    """The fleet mode of ``bag_analyze``: ``analyze`` (``bag.analyze.analyze``) over every bag
    (see the module docstring); its exit code: 0, 1 if a bag failed, 130 if interrupted."""
    if args.output is None:
        raise BagUsageError('--fleet needs -o OUT_DIR')
    given = [f'--{k}' for k in ('report', 'json') if getattr(args, k) is not None]
    if given:
        raise BagUsageError(f'--fleet: {", ".join(given)} not allowed: every bag\'s outputs go '
                            'to OUT_DIR/<bag>_analysis{,.png,.json}')
    if args.scheduler and not args.scheduler.startswith(('tcp://', 'tls://')):
        raise BagUsageError(f'--scheduler {args.scheduler!r}: expected tcp://HOST:PORT')
    folder, out = Path(args.fleet), Path(args.output)
    jobs = jobs_of(args, folder, out, analyze)
    if not jobs:
        raise BagOpenError(f'{folder}: no bag (directory with metadata.yaml) found')
    summary_path = out / SUMMARY
    if summary_path.exists() and not args.overwrite:
        raise BagUsageError(f'{summary_path}: already exists (use --overwrite)')
    for j in jobs:
        Path(j.args.output).parent.mkdir(parents=True, exist_ok=True)
    from tipover_monitor.report.progress import ProgressBar

    where = args.scheduler or ('in this process' if args.workers <= 0 else
                               f'{args.workers} local worker process(es) on 127.0.0.1')
    stream = open(os.devnull, 'w') if args.quiet else sys.stderr  # noqa: SIM115
    print(f'[bag_analyze] fleet {folder}: {len(jobs)} bags, {where}', file=stream, flush=True)
    bar = ProgressBar(len(jobs), 'bags ', stream=stream)
    counts = {'lift': 0, 'failed': 0}

    def on_result(rec: dict[str, Any], done: int) -> None:
        counts['lift'] += rec.get('first_lift_off_s') is not None
        counts['failed'] += rec['error'] is not None
        bar.update(done, f'lift-offs {counts["lift"]}, failed {counts["failed"]}')

    info = run_info(RunInfo, args.workers, args.scheduler or None)
    try:
        records = run_tasks(analyze_bag, jobs, [j.rel for j in jobs], info,
                            workers=args.workers, scheduler=args.scheduler or None,
                            on_result=on_result, expected=())
    finally:
        if stream is not sys.stderr:
            stream.close()
    summary = summarize_fleet(str(folder), records, info, len(jobs))
    out.mkdir(parents=True, exist_ok=True)
    summary_path.write_text(json.dumps(summary, indent=1, allow_nan=False) + '\n',
                            encoding='utf-8')
    print(fleet_text(summary))
    print(f'wrote          {summary_path}')
    return EXIT_INTERRUPTED if info.interrupted else (1 if summary['failed'] else EXIT_OK)
