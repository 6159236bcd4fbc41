# SPDX-License-Identifier: Apache-2.0
"""The estimation report: ``--help`` starts nothing; ``--quick`` writes the markdown and the
figures with the numbers of its own run; an output it cannot write is refused naming it; the
degraded cases behave as docs/estimation.md says (no IMU: DEGRADED, not STALE; a configured
stream that stops: STALE within the input timeout, never an estimate from stale inputs)."""

from __future__ import annotations

import math
from pathlib import Path
import re
import subprocess
import sys

from import_probe import probe

from tipover_monitor.monitor.codes import ESTIMATE_DEGRADED, ESTIMATE_OK
from tipover_monitor.report import estimation
from tipover_monitor.report.estimation_runs import Case, run_case

ROOT = Path(__file__).resolve().parents[2]
PROBE = probe('estimation')


def test_help_describes_the_stages_and_starts_nothing(tmp_path: Path) -> None:
    cp = subprocess.run([sys.executable, '-c', PROBE, '--help', '--out', str(tmp_path / 'o')],
                        cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert cp.returncode == 0, cp.stderr
    assert 'usage: estimation_report' in cp.stdout and '--quick' in cp.stdout
    assert len(re.findall(r'^\s+\d\. ', cp.stdout, re.M)) == estimation.N_STAGES
    assert 'LOADED []' in cp.stdout
    assert not (tmp_path / 'o').exists()


def test_console_script_is_the_module_main() -> None:
    text = (ROOT / 'setup.py').read_text(encoding='utf-8')
    assert "'estimation_report = tipover_monitor.report.estimation:main'" in text


def test_unwritable_output_is_refused_naming_it(tmp_path: Path, capsys) -> None:
    blocker = tmp_path / 'file'
    blocker.write_text('not a directory')
    assert estimation.main(['--out', str(blocker / 'docs')]) == 2
    assert str(blocker / 'docs') in capsys.readouterr().err


def test_quick_report_writes_its_own_numbers(tmp_path: Path) -> None:
    assert estimation.main(['--quick', '--out', str(tmp_path)]) == 0
    md = (tmp_path / 'estimation.md').read_text()
    for name in ('estimation_pick_and_place_realistic.png', 'estimation_plants.png'):
        assert (tmp_path / 'figures' / name).stat().st_size > 10_000
        assert f'figures/{name}' in md
    rows = [ln for ln in md.splitlines() if ln.startswith('| pick_and_place / ')]
    assert {r.split(' | ')[0] for r in rows} >= {'| pick_and_place / perfect',
                                                 '| pick_and_place / realistic'}
    # the pitch errors in the table are this run's: sub-milliradian on the nominal plant
    for r in rows[:2]:
        rms = float(r.split(' | ')[1].split(' / ')[0])
        assert 0.0 < rms < 1.0, r
    assert 'streams joints + hydraulics | DEGRADED 100 %' in md
    # the live stage: the sample bag's published estimates against its recorded truth
    live = [ln for ln in md.splitlines() if ln.startswith('| pick_and_place | ')]
    assert len(live) == 1 and float(live[0].split(' | ')[3]) < 2.0, live   # pitch rms, mrad
    assert '--quick' in md            # says it is not the committed full run


def test_no_imu_is_degraded_and_a_stream_that_stops_goes_stale() -> None:
    """No IMU configured: every estimate DEGRADED (the base from the model alone), none OK;
    the pressures stopping at 4 s: estimates until the input timeout, then none."""
    r = run_case(Case('pick_and_place', streams=('joints', 'hydraulics')))
    assert set(r.series.status.tolist()) == {ESTIMATE_DEGRADED}
    assert not r.series.stale.any()
    cut = run_case(Case('pick_and_place', cut='hydraulics', cut_after=4.0))
    s = cut.series
    assert (s.status[s.t < 4.0] == ESTIMATE_OK).all() and not s.stale[s.t < 4.0].any()
    late = s.t > 4.0 + 0.5               # input_timeout (0.25 s) + the slowest period
    assert late.any() and s.stale[late].all()
    first = float(s.t[(s.t >= 4.0) & s.stale][0])
    assert 4.0 < first <= 4.5
    assert math.isfinite(cut.errors.pitch_rms_mrad)


def test_no_joint_angles_at_all_give_no_estimate_at_all() -> None:
    r = run_case(Case('slow_safe', cut='joints', cut_after=-1.0))
    assert r.series.stale.all()
    assert math.isnan(r.errors.pitch_rms_mrad)


def test_commands_taken_late_are_modelled_at_their_stamps() -> None:
    """A predictor busy with its rollouts takes the operator's commands 70 ms late: the
    estimate still follows the truth after the pick-and-place lift-off (with the commands
    modelled at their receive time it stayed on the front edge: the rear normal force 0
    against the truth's 8 kN, every instant after 6 s)."""
    r = run_case(Case('pick_and_place', command_delay=0.07))
    s = r.series
    after = (s.t > 6.0) & ~s.stale
    assert after.sum() > 100
    err = abs(s.fn_rear[after, 0] - s.fn_rear[after, 1])
    assert err.mean() < 4e3 and (s.fn_rear[after, 0] > 0.0).mean() > 0.9
