# SPDX-License-Identifier: Apache-2.0
"""What counts in a trial: warning stretches, lead at lift-off, false alarms (by hand)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tipover_monitor.campaign.events import (
    false_alarms,
    intervals,
    lead_at,
    level_at,
    stretches,
)
from tipover_monitor.monitor.codes import CAUTION, DANGER, SAFE, STALE, TIPPING, WARNING

T = np.arange(10) * 0.5


def test_stretches_are_runs_of_warning_or_worse_and_stale_is_not_a_warning():
    lv = np.array([SAFE, WARNING, DANGER, CAUTION, STALE, TIPPING, TIPPING, SAFE, WARNING,
                   WARNING])
    np.testing.assert_allclose(stretches(T, lv), [[0.5, 1.5], [2.5, 3.5], [4.0, 4.5]])
    np.testing.assert_allclose(stretches(T, lv, DANGER), [[1.0, 1.5], [2.5, 3.5]])
    assert stretches(T, np.full(10, STALE)).shape == (0, 2)


def test_lead_counts_from_the_last_onset_within_the_window_not_before_the_profile():
    st = np.array([[0.5, 1.5], [2.5, 3.5]])
    assert lead_at(st, 3.0, 0.0, 0.1) == 0.5
    assert lead_at(st, 3.0, 0.0, 2.0) == 0.5          # from the last onset, not the first
    assert lead_at(st, 1.0, 0.8, 1.0) == pytest.approx(0.2)   # clipped to the profile start
    assert lead_at(st, 2.0, 0.0, 1.0) == 1.5          # a gap at the lift: warned before
    assert math.isnan(lead_at(st, 2.0, 0.0, 0.4))     # ... but not within the window: a miss
    assert math.isnan(lead_at(st, 0.4, 0.0, 3.0))     # nothing before the lift
    assert math.isnan(lead_at(st, math.nan, 0.0, 3.0))


def test_level_at_an_instant_is_the_last_output_at_or_before_it():
    lv = np.array([SAFE, WARNING, DANGER, CAUTION, STALE, TIPPING, TIPPING, SAFE, WARNING,
                   WARNING])
    assert level_at(T, lv, 2.0) == STALE and level_at(T, lv, 2.2) == STALE
    assert level_at(T, lv, 0.49) == SAFE and level_at(T, lv, -1.0) == -1
    assert level_at(T, lv, math.nan) == -1


def test_a_false_alarm_has_no_unload_from_its_start_to_a_horizon_after_its_end():
    st = np.array([[0.0, 1.0], [5.0, 6.0], [10.0, 11.0]])
    unl = intervals(np.arange(0, 20, 0.5), (np.arange(0, 20, 0.5) >= 8.5)
                    & (np.arange(0, 20, 0.5) <= 9.0))
    np.testing.assert_allclose(unl, [[8.5, 9.0]])
    # [0, 1]: nothing up to 4 s -> false; [5, 6]: unload at 8.5 <= 6 + 3 -> true; [10, 11]:
    # the unload ended before it began -> false
    assert false_alarms(st, unl, 3.0) == 2
    assert false_alarms(st, unl, 2.0) == 3
    assert false_alarms(st, unl, 3.0, t_from=2.0) == 1
