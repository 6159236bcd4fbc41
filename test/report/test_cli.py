# SPDX-License-Identifier: Apache-2.0
"""The report's command line: ``--help`` describes the stages and the options without starting
anything (no model, no matplotlib loaded, nothing written); a bad option is refused (exit 2)
naming it; the console script points at the same ``main``; the progress lines carry the
elapsed time and the stage times reach the markdown."""

from __future__ import annotations

import io
from pathlib import Path
import re
import subprocess
import sys

from import_probe import probe

from tipover_monitor.report.progress import Progress

ROOT = Path(__file__).resolve().parents[2]
PROBE = probe('validation')


def _run(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, '-c', PROBE, *args], cwd=cwd, capture_output=True,
                          text=True, timeout=120)


def test_help_describes_stages_and_options_and_starts_nothing(tmp_path: Path) -> None:
    cp = _run('--help', '--out', str(tmp_path / 'out'), cwd=tmp_path)
    assert cp.returncode == 0, cp.stderr
    for word in ('--out DIR', '--quick', 'validation.md', 'figures', 'load charts',
                 'claims table'):
        assert word in cp.stdout, word
    assert len(re.findall(r'^\s+\d\. ', cp.stdout, re.M)) == 8  # the stages
    assert 'LOADED []' in cp.stdout
    assert not (tmp_path / 'out').exists()


def test_bad_option_is_refused_with_its_name(tmp_path: Path) -> None:
    cp = _run('--fast', cwd=tmp_path)
    assert cp.returncode == 2
    assert '--fast' in cp.stderr and 'usage: validation_report' in cp.stderr


def test_console_script_is_the_module_main() -> None:
    text = (ROOT / 'setup.py').read_text(encoding='utf-8')
    hit = re.search(r"'validation_report = ([\w.]+):(\w+)'", text)
    assert hit, 'no validation_report console script in setup.py'
    module, func = hit.groups()
    assert (module, func) == ('tipover_monitor.report.validation', 'main')


def test_progress_lines_carry_elapsed_time_and_stage_times() -> None:
    out = io.StringIO()
    log = Progress(2, stream=out)
    log.stage('first', 'the first stage')
    log.step(1, 3, 'one of three')
    log.done('first done')
    log.stage('second', 'the second stage')
    log.info('detail')
    log.done('second done')
    lines = out.getvalue().splitlines()
    assert re.fullmatch(r'\[1/2\] the first stage \.\.\. \(at \d+\.\d s\)', lines[0])
    assert re.fullmatch(r'\s+\d+\.\d s  \(1/3\) one of three', lines[1])
    assert re.fullmatch(r'  ok  \[1/2\] first done \(\d+\.\d s; total \d+\.\d s\)', lines[2])
    assert lines[3].startswith('[2/2] the second stage')
    assert list(log.stage_times) == ['first', 'second']
    assert all(t >= 0.0 for t in log.stage_times.values())
