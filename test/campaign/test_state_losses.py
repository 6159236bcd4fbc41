# SPDX-License-Identifier: Apache-2.0
"""The campaign counts the estimator's state losses (a STALE stretch in the middle of work that
no level figure shows): the closed loop records when the estimator dropped its state, the
trial record counts them before the first lift-off, the summary over the trials that record
them (older records do not, and are not counted as zero)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tipover_monitor.campaign.metrics import summarize
from tipover_monitor.harness.loop import run_closed_loop
from tipover_monitor.monitor import plausibility as PL
from tipover_monitor.monitor.codes import NOT_KNOWN


def test_the_closed_loop_records_when_the_estimator_lost_its_state(monkeypatch):
    real = PL.state_problem
    calls = {'n': 0}

    def once(x: np.ndarray, Pc: np.ndarray, max_heave: float) -> str | None:
        calls['n'] += 1
        return 'injected' if calls['n'] == 1500 else real(x, Pc, max_heave)

    monkeypatch.setattr(PL, 'state_problem', once)
    r = run_closed_loop('slow_safe', limiter=False)
    print('losses at', r.state_losses, 'skid resets', r.skid_resets)
    assert r.state_losses.size == 1
    assert r.t_start < float(r.state_losses[0]) < float(r.t[-1]) - 2.0
    # it recovered (re-initialized): the later risk outputs are levels again, not STALE
    late = r.risk_level[r.risk_t > float(r.state_losses[0]) + 1.0]
    assert late.size and int(late[-1]) not in NOT_KNOWN


def _row(i: int, losses: int | None, before: int | None) -> dict:
    row = {'id': f'{i:05d}', 'scenario': 's', 'source': 'generated', 'limiter': False,
           'class': 'clear', 'operation_s': 10.0, 'false_alarms': 0,
           'false_alarms_margin': 0, 'lift_delay_s': None, 'detected': False,
           'missed': False, 'missed_any': False, 'lead_s': None, 'level_at_lift': -1,
           'motion_delivered': 1.0, 'payload_error_pct': 0.0, 'compute_mean_ms': 1.0,
           'compute_p99_ms': 2.0, 'overturned': False, 'max_rear_lift_mm': -1.0}
    if losses is not None:
        row.update(state_losses=losses, state_losses_before_lift=before, skid_resets=1)
    return row


@pytest.mark.parametrize('old', [0, 2])
def test_the_summary_counts_losses_over_the_trials_that_record_them(old):
    rows = [_row(0, 3, 1), _row(1, 0, 0), _row(2, 2, 2)] + [_row(9 + k, None, None)
                                                           for k in range(old)]
    lo = summarize(rows, planned=len(rows), partial=False)['state_losses']
    assert lo == {'trials_recorded': 3, 'losses': 5, 'trials_with_losses': 2,
                  'before_lift_off': 3, 'trials_before_lift_off': 2, 'skid_resets': 3,
                  'ids': ['00000', '00002']}
    assert not math.isnan(lo['losses'])
