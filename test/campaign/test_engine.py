# SPDX-License-Identifier: Apache-2.0
"""The quick campaign in this process and on a 2-worker loopback cluster: the same records;
its outputs (and the summary recomputed from them); a trial re-run alone by id; Ctrl-C keeps
the finished trials; the levels recomputed from the recorded risk inputs are the recorded
ones."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from tipover_monitor.campaign.cli import main
from tipover_monitor.campaign.engine import run_trials
from tipover_monitor.campaign.generate import trials_of
from tipover_monitor.campaign.outputs import (
    TIMING_COLUMNS,
    load_results,
    read_rows,
    write_outputs,
)
from tipover_monitor.campaign.spec import load_campaign
from tipover_monitor.campaign.thresholds import replay_levels
from tipover_monitor.campaign.trial import TrialResult
from tipover_monitor.monitor.config import WarningConfig

SUMMARY_KEYS = {'trials', 'lift_off_trials', 'detected', 'missed', 'missed_any', 'lead_time_s',
                'false_alarm_rate_per_hour', 'overturned', 'overturned_with_limiter',
                'motion_delivered', 'payload_error', 'worst', 'partial', 'throughput',
                'shares', 'thresholds'}


def _computed(row: dict) -> dict:
    return {k: v for k, v in row.items() if k not in TIMING_COLUMNS}


@pytest.fixture(scope='module')
def quick() -> tuple[list[TrialResult], object]:
    spec = load_campaign('quick')
    return run_trials(trials_of(spec), workers=0)


def test_quick_campaign_in_process_and_on_a_two_worker_cluster_agree(quick, tmp_path):
    spec = load_campaign('quick')
    local, info0 = quick
    dist, info2 = run_trials(trials_of(spec), workers=2)
    assert info2.mode == 'local-cluster' and info2.workers == 2
    assert info2.address.startswith('tcp://127.0.0.1:')
    assert not info0.interrupted and not info2.interrupted and not info2.errors
    assert [r.trial.id for r in dist] == [r.trial.id for r in local]
    for a, b in zip(local, dist, strict=True):
        assert _computed(a.row) == _computed(b.row), a.trial.id
        np.testing.assert_array_equal(a.risk_inputs, b.risk_inputs)
    # the generator gives both kinds the campaign is for
    classes = {r.row['class'] for r in local}
    assert {'lift_off', 'near_limit'} <= classes
    s = write_outputs(tmp_path, spec, local, info0, planned=len(local))
    assert SUMMARY_KEYS <= set(s) and s['partial'] is False and s['trials'] == len(local)
    assert set(s['lead_time_s']) == {'p5', 'p50', 'p95'}
    assert s['throughput']['sim_s_per_wall_s'] > 0
    on_disk = json.loads((tmp_path / 'summary.json').read_text())
    assert on_disk['lift_off_trials'] == sum(r.row['class'] == 'lift_off' for r in local)
    assert len(read_rows(tmp_path / 'trials.csv')) == len(local)
    assert (tmp_path / 'report.png').stat().st_size > 10_000
    with np.load(tmp_path / 'timelines.npz') as z:
        np.testing.assert_array_equal(z[f'{local[0].trial.id}/risk_inputs'],
                                      local[0].risk_inputs)
    # what the run left is enough to recompute the summary without re-running
    back = load_results(tmp_path, spec)
    assert [b.row for b in back] == [a.row for a in local]
    assert [b.trial for b in back] == [a.trial for a in local]
    again = write_outputs(tmp_path / 'again', spec, back, info0, planned=len(local),
                          report=False)
    assert {k: v for k, v in again.items() if k != 'throughput'} == \
        {k: v for k, v in s.items() if k != 'throughput'}


def test_recomputed_levels_are_the_recorded_ones(quick):
    for r in quick[0]:
        ri = r.risk_inputs
        np.testing.assert_array_equal(replay_levels(ri, WarningConfig().risk),
                                      ri[:, 1].astype(int))


def test_a_trial_re_runs_alone_by_its_id(quick, tmp_path, capsys):
    assert main(['quick', '-o', str(tmp_path), '--trial', '00003', '--no-report']) == 0
    row = read_rows(tmp_path / 'trials.csv')
    assert len(row) == 1 and row[0]['id'] == '00003'
    want = {k: '' if v is None else str(v) for k, v in _computed(quick[0][3].row).items()}
    assert _computed(row[0]) == want
    assert 'trials 1/1' in capsys.readouterr().out


def test_ctrl_c_keeps_finished_trials_and_marks_the_summary_partial(tmp_path):
    spec = load_campaign('quick')

    def interrupt(res: TrialResult, done: int) -> None:
        if done == 2:
            raise KeyboardInterrupt

    res, info = run_trials(trials_of(spec)[:4], workers=0, on_result=interrupt)
    assert info.interrupted and len(res) == 2
    s = write_outputs(tmp_path, spec, res, info, planned=4, report=False)
    assert s['partial'] is True and s['trials'] == 2 and s['trials_planned'] == 4


def test_bad_arguments_are_named(tmp_path, capsys):
    assert main(['no_such_campaign', '-o', str(tmp_path)]) == 2
    assert 'no_such_campaign' in capsys.readouterr().err
    assert main(['quick', '-o', str(tmp_path), '--trial', '999']) == 2
    assert '--trial' in capsys.readouterr().err
    assert main(['quick', '-o', str(tmp_path), '--scheduler', 'localhost:8786']) == 2
    assert 'tcp://' in capsys.readouterr().err
    assert not Path(tmp_path / 'summary.json').exists()


def test_a_trial_the_plant_refuses_is_listed_by_id_and_the_others_run(tmp_path):
    """A slope steeper than the ground friction holds (the seed's mu_s = 0.05: 2.9 deg): the
    plant refuses to build it; the campaign goes on and names it."""
    from dataclasses import replace

    spec = load_campaign('quick')
    good = trials_of(spec)[0]
    bad = replace(good, id='00001', index=1, slope=0.1)
    res, info = run_trials([bad, good], workers=0)
    assert [r.trial.id for r in res] == [good.id]
    assert len(info.errors) == 1 and info.errors[0].startswith('trial 00001:')
    assert 'friction' in info.errors[0]
    s = write_outputs(tmp_path, spec, res, info, planned=2, report=False)
    assert s['trials_failed'] == 1 and s['partial'] is False and s['trials'] == 1


def test_sigterm_keeps_finished_trials_and_marks_the_summary_partial(tmp_path):
    """``kill`` (or a batch system's time-out) stops a campaign as Ctrl-C does: a job started
    in the background from a script ignores SIGINT, so SIGTERM is how it is stopped."""
    import os
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / 'out'
    p = subprocess.Popen([sys.executable, '-m', 'tipover_monitor.campaign.cli', 'quick',
                          '--workers', '0', '--limit', '6', '--no-report', '-o', str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        assert p.stdout is not None
        seen = ''
        t_end = time.monotonic() + 240.0
        while 'trials [' not in seen and time.monotonic() < t_end and p.poll() is None:
            seen += p.stdout.readline()         # the progress line: a trial has finished
        assert 'trials [' in seen, seen
        os.kill(p.pid, signal.SIGTERM)
        rest, _ = p.communicate(timeout=120)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert p.returncode == 130, seen + rest
    assert 'interrupted: keeping the' in rest
    s = json.loads((out / 'summary.json').read_text())
    assert s['partial'] is True and 1 <= s['trials'] < 6 and s['trials_planned'] == 6


def test_the_results_page_is_written_from_the_run_directories(quick, tmp_path, capsys):
    """docs/campaign_results.md's generator: every figure from summary.json / trials.csv; a
    model-form pairing of a run with itself shifts nothing; a missing directory is named."""
    from tipover_monitor.campaign.results import main as results_main

    spec = load_campaign('quick')
    local, info0 = quick
    s = write_outputs(tmp_path / 'q', spec, local, info0, planned=len(local), report=False,
                      code='abc1234')
    assert json.loads((tmp_path / 'q' / 'summary.json').read_text())['code'] == 'abc1234'
    page = tmp_path / 'results.md'
    assert results_main(['-o', str(page), '--campaign', f'quick={tmp_path / "q"}',
                         '--model-form', f'a={tmp_path / "q"}',
                         '--model-form', f'b={tmp_path / "q"}']) == 0
    text = page.read_text()
    assert f'**{s["detected"]} of {s["lift_off_trials"]}**' in text
    assert f'{s["lead_time_s"]["p50"]:.2f}' in text
    assert '| `warning_margin` |' in text
    assert '### quick: `quick` (config/campaigns/quick.yaml)' in text    # not /home/...
    assert 'the code of commit abc1234' in text          # what the trials ran, per campaign
    b = next(ln for ln in text.splitlines() if ln.startswith('| b |'))
    assert '+0.000 / 0.000' in b and '+0.0 / 0.0' in b and b.endswith('| none |')
    assert results_main(['-o', str(page), '--campaign', f'x={tmp_path / "nothing"}']) == 2
    assert 'nothing' in capsys.readouterr().err


def test_the_one_command_says_what_it_runs():
    import subprocess

    root = Path(__file__).resolve().parents[2]
    r = subprocess.run([str(root / 'scripts' / 'campaigns'), '--help'], capture_output=True,
                       text=True, timeout=30)
    assert r.returncode == 0 and 'docs/campaign_results.md' in r.stdout
    for what in ('quick', 'standard', 'stress', 'ground_eq17', '--page-only'):
        assert what in r.stdout
    bad = subprocess.run([str(root / 'scripts' / 'campaigns'), '--fast'], capture_output=True,
                         text=True, timeout=30)
    assert bad.returncode == 2 and "'--fast'" in bad.stderr
