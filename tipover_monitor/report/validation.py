# SPDX-License-Identifier: Apache-2.0
"""Regenerate docs/validation.md and its figures from the model.

Stages (each prints a header, progress lines with the elapsed time, and one status line):

  1. vertical mode of the linearised full model (seed: ~3.5 Hz, ~0.47);
  2. profile selection: the pick-and-place command level / duration sweep behind
     config/scenarios/pick_and_place.yaml (the file the simulator and demo use too);
  3. the pick-and-place runs: LuGre with both ground models, the no-skid model, the
     friction sets;
  4. fast vs reference integrator;
  5. sensitivity of lift-off to payload, friction and suspension stiffness;
  6. static (ISO 10567) and dynamic load charts over reach and height;
  7. figures: the seed's Figs. 6-12, the sensitivity, the load charts;
  8. the claims table and the markdown.

Every number in the markdown is computed by this run (about a minute on 2 cores; --quick a
few seconds). Output: OUT/validation.md and OUT/figures/*.png.
"""

from __future__ import annotations

import argparse
import datetime as _dt
from pathlib import Path
import sys

from tipover_monitor.report.command_line import report_parser
from tipover_monitor.revision import git_rev

REPO = Path(__file__).resolve().parents[2]
N_STAGES = 8


def parser() -> argparse.ArgumentParser:
    return report_parser('validation_report', __doc__, 'validation.md',
                         'tiny grids and no reference integrator (for the test); the '
                         'committed report is the full run')


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    # the model (numba) and matplotlib load only once the arguments are good
    from tipover_monitor.model.scenario import load_scenario

    from . import charts as CH
    from . import stages as S
    from .claims import build_claims, model_issues
    from .figures import draw_all
    from .grids import FULL, QUICK, SCENARIO
    from .markdown import RunInfo, render, write
    from .progress import Progress
    from .results import Results

    grids = QUICK if args.quick else FULL
    out = Path(args.out)
    rev = git_rev()         # the code that ran: before this run rewrites any tracked figure
    (out / 'figures').mkdir(parents=True, exist_ok=True)
    log = Progress(N_STAGES)
    print(f'validation report ({grids.name}) -> {out}/validation.md', flush=True)

    scen = load_scenario(SCENARIO)
    modes = S.vertical_modes(log, scen)
    sweep = S.profile_sweep(log, grids, scen)
    pnp = S.pick_and_place(log, scen)
    integ = S.integrators(log, grids, scen, pnp)
    sens = S.sensitivity(log, grids, scen)
    end_q = pnp.nominal.result.q[-1]
    charts = CH.load_charts(log, grids, scen, (float(end_q[3]), float(end_q[4])))
    res = Results(modes=modes, sweep=sweep, pnp=pnp, integrators=integ, sensitivity=sens,
                  charts=charts)
    figs = draw_all(log, out / 'figures', scen.profile, res)

    log.stage('markdown', 'claims table and markdown')
    claims = build_claims(modes, pnp, sens, integ)
    cmd = 'python -m tipover_monitor.report.validation --out docs' + (' --quick' if args.quick
                                                                       else '')
    info = RunInfo(command=cmd, date=_dt.datetime.now(_dt.UTC).strftime('%Y-%m-%d %H:%M UTC'),
                   rev=rev, runtime=log.elapsed, stage_times=dict(log.stage_times))
    path = write(out, render(info, grids, scen, res, figs, claims, model_issues(pnp, charts)))
    for c in claims:
        log.info(f'{c.verdict:>20s}: {c.claim[:70]}')
    log.done(f'wrote {path} ({len(claims)} claims)')
    print(f'validation report done in {log.elapsed:.1f} s', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
