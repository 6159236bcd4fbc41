# SPDX-License-Identifier: Apache-2.0
"""bag_analyze: run the predictor and warning logic offline over a bag (no DDS).

Reads the measurements (joint_states and hydraulic_state; imu and base_odom when recorded) and
valve commands of a bag and drives the very classes the predictor and warning nodes run
(:mod:`tipover_monitor.monitor.predictor_cycle`, ``warning_cycle``) with a virtual clock: the
bag's receive times, the predictor's ``rate`` timer and its command-triggered cycles, the
warning's timer. The rollouts run on parallel threads (--jobs; the compiled model releases the
GIL) while the estimator goes on through the bag, so a bag is analyzed many times faster than
real time. The bag is checked whole first (every chunk, its CRC where stored, the message counts
against metadata.yaml).
Writes a new bag with the inputs, the offline ``/tipover/prediction``, ``/tipover/risk`` and
``/tipover/command_limits`` (a live run's outputs, if the bag has them, are kept under
``/live/...``), a PNG report (base skid/heave/pitch, edge heights against the undeformed spring
line, friction and normal forces from ``sim/ground_truth`` when recorded, risk level and limits
over time) and prints a summary: first lift-off, minimum margin, warning lead time and, when the
bag holds a live risk timeline, how closely the offline one reproduces it.

    bag_analyze bags/aggressive                      # -> bags/aggressive_analysis{,.png}
    bag_analyze run1 -o out/run1_offline --report out/run1.png --params-file my.params.yaml
    bag_analyze --fleet day/ -o out/day --workers 2   # every bag under day/, one summary:
        # out/day/<bag>_analysis{,.png,.json} and out/day/fleet_summary.json

Outputs are written under temporary names and renamed when complete; on any error nothing is
left at the output paths.

The stages live in :mod:`tipover_monitor.bag.analysis`.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
import math
import os
from pathlib import Path
import sys
import time

from tipover_monitor.bag import bagio
from tipover_monitor.bag.analysis.inputs import Inputs, read_inputs
from tipover_monitor.bag.analysis.offline import run_predictor, run_warning
from tipover_monitor.bag.analysis.outputs import older_definitions, write_bag
from tipover_monitor.bag.analysis.report import discard_report_child, file_id, write_report
from tipover_monitor.bag.analysis.summary import Summary, summarize
from tipover_monitor.bag.cli import ROS_ARGS_HELP, parse, run_tool
from tipover_monitor.bag.errors import (
    EXIT_CODES_HELP,
    EXIT_OK,
    BagOutputError,
    BagUsageError,
)
from tipover_monitor.bag.forked import ForkedCall, fork_available
from tipover_monitor.bag.throttle import Warnings
from tipover_monitor.monitor.config import PredictorConfig, WarningConfig
from tipover_monitor.monitor.samples import HYDRAULICS, IMU, JOINTS, ODOM
from tipover_monitor.settings import params_file as PF
from tipover_monitor.settings.schema import SettingsError, with_values

STREAMS_KEY = 'estimator.streams'
TOPIC_OF = {JOINTS: 'joint_states', IMU: 'imu', HYDRAULICS: 'hydraulic_state',
            ODOM: 'base_odom'}          # bag.analysis.layout.MEASUREMENTS

__all__ = ['Inputs', 'Summary', 'analyze', 'build_parser', 'load_params', 'main']


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog='bag_analyze', description=__doc__.split('\n\n')[0],
        epilog=__doc__.split('\n\n', 1)[1].rsplit('\n\n', 1)[0] + '\n\n' + EXIT_CODES_HELP
        + f'\n  {ROS_ARGS_HELP} and ignored (no ROS here).',
        formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('bag', nargs='?', default=None,
                    help='rosbag2 folder with joint_states, hydraulic_state (and imu, '
                    'base_odom, valve_cmd)')
    ap.add_argument('-o', '--output', default=None,
                    help='output bag folder (default: BAG_analysis); with --fleet: OUT_DIR')
    ap.add_argument('--report', default=None, help='PNG report (default: OUTPUT.png)')
    ap.add_argument('--no-bag', action='store_true', help='write no output bag')
    ap.add_argument('--no-report', action='store_true', help='write no PNG report')
    ap.add_argument('--no-inputs', action='store_true',
                    help='output bag: only the offline results, not the input topics')
    ap.add_argument('--overwrite', action='store_true', help='replace existing outputs')
    ap.add_argument('--params-file', default=None,
                    help='ROS 2 parameters YAML (predictor: / warning: sections, as '
                    'config/monitor.params.yaml); default: the nodes\' defaults')
    ap.add_argument('--namespace', default='', help='topic namespace in the bag (e.g. /robot1)')
    ap.add_argument('--skip-invalid', action='store_true',
                    help='drop non-finite measurements (as the live predictor does) instead '
                    'of failing with exit 5')
    ap.add_argument('-j', '--jobs', type=int, default=0,
                    help='rollout threads (default: one per CPU; 1 = all in the main thread)')
    ap.add_argument('--json', default=None, help='also write the summary as JSON here')
    ap.add_argument('-q', '--quiet', action='store_true',
                    help='no progress or warning lines (the summary still counts the warnings)')
    fl = ap.add_argument_group(
        'fleet mode', 'analyse every bag under a folder (a directory holding metadata.yaml, '
        'found recursively; *_analysis outputs skipped), one dask task per bag, with the other '
        'options above applied to each bag (--jobs default 1 here); writes '
        'OUT_DIR/<bag>_analysis{,.png,.json} and OUT_DIR/fleet_summary.json (per bag and '
        'totals: lift-offs warned before / missed, lead p5/p50/p95, failed bags with their '
        'error, bag-seconds per wall second); exit 1 if a bag failed, the others still run')
    fl.add_argument('--fleet', default=None, metavar='FOLDER',
                    help='analyse every bag under FOLDER into -o OUT_DIR (instead of BAG)')
    fl.add_argument('--workers', type=int, default=os.cpu_count() or 1,
                    help='worker processes of a loopback dask LocalCluster (default: the '
                    'cores); 0 runs in this process')
    fl.add_argument('--scheduler', default='', help='use an existing dask scheduler '
                    '(tcp://HOST:PORT) instead of a local cluster')
    return ap


# --- configuration -------------------------------------------------------------------------

def load_params(path: str | None) -> tuple[PredictorConfig, WarningConfig, float]:
    """Predictor + warning settings (and the warning rate) from a ROS 2 parameters file, read
    by the nodes' rules and validated by their schema (``tipover_monitor/monitor/config.py``)."""
    if path is None:
        w = WarningConfig()
        return PredictorConfig(), w, w.rate
    from tipover_monitor.nodes.parameters import NODE_NAMES

    try:
        pc = PF.read_settings(path, PredictorConfig, 'predictor', known_nodes=NODE_NAMES)
        wc = PF.read_settings(path, WarningConfig, 'warning', known_nodes=NODE_NAMES)
    except SettingsError as exc:
        raise BagUsageError(str(exc)) from exc
    return pc, wc, wc.rate


def _streams_set(path: str | None) -> bool:
    """Whether the parameters file gives the predictor's estimator.streams."""
    if path is None:
        return False
    return STREAMS_KEY in PF.node_values(PF.load(path), 'predictor')


def streams_for_bag(cfg: PredictorConfig, measured: list[str], ns: str, given: bool,
                    progress: Callable[[str], None]) -> PredictorConfig:
    """The estimator's streams as the bag's machine had them, unless the parameters file says:
    the default (joints + imu + hydraulics) without imu where the bag has none, odom where it
    has base_odom and no imu (a machine with odometry; tipover_monitor 0.1.0's bags)."""
    if given:
        return cfg
    prefix = ns.rstrip('/') + '/'
    have = {t[len(prefix):] if t.startswith(prefix) else t.lstrip('/') for t in measured}
    streams = [s for s in cfg.estimator.streams if TOPIC_OF[s] in have]
    if IMU not in have and ODOM not in streams and TOPIC_OF[ODOM] in have:
        streams.append(ODOM)
    if tuple(streams) == tuple(cfg.estimator.streams):
        return cfg
    progress(f'estimator streams from the bag\'s topics: {", ".join(streams)} '
             f'(set predictor {STREAMS_KEY} in --params-file to choose)')
    return with_values(cfg, {STREAMS_KEY: tuple(streams)}, where='bag_analyze')


# --- main ----------------------------------------------------------------------------------

def _paths(args: argparse.Namespace) -> tuple[Path, Path, Path]:
    bag = Path(args.bag)
    out = Path(args.output) if args.output else bag.with_name(bag.name.rstrip('/') + '_analysis')
    report = Path(args.report) if args.report else out.with_name(out.name + '.png')
    for p, skip in ((out, args.no_bag), (report, args.no_report)):
        if not skip and p.exists() and not args.overwrite:
            raise BagOutputError(f'{p}: already exists (use --overwrite)')
    return bag, out, report


def analyze(args: argparse.Namespace) -> Summary:
    t_wall = time.perf_counter()
    progress = (lambda s: None) if args.quiet else (
        lambda s: print(f'[bag_analyze] {s}', file=sys.stderr, flush=True))
    warnings = Warnings(progress)                 # the summary counts them, -q or not
    bag, out, report = _paths(args)
    pcfg, wcfg, wrate = load_params(args.params_file)
    with bagio.BagReader(bag) as reader:
        t_rd = time.perf_counter()
        checked = reader.verify()
        progress(f'{bag}: {reader.duration:.1f} s, '
                 f'{sum(t.count for t in reader.topics.values())} messages ({checked})')
        inp = read_inputs(reader, args.namespace, args.skip_invalid,
                          not args.no_inputs and not args.no_bag, progress, warnings)
        pcfg = streams_for_bag(pcfg, inp.measured, args.namespace,
                               _streams_set(args.params_file), progress)
        read_time = time.perf_counter() - t_rd
        # (feeding the predictor while the bag is decoded was measured slower: both are
        # GIL-bound Python, and the rollout threads' glue then waits for the GIL)
        t_an = time.perf_counter()
        preds, workers, refused = run_predictor(inp, pcfg, args.jobs, progress, warnings)
        t_first = inp.events[0][0] if inp.events else inp.t0
        risks = run_warning(preds, wcfg, wrate, t_first, inp.t_end)
        analysis_time = time.perf_counter() - t_an
        from tipover_monitor.model import load_machine
        kin = load_machine(payload=pcfg.payload_prior, friction=pcfg.friction).params.kinematics
        s = summarize(inp, preds, risks, kin, str(bag), reader.duration)
        s.workers, s.refused = workers, refused
        stale_defs = older_definitions(inp, reader)
        progress(f'{len(preds)} predictions in {analysis_time:.2f} s')
    t_out = time.perf_counter()
    if not args.no_bag and not args.no_inputs:
        s.not_copied = sorted(stale_defs)
    s.outputs = _write_outputs(args, inp, stale_defs, preds, risks, kin, pcfg.base_frame, out,
                               report)
    for line in warnings.summary():
        progress(line)
    s.warnings = dict(warnings.counts)
    s.analysis_time = analysis_time
    s.read_time = read_time
    s.output_time = time.perf_counter() - t_out
    s.wall_time = time.perf_counter() - t_wall
    s.speedup = s.duration / s.wall_time if s.wall_time > 0 else math.inf
    if args.json:
        import json
        Path(args.json).write_text(json.dumps(s.__dict__, indent=1, default=str))
    return s


def _write_outputs(args: argparse.Namespace, inp: Inputs, stale_defs: set[str], preds: list,
                   risks: list, kin: object, frame: str, out: Path, report: Path) -> list[str]:
    """The output bag and the PNG report (drawn in a forked child meanwhile): all or none."""
    written: list[str] = []
    title = f'{Path(args.bag).name}: offline analysis'
    report_job = None
    report_before = file_id(report)
    if not args.no_report and not args.no_bag and args.jobs != 1 and fork_available():
        # the report is drawn in a forked child while this process writes the bag
        report_job = ForkedCall(write_report, report, args.overwrite, inp, preds, risks, kin,
                                title)
    try:
        if not args.no_bag:
            written.append(str(write_bag(out, args.overwrite, inp, stale_defs, preds, risks,
                                         frame, not args.no_inputs)))
    except BaseException:
        if report_job is not None:
            discard_report_child(report_job, report, report_before)
        raise
    if not args.no_report:
        try:
            if report_job is not None:
                written.append(str(report_job.result()))
            else:
                written.append(str(write_report(report, args.overwrite, inp, preds, risks, kin,
                                                title)))
        except BaseException:
            if report_job is not None:       # failed, died, or interrupted while waited for
                discard_report_child(report_job, report, report_before)
            if not args.no_bag:
                import shutil
                shutil.rmtree(out, ignore_errors=True)   # all outputs or none
            raise
    return written


def _run(args: argparse.Namespace) -> int:
    if args.jobs < 0:
        raise BagUsageError('--jobs must be >= 0')
    if args.fleet is not None:
        if args.bag is not None:
            raise BagUsageError(f'give either BAG ({args.bag}) or --fleet FOLDER, not both')
        from tipover_monitor.bag.fleet import run_fleet
        return run_fleet(args, analyze)
    if args.bag is None:
        raise BagUsageError('expected BAG (or --fleet FOLDER)')
    s = analyze(args)
    print(s.text())
    return EXIT_OK


def main(argv: list[str] | None = None) -> int:
    args, _ros = parse(build_parser(), argv)       # ROS arguments: nothing to apply offline
    return run_tool('bag_analyze', _run, args)


if __name__ == '__main__':
    sys.exit(main())
