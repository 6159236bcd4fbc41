# SPDX-License-Identifier: Apache-2.0
"""Demo: the monitor over DDS on the built-in runs or on any scenario files.

Without --scenario: three runs (pick-and-place; aggressive without and with the limiter);
with it, each scenario file without and/or with the limiter.
Nodes run as separate processes (simulator, predictor, warning, the limiter for limited runs,
the scenario player, and the operator display, whose URL is printed); this process plays the
observer: live status line, summary table, ``summary.json``, an MCAP bag and a PNG report in
the output folder it prints.

    python -m tipover_monitor.demo [--scenario FILE [FILE ...]] [--limiter on|off|both]
                                   [--sensor-profile NAME] [--out DIR]   (scripts/demo runs it)

``summary.json``: ``{"runs": [{"scenario": <file stem>, "limiter": bool, "max_rear_lift_mm",
"max_front_lift_mm", "upright", "motion_delivered" (0-1), "first_lift_s", "first_warning_s",
"warning_lead_s"}, ...]}``; lifts are the simulator's truth above the undeformed spring line
(negative while in contact), times in s from the scenario start, null where there is none.
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import math
from pathlib import Path
import re
import subprocess
import sys
import time

from tipover_monitor import ros_env
from tipover_monitor.demo_runs import display_url, plan_runs, summary_row
from tipover_monitor.monitor.codes import NOT_KNOWN, TIPPING
from tipover_monitor.monitor.codes import WARNING as LEVEL_WARNING

TOPICS_SENSOR = ('joint_states', 'base_odom', 'hydraulic_state', 'sim/ground_truth')
TOPICS_OTHER = ('valve_cmd', 'tipover/risk', 'tipover/command_limits', 'tipover/prediction')


def _start(cmd: list[str], log: Path) -> subprocess.Popen[bytes]:
    env = ros_env.child_env(ros_env.domain_id_from_env() or 0)
    with open(log, 'ab') as fh:
        return subprocess.Popen(cmd, env=env, stdout=fh, stderr=subprocess.STDOUT,
                                start_new_session=True)


def _stop(procs: list[subprocess.Popen[bytes]]) -> None:
    ros_env.stop_process_groups(procs)


def _node(name: str, *params: str) -> list[str]:
    cmd = [sys.executable, '-m', f'tipover_monitor.nodes.{name}', '--ros-args']
    for p in params:
        cmd += ['-p', p]
    return cmd


def main(argv: list[str] | None = None) -> int:  # noqa: C901
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--scenario', nargs='+', metavar='FILE', default=None,
                    help='scenario files (or built-in names) to run instead of the built-in '
                    'three runs')
    ap.add_argument('--limiter', choices=('on', 'off', 'both'), default=None,
                    help='with --scenario: run each without (off), with (on) or both ways '
                    '(default both); without it: the built-in runs (default: pick-and-place '
                    'off, aggressive off and on)')
    ap.add_argument('--sensor-profile', default=None, metavar='NAME',
                    help="the simulator's sensor_profile parameter (where it has one)")
    ap.add_argument('--out', type=Path, default=None, help='output folder')
    args = ap.parse_args(argv)
    try:
        runs = plan_runs(args.scenario, args.limiter)
    except ValueError as exc:
        print(f'demo: {exc}', file=sys.stderr)
        return 2
    ros_env.use_loopback(or_exit=True)   # before any DDS: this process and its children
    out = args.out or Path('out') / f'demo-{dt.datetime.now():%Y%m%d-%H%M%S}'
    out.mkdir(parents=True, exist_ok=True)

    from nav_msgs.msg import Odometry  # noqa: I001
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState
    from tipover_msgs.msg import (
        CommandLimits,
        GroundTruth,
        HydraulicState,
        StabilityPrediction,
        TipOverRisk,
        ValveCommand,
    )

    from tipover_monitor.model.scenario import load_scenario
    from tipover_monitor.nodes._common import command_qos, latched_qos, sensor_qos

    types = {'joint_states': JointState, 'base_odom': Odometry,
             'hydraulic_state': HydraulicState, 'sim/ground_truth': GroundTruth,
             'valve_cmd': ValveCommand, 'tipover/risk': TipOverRisk,
             'tipover/command_limits': CommandLimits, 'tipover/prediction': StabilityPrediction}
    rclpy.init()
    node = rclpy.create_node('demo_observer')
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    rec: list[tuple[str, int, object]] = []   # (topic, ns, msg), all runs
    results = []
    from tipover_monitor.plant.config import SimulatorConfig

    sensor_profile = args.sensor_profile or SimulatorConfig().sensor_profile
    print(f'sensor profile: {sensor_profile}'
          f'{"" if args.sensor_profile else " (the simulator default)"}', flush=True)
    cur: dict[str, list] = {}

    def cb(topic):
        def f(m):
            t = time.monotonic()
            cur.setdefault(topic, []).append((t, m))
            rec.append((f'/{run_label}/{topic}', time.time_ns(), m))
        return f

    run_label = ''
    for topic, ty in types.items():
        q = sensor_qos() if topic in TOPICS_SENSOR else (
            latched_qos() if topic.startswith('tipover/c') or topic == 'tipover/risk'
            else command_qos())
        node.create_subscription(ty, topic, cb(topic), q)

    t_demo = time.monotonic()
    logs = out / 'logs'
    logs.mkdir(exist_ok=True)
    display = _start(_node('display', 'port:=0'), logs / 'display.log')
    url = display_url(logs / 'display.log', display)
    print(f'operator display: {url}' if url else
          f'operator display did not start (see {logs / "display.log"})', flush=True)
    try:
        for scen_name, limiter in runs:
            scen = load_scenario(scen_name)
            stem = Path(scen_name).stem
            run_label = re.sub(r'[^A-Za-z0-9_]', '_', stem) + ('_limited' if limiter else '')
            cur.clear()
            t_run = time.time()  # messages stamped before this belong to the previous run
            sim = _start(_node('simulator', f'scenario:={scen_name}',
                               f'sensor_profile:={sensor_profile}'),
                         _log(logs, run_label, 'simulator'))
            procs = [sim,
                     _start(_node('predictor'), _log(logs, run_label, 'predictor')),
                     _start(_node('warning'), _log(logs, run_label, 'warning'))]
            if limiter:
                procs.append(_start(_node('limiter'), _log(logs, run_label, 'limiter')))
            try:
                def fresh(msgs, stamp, t_run: float = t_run) -> bool:  # noqa: ANN001
                    return any(stamp(m) >= t_run for _, m in msgs)

                def ready() -> bool:
                    # this run's simulator is publishing, and a risk computed from it is valid
                    # (messages of the previous run may still sit in the subscription queues)
                    return (fresh(cur.get('sim/ground_truth', []), _stamp_s)
                            and fresh([(t, m) for t, m in cur.get('tipover/risk', [])
                                       if m.level not in NOT_KNOWN], _stamp_s))

                end = time.monotonic() + 30
                while time.monotonic() < end and not ready():
                    ex.spin_once(timeout_sec=0.05)
                cur.clear()  # drop what the previous run left in the queues
                settle = time.monotonic() + (2.5 if limiter else 0.5)
                while time.monotonic() < settle:
                    ex.spin_once(timeout_sec=0.05)
                topic = 'operator/valve_cmd' if limiter else 'valve_cmd'
                t0 = time.monotonic()
                listeners = '[limiter]' if limiter else '[simulator,predictor,demo_observer]'
                if url:
                    print(f'{run_label}: operator display at {url}', flush=True)
                player = _start(_node('scenario_player', f'scenario:={scen_name}',
                                      f'topic:={topic}', 'tail:=1.5',
                                      f'wait_for_nodes:={listeners}'),
                                _log(logs, run_label, 'player'))
                procs.append(player)
                last_print = 0.0
                while player.poll() is None and time.monotonic() - t0 < scen.duration + 20:
                    ex.spin_once(timeout_sec=0.02)
                    if time.monotonic() - last_print > 0.2:
                        last_print = time.monotonic()
                        r = cur.get('tipover/risk', [(0, None)])[-1][1]
                        g = cur.get('sim/ground_truth', [(0, None)])[-1][1]
                        if r is not None and g is not None:
                            print(f'\r{run_label:24s} t={time.monotonic() - t0:5.1f} s  '
                                  f'{r.level_name:8s} margin {r.min_margin_predicted:4.2f}  '
                                  f'rear lift {1e3 * g.lift_rear:+7.1f} mm  ',
                                  end='', flush=True)
                print()
            finally:
                _stop(procs)
            results.append(_summarise(run_label, scen, cur, t0, stem, limiter))
    finally:
        _stop([display])
        ex.remove_node(node)
        node.destroy_node()
        rclpy.try_shutdown()

    _table(results)
    print(f'sensor profile: {sensor_profile}')
    summary = out / 'summary.json'
    summary.write_text(json.dumps({'runs': [summary_row(r) for r in results],
                                   'sensor_profile': sensor_profile}, indent=1) + '\n')
    bag = _write_bag(out / 'bag', rec, types, serialize_message)
    png = _plot(out / 'report.png', results)
    print(f'\nsummary: {summary}\nbag: {bag}\nreport: {png}\noutput folder: {out}  '
          f'({time.monotonic() - t_demo:.0f} s)')
    return 0


def _stamp_s(msg) -> float:  # noqa: ANN001
    return msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec


def _log(logs, run_label: str, name: str):
    """Per-run log file of a node (kept for every run, not overwritten by the next)."""
    return logs / f'{run_label}-{name}.log'


def motion_delivered(scen, gt) -> tuple[float, float]:  # noqa: ANN001
    """How much of the operator's commanded motion reached the valves, and what the rest would
    cost in time. The player replays the profile open loop: a limiter cannot make it slower,
    only cut its commands, so the cost is the missing motion

        delivered = int (|u_boom| + |u_stick|) dt applied / the same of the profile,
        cost = (1 - delivered) * the profile's active time (|u| > 0.05),

    i.e. the extra time an operator holding the profile's mean command would need (with a
    load-sensing pump the cylinder speed follows the valve opening). Up to an overturn only
    (the simulation then freezes): NaN, NaN for a run that overturned. ``gt``: (t, ground truth)
    pairs (``tipover_msgs/GroundTruth`` or :class:`tipover_monitor.plant.truth.Truth`)."""
    import numpy as np

    if not gt or any(g.status != 0 for _, g in gt):
        return math.nan, math.nan
    dt_s = 0.01
    prof = np.array([np.abs(scen.profile.at(t)).sum()
                     for t in np.arange(0.0, scen.duration, dt_s)])
    commanded = float(prof.sum()) * dt_s
    active = float((prof > 0.05).sum()) * dt_s
    t = np.array([g[0] for g in gt])
    u = np.array([abs(g.command_boom) + abs(g.command_stick) for _, g in gt])
    applied = float(np.sum(0.5 * (u[1:] + u[:-1]) * np.diff(t)))
    if commanded <= 0.0:
        return math.nan, math.nan
    delivered = min(applied / commanded, 1.0)
    return delivered, (1.0 - delivered) * active


def _summarise(label, scen, cur, t0, stem='', limiter=False):  # noqa: ANN001
    # the profile starts with the player's first command (it waits for its listeners first)
    t0 = next((t for t, _ in cur.get('valve_cmd', []) if t >= t0), t0)
    gt = [(t - t0, m) for t, m in cur.get('sim/ground_truth', []) if t >= t0]
    risk = [(t - t0, m) for t, m in cur.get('tipover/risk', []) if t >= t0]
    lifts = [t for t, g in gt if g.lift_rear > 0 or g.lift_front > 0]
    warn = [t for t, m in risk if LEVEL_WARNING <= m.level <= TIPPING]
    margins = [m.min_margin_predicted for _, m in risk if math.isfinite(m.min_margin_predicted)]
    delivered, cost = motion_delivered(scen, gt)
    return {
        'run': label, 'scenario': scen.name, 'scenario_file': stem or scen.name,
        'limiter': bool(limiter),
        'max_lift': max((g.lift_rear for _, g in gt), default=math.nan),
        'max_front_lift': max((g.lift_front for _, g in gt), default=math.nan),
        'min_margin': min(margins, default=math.nan),
        'first_lift': lifts[0] if lifts else math.nan,
        'first_warning': warn[0] if warn else math.nan,
        'lead': (lifts[0] - warn[0]) if lifts and warn and warn[0] <= lifts[0] else math.nan,
        'upright': all(g.status == 0 for _, g in gt),
        'delivered': delivered,
        'task_cost': cost,
        'gt': gt, 'risk': [(t, m.level if m.level not in NOT_KNOWN else -1) for t, m in risk],
    }


def _table(results) -> None:
    def f(v, fmt):
        if not isinstance(v, float) or not math.isfinite(v):
            width = ''.join(ch for ch in fmt.split('.')[0] if ch.isdigit())
            return '-'.rjust(int(width) if width else 4)
        return format(v, fmt)
    print('\nrun                       rear lift  front lift  min margin  1st lift  1st warning  '
          'lead  upright  motion delivered  task time cost')
    for r in results:
        print(f'{r["run"][:24]:24s} {f(r["max_lift"] * 1e3, "7.1f")} mm  '
              f'{f(r["max_front_lift"] * 1e3, "7.1f")} mm  {f(r["min_margin"], "10.2f")}  '
              f'{f(r["first_lift"], "6.2f")} s  {f(r["first_warning"], "9.2f")} s  '
              f'{f(r["lead"], "4.2f")} s  {"yes" if r["upright"] else "NO ":>7s}  '
              f'{f(100 * r["delivered"], "13.0f")} %  {f(r["task_cost"], "+10.2f")} s')
    print('(lifts: the simulator\'s truth above the undeformed spring line, negative in contact; '
          'times from the scenario start; motion delivered: valve opening applied / the operator '
          'profile\'s; task time cost: the time the missing motion takes at the profile\'s mean '
          'command; "-": none, or overturned)')


def _write_bag(path: Path, rec, types, serialize) -> Path:
    """The observed runs as one rosbag2 MCAP bag (tipover_monitor.bag.bagio's writer)."""
    from tipover_monitor.bag import bagio

    with bagio.BagWriter(path, overwrite=True) as w:
        for topic, ns, msg in rec:
            ty = type(msg)
            name = f'{ty.__module__.split(".")[0]}/msg/{ty.__name__}'
            if topic not in w.conns:
                w.add_topic(topic, name)
            raw, _ = bagio.canonical_cdr(w.store, serialize(msg), name, ty)
            w.write(topic, ns, raw)
    return path


def _plot(path: Path, results) -> Path:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(4, 1, figsize=(10, 11), sharex=True)
    for r in results:
        t = [x[0] for x in r['gt']]
        ax[0].plot(t, [x[1].pitch for x in r['gt']], label=r['run'])
        ax[1].plot(t, [1e3 * x[1].lift_rear for x in r['gt']], label=r['run'])
        ax[2].plot(t, [x[1].normal_force_rear / 1e3 for x in r['gt']],
                   label=f'{r["run"]} rear')
        ax[3].step([x[0] for x in r['risk']], [x[1] for x in r['risk']], where='post',
                   label=r['run'])
    ax[0].set_ylabel('base pitch (rad, REP 103)')
    ax[1].set_ylabel('rear edge lift (mm)')
    ax[1].axhline(0, color='k', lw=0.5)
    ax[2].set_ylabel('rear normal force (kN)')
    ax[3].set_ylabel('risk level (0 SAFE..4 TIPPING, -1 stale)')
    ax[3].set_xlabel('time from scenario start (s)')
    for a in ax:
        a.legend(fontsize=7)
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


if __name__ == '__main__':
    raise SystemExit(main())
