# SPDX-License-Identifier: Apache-2.0
"""``tipover_campaign CAMPAIGN.yaml -o OUT_DIR``: run a closed-loop robustness campaign of the
monitor (ROS-free) and write its summary, per-trial table and report. See
``docs/campaigns.md``."""

from __future__ import annotations

import argparse
from collections.abc import Iterator
from contextlib import contextmanager
import os
from pathlib import Path
import signal
import sys
from typing import Any


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog='tipover_campaign',
        description='Closed-loop robustness campaign of the tip-over monitor: every trial is a '
        'scenario (file or generated) x a plant draw x a sensor seed x limiter on/off, run '
        'through the monitor cycle code on the simulated plant with its sensor models. '
        'Writes OUT_DIR/summary.json, trials.csv, timelines.npz and report.png. Ctrl-C or '
        'SIGTERM keeps the finished trials and writes a summary marked "partial" (exit 130).')
    p.add_argument('campaign', help='campaign file (config/campaigns/NAME.yaml, or a built-in '
                   'name: quick, standard, stress, safe_work)')
    p.add_argument('-o', '--out', required=True, type=Path, help='output directory')
    p.add_argument('--workers', type=int, default=os.cpu_count() or 1,
                   help='worker processes of a loopback dask LocalCluster (default: the '
                   'cores); 0 runs in this process')
    p.add_argument('--scheduler', default='', help='use an existing dask scheduler '
                   '(tcp://HOST:PORT) instead of a local cluster')
    p.add_argument('--trial', default='', help='run only this trial id (e.g. 00042), in '
                   'this process')
    p.add_argument('--limit', type=int, default=0,
                   help='run only the first N trials (0: all)')
    p.add_argument('--plant', default='', help="run every trial on this plant file instead "
                   "of the campaign's plants (same scenarios and seeds: model-form studies)")
    p.add_argument('--limiter', default='', choices=['', 'off', 'on', 'both'],
                   help="override the campaign's limiter settings")
    p.add_argument('--no-report', action='store_true', help='skip report.png')
    p.add_argument('--summarize-only', action='store_true',
                   help='run nothing: recompute summary.json and report.png from the '
                   'trials.csv and timelines.npz already in OUT_DIR (e.g. after changing the '
                   'figures, or of a run stopped by Ctrl-C)')
    return p


@contextmanager
def _term_as_interrupt() -> Iterator[None]:
    """SIGTERM (``kill``, a batch system, a CI time-out; a job started in the background from
    a script ignores SIGINT) stops the run as Ctrl-C does: the finished trials are kept and
    the summary is marked partial. The previous handler is restored after."""
    def stop(signum: int, frame: Any) -> None:
        raise KeyboardInterrupt

    try:
        old = signal.signal(signal.SIGTERM, stop)
    except ValueError:                  # not the main thread: leave SIGTERM as it is
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


def _print_summary(s: dict[str, Any]) -> None:
    lt, tp = s['lead_time_s'], s['throughput']
    part = ' (PARTIAL: interrupted)' if s['partial'] else ''
    failed = f', {s["trials_failed"]} failed (summary.json errors)' if s['trials_failed'] else ''
    print(f'trials {s["trials"]}/{s["trials_planned"]}{part}{failed}; shares '
          + ', '.join(f'{k} {100 * v:.0f} %' for k, v in s['shares'].items()))
    print(f'lift-offs {s["lift_off_trials"]}: detected {s["detected"]}, missed {s["missed"]} '
          f'(of {s["missable"]} > 1 s after their cause), missed_any {s["missed_any"]}; '
          f'lead p5/p50/p95 {lt["p5"]}/{lt["p50"]}/{lt["p95"]} s')
    fa = s['false_alarms']
    print(f'false alarms {s["false_alarm_rate_per_hour"]} /h (no unload in the horizon; '
          f'{fa["per_hour_margin"]} /h with the true margin above the warning margin too; no '
          f'limiter, {fa["hours"]:.3f} h); overturned {s["overturned"]} without limiter, '
          f'{s["overturned_with_limiter"]} with (of {s["trials_with_limiter"]})')
    print(f'throughput: {tp.get("simulated_s")} s simulated in {tp.get("wall_s")} s wall on '
          f'{tp.get("workers")} worker(s) ({tp.get("mode")}): {tp.get("sim_s_per_wall_s")} x '
          f'real time, {tp.get("sim_s_per_wall_s_per_core")} x per core')


def _summarize_only(args: argparse.Namespace, spec: Any, planned: int) -> int:
    import json

    from tipover_monitor.campaign.engine import RunInfo
    from tipover_monitor.campaign.outputs import load_results, write_outputs

    try:
        results = load_results(args.out, spec)
    except (ValueError, KeyError) as exc:
        print(f'tipover_campaign: error: {exc}', file=sys.stderr)
        return 2
    info = RunInfo('from files', 0, 0)
    old = args.out / 'summary.json'
    before = json.loads(old.read_text()) if old.is_file() else {}
    tp = before.get('throughput', {})
    info.errors = list(before.get('errors', []))
    info.interrupted = len(results) + len(info.errors) < planned
    summary = write_outputs(args.out, spec, results, info, planned=planned,
                            report=not args.no_report, code=str(before.get('code', '')))
    summary['throughput'] = tp    # of the run that made the trials, not of this one
    old.write_text(json.dumps(summary, indent=2, allow_nan=False) + '\n', encoding='utf-8')
    _print_summary(summary)
    return 0


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    from tipover_monitor.campaign.generate import make_trial, parse_trial_id, trials_of
    from tipover_monitor.campaign.spec import CampaignError, load_campaign, with_overrides

    try:
        spec = with_overrides(load_campaign(args.campaign), plant=args.plant,
                              limiter=args.limiter)
        if args.trial:
            trials = [make_trial(spec, parse_trial_id(args.trial, spec.n_trials))]
        else:
            trials = trials_of(spec)
            if args.limit < 0:
                raise ValueError(f'--limit {args.limit}: expected N >= 0')
            trials = trials[:args.limit] if args.limit else trials
    except (CampaignError, ValueError) as exc:
        print(f'tipover_campaign: error: {exc}', file=sys.stderr)
        return 2
    if args.scheduler and not args.scheduler.startswith(('tcp://', 'tls://')):
        print(f'tipover_campaign: error: --scheduler {args.scheduler!r}: expected '
              'tcp://HOST:PORT', file=sys.stderr)
        return 2
    from tipover_monitor.campaign.engine import run_trials
    from tipover_monitor.campaign.outputs import write_outputs

    if args.summarize_only:
        return _summarize_only(args, spec, len(trials))
    from tipover_monitor.report.progress import ProgressBar

    workers = 0 if args.trial else args.workers
    where = args.scheduler or ('in this process' if workers <= 0 else
                               f'{workers} local worker process(es) on 127.0.0.1')
    print(f'campaign {spec.name} ({spec.source}): {len(trials)} of {spec.n_trials} trials, '
          f'{where}', flush=True)
    from tipover_monitor.revision import git_rev

    code = git_rev(('tipover_monitor', 'config'))   # what the trials run, as they start
    bar = ProgressBar(len(trials), 'trials ')
    counts = {'lift': 0, 'missed': 0}

    def on_result(res: Any, done: int) -> None:
        counts['lift'] += res.row['class'] == 'lift_off'
        counts['missed'] += res.row['missed']
        bar.update(done, f'lift-offs {counts["lift"]}, missed {counts["missed"]}')

    with _term_as_interrupt():
        results, info = run_trials(trials, workers=workers, scheduler=args.scheduler or None,
                                   on_result=on_result)
    if info.interrupted:
        print(f'\ninterrupted: keeping the {len(results)} finished trials', flush=True)
    summary = write_outputs(args.out, spec, results, info, planned=len(trials),
                            report=not args.no_report, code=code)
    if args.trial and results:
        print(results[0].row)
    _print_summary(summary)
    print(f'written: {args.out}/summary.json, trials.csv, timelines.npz'
          f'{"" if args.no_report else ", report.png"}')
    return 130 if info.interrupted else (1 if info.errors else 0)


if __name__ == '__main__':
    sys.exit(main())
