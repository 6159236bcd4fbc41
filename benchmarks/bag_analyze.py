#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Analyze-speed benchmark: bag_analyze on the sample bags, bag duration / wall time.

    .venv/bin/python benchmarks/bag_analyze.py [BAG ...] [--jobs N]

For each bag: the whole command line as a user runs it (a fresh interpreter: imports, numba
cache load, matplotlib, report), and the analysis core in-process (estimator, schedule,
rollouts, warning) once everything is loaded. Target (issue 4): >= 20x real time.
"""

from __future__ import annotations

import argparse
from pathlib import Path
import subprocess
import sys
import tempfile
import time

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('bags', nargs='*', default=[str(p) for p in sorted((ROOT / 'bags').iterdir())
                                                 if (p / 'metadata.yaml').is_file()])
    ap.add_argument('--jobs', type=int, default=0)
    a = ap.parse_args()
    from tipover_monitor.bag import analyze as A

    print(f'{"bag":16s} {"duration":>9s} {"CLI wall":>9s} {"CLI x":>7s} {"core":>7s} '
          f'{"core x":>7s} {"predictions":>12s}')
    with tempfile.TemporaryDirectory() as tmp:
        for bag in a.bags:
            name = Path(bag).name
            t0 = time.perf_counter()
            subprocess.run([sys.executable, '-m', 'tipover_monitor.bag.analyze', bag, '-o',
                            f'{tmp}/{name}_cli', '-q', '-j', str(a.jobs)], check=True,
                           stdout=subprocess.DEVNULL)
            cli = time.perf_counter() - t0
            args = A.build_parser().parse_args([bag, '-o', f'{tmp}/{name}', '-q', '--no-report',
                                                '-j', str(a.jobs)])
            A.analyze(args)     # warm: imports, numba cache
            args.overwrite = True
            s = A.analyze(args)
            print(f'{name:16s} {s.duration:8.1f}s {cli:8.2f}s {s.duration / cli:6.1f}x '
                  f'{s.analysis_time:6.2f}s {s.duration / s.analysis_time:6.1f}x '
                  f'{s.n_predictions:12d}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
