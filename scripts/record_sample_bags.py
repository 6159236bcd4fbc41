#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Record the sample bags in bags/ from live runs over DDS (loopback, a domain id of our own).

    .venv/bin/python scripts/record_sample_bags.py [--out bags] [RUN ...]

Runs: pick_and_place (nominal friction), aggressive (tip-over), low_friction (pick-and-place
task with the simulator on the low friction set). Each run: simulator + predictor + warning,
bag_record (default topics), then the scenario player; the recorder is stopped with SIGINT
after the player's tail. ~25 s per run.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from tipover_monitor import ros_env  # noqa: E402

PY = sys.executable
RUNS = {
    'pick_and_place': (['scenario:=pick_and_place'], 'pick_and_place'),
    'aggressive': (['scenario:=aggressive'], 'aggressive'),
    'low_friction': (['friction:=low', 'payload:=5000.0', 'initial_boom:=0.9',
                      'initial_stick:=-2.4'], 'pick_and_place'),
    # 60 s, ~5.5 MB: not a sample bag in bags/, for benchmarks (--out elsewhere)
    'work_cycle': (['scenario:=work_cycle'], 'work_cycle'),
}
SAMPLE_RUNS = ['pick_and_place', 'aggressive', 'low_friction']


def node(name: str, params: list[str]) -> list[str]:
    cmd = [PY, '-m', f'tipover_monitor.nodes.{name}', '--ros-args']
    for p in params:
        cmd += ['-p', p]
    return cmd


def stop(procs: list[subprocess.Popen]) -> None:
    ros_env.stop_process_groups(procs, grace=8.0)


def run(name: str, out: Path, env: dict[str, str], logs: Path) -> int:
    sim_params, scenario = RUNS[name]
    procs: list[subprocess.Popen] = []

    def start(cmd: list[str], label: str) -> subprocess.Popen:
        fh = open(logs / f'{name}-{label}.log', 'wb')
        p = subprocess.Popen(cmd, env=env, stdout=fh, stderr=subprocess.STDOUT,
                             start_new_session=True)
        fh.close()
        procs.append(p)
        return p

    try:
        start(node('simulator', sim_params), 'simulator')
        start(node('predictor', []), 'predictor')
        start(node('warning', []), 'warning')
        rec = start([PY, '-m', 'tipover_monitor.bag.record', '-o', str(out / name),
                     '--overwrite', '--progress', '5'], 'record')
        time.sleep(8.0)     # nodes up (numba cache load), recorder subscribed, warning valid
        player = start(node('scenario_player', [f'scenario:={scenario}', 'tail:=2.0']),
                       'player')
        from tipover_monitor.model.scenario import load_scenario

        player.wait(timeout=load_scenario(scenario).duration + 30.0)
        time.sleep(1.0)
        os.killpg(rec.pid, signal.SIGINT)
        rc = rec.wait(timeout=20)
        print(f'{name}: recorder exit {rc}; {(logs / f"{name}-record.log").read_text()[-400:]}')
        return rc
    finally:
        stop(procs)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('runs', nargs='*', default=SAMPLE_RUNS)
    ap.add_argument('--out', type=Path, default=ROOT / 'bags')
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    logs = ROOT / 'out' / 'sample-bag-logs'
    logs.mkdir(parents=True, exist_ok=True)
    rc = 0
    with ros_env.reserve_domain_id() as domain:
        env = ros_env.child_env(domain)
        for r in a.runs:
            rc |= run(r, a.out, env, logs)
    return rc


if __name__ == '__main__':
    sys.exit(main())
