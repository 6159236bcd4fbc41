# SPDX-License-Identifier: Apache-2.0
"""Regenerate docs/estimation.md and its figures: the estimator against the plant's truth.

Runs the monitor's estimator (the predictor's input gate + ``monitor/estimator.py``, exactly
as the node runs them) on the plant's sensor streams, ROS-free on a virtual clock
(``report/estimation_runs.py``), and compares the state the rollouts would start from with the
truth:

  1. the scenarios with the perfect and the realistic sensor profile (nominal plant);
  2. the realistic profile on plants that are not the model (``config/plants/``);
  3. the degraded modes: the estimator without the IMU (on the nominal plant and on one whose
     springs are not the model's), and each stream stopping in the middle of the run (what
     the monitor still knows, and when it says so);
  4. live over DDS: the state estimates the predictor node published in the sample bags
     (bags/*, recorded with the realistic profile) against the truth recorded beside them;
  5. figures (estimate vs truth: pitch, rear normal force, payload) and the markdown.

Every number in the markdown is computed by this run (a few minutes on 2 cores; --quick a few
seconds). Output: OUT/estimation.md and OUT/figures/estimation_*.png.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import math
from pathlib import Path
import sys
from typing import TYPE_CHECKING

from tipover_monitor.report.command_line import report_parser

if TYPE_CHECKING:
    from tipover_monitor.report.estimation_runs import Case, CaseResult

N_STAGES = 5

REPO = Path(__file__).resolve().parents[2]
SAMPLE_BAGS = ('pick_and_place', 'aggressive', 'low_friction')
SCENARIOS = ('pick_and_place', 'aggressive', 'work_cycle', 'slow_safe', 'safe_work')
PLANTS = ('heavy_stick', 'hydraulics_slow', 'low_friction', 'payload_com_offset', 'slope_5deg',
          'soft_springs', 'stiff_springs', 'x0_low', 'x0_high', 'campaign_spread')
CUT_AT = 6.0   # s: the stream that stops in the degraded cases


def parser() -> argparse.ArgumentParser:
    return report_parser('estimation_report', __doc__, 'estimation.md',
                         'one case per stage (for the test); the committed report is the full run')


def cases(quick: bool) -> dict[str, list[Case]]:
    """The cases of each stage."""
    from tipover_monitor.report.estimation_runs import Case

    scen = SCENARIOS[:1] if quick else SCENARIOS
    plants = PLANTS[:1] if quick else PLANTS
    degraded = [Case('pick_and_place', streams=('joints', 'hydraulics'))]
    if not quick:
        degraded += [Case('pick_and_place', cut='hydraulics', cut_after=CUT_AT),
                     Case('pick_and_place', cut='imu', cut_after=CUT_AT),
                     Case('pick_and_place', cut='joints', cut_after=CUT_AT),
                     # a predictor that takes the commands 70 ms late (busy with a rollout)
                     Case('pick_and_place', command_delay=0.07),
                     # what the IMU is for: a plant whose springs are not the model's
                     Case('pick_and_place', plant='soft_springs'),
                     Case('pick_and_place', plant='soft_springs', streams=('joints', 'hydraulics'))]
    return {
        'profiles': [Case(s, p) for s in scen for p in ('perfect', 'realistic')],
        'plants': [Case('pick_and_place', 'realistic', p) for p in plants] + ([] if quick else [
            # the slope plant stands on the high friction set (the nominal one cannot hold a
            # machine on 5 deg): the monitor configured for that ground as well
            Case('pick_and_place', 'realistic', 'slope_5deg', monitor=(('friction', 'high'),))]),
        'degraded': degraded,
    }


def _run_stage(log, key: str, title: str, todo: list[Case]) -> list[CaseResult]:  # noqa: ANN001
    from tipover_monitor.report.estimation_runs import run_case

    log.stage(key, title)
    out = []
    for i, c in enumerate(todo, 1):
        r = run_case(c)
        e = r.errors
        log.step(i, len(todo), f'{c.label}: pitch rms {e.pitch_rms_mrad:.2f} mrad, F_rear rms '
                               f'{e.fn_rear_rms_kn:.1f} kN, payload {e.payload_err_pct:+.1f} %, '
                               f'stale {e.stale_pct:.0f} % ({r.wall_s:.1f} s)')
        out.append(r)
    worst = max((r.errors.fn_rear_rms_kn for r in out if math.isfinite(r.errors.fn_rear_rms_kn)),
                default=math.nan)
    log.done(f'{len(out)} cases, worst F_rear rms {worst:.1f} kN')
    return out


def _live_stage(log, quick: bool) -> list:  # noqa: ANN001
    from tipover_monitor.report.estimation_live import live_case

    log.stage('live', 'live over DDS: the sample bags')
    names = SAMPLE_BAGS[:1] if quick else SAMPLE_BAGS
    out = []
    for i, name in enumerate(names, 1):
        bag = REPO / 'bags' / name
        if not bag.is_dir():
            log.step(i, len(names), f'{bag}: not found (skipped)')
            continue
        r = live_case(bag)
        log.step(i, len(names), f'{name}: pitch rms {r.pitch_rms_mrad:.2f} mrad, F_rear rms '
                                f'{r.fn_rear_rms_kn:.1f} kN, state age {r.age_ms_mean:.0f} ms')
        out.append(r)
    log.done(f'{len(out)} bags')
    return out


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    # numba, the plant and matplotlib load only once the arguments are good
    from tipover_monitor.report.estimation_markdown import write_markdown
    from tipover_monitor.report.figures.estimation import plot_case, plot_plants
    from tipover_monitor.report.progress import Progress
    from tipover_monitor.revision import git_rev

    out = Path(args.out)
    figs = out / 'figures'
    rev = git_rev()         # the code that ran: before this run rewrites any tracked figure
    try:
        figs.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        print(f'estimation_report: cannot write to {out}: {exc}', file=sys.stderr)
        return 2
    log = Progress(N_STAGES)
    todo = cases(args.quick)
    res = {
        'profiles': _run_stage(log, 'profiles', 'scenarios x perfect / realistic sensors',
                               todo['profiles']),
        'plants': _run_stage(log, 'plants', 'realistic sensors on plants that are not the model',
                             todo['plants']),
        'degraded': _run_stage(log, 'degraded', 'degraded modes', todo['degraded']),
    }
    live = _live_stage(log, args.quick)
    log.stage('figures', 'figures and markdown')
    written = []
    for r in res['profiles']:
        if r.case.profile == 'realistic' and r.case.scenario in ('pick_and_place', 'aggressive'):
            written.append(plot_case(r, figs))
    if res['plants']:
        written.append(plot_plants(res['plants'], figs))
    md = write_markdown(out / 'estimation.md', res, written, live=live,
                        rev=rev, runtime=log.elapsed, quick=args.quick,
                        date=_dt.date.today().isoformat())
    log.done(f'{md} and {len(written)} figures')
    print(f'estimation_report: wrote {md} ({log.elapsed:.0f} s)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
