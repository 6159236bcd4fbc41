# SPDX-License-Identifier: Apache-2.0
"""The demo's run plan (scenario files, limiter modes) and its summary.json rows (no DDS)."""

from __future__ import annotations

import json
import math

import pytest

from tipover_monitor.demo_runs import BUILT_IN_RUNS, plan_runs, summary_row

from .scenario_set import SCENARIOS


def test_built_in_runs_and_limiter_modes():
    assert plan_runs(None, None) == BUILT_IN_RUNS
    assert plan_runs(None, 'on') == [('pick_and_place', True), ('aggressive', True)]
    f = str(SCENARIOS / 'slow_creep.yaml')
    assert plan_runs([f], 'both') == [(f, False), (f, True)]
    assert plan_runs([f, 'aggressive'], 'off') == [(f, False), ('aggressive', False)]


def test_a_scenario_file_that_does_not_load_is_named_before_anything_starts(tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('name: x\ninitial: {q4: 9.0, q5: -2.4}\nduration: 3\nsegments: []\n')
    with pytest.raises(ValueError, match='bad.yaml'):
        plan_runs([str(bad)], 'on')
    with pytest.raises(ValueError, match='missing.yaml'):
        plan_runs([str(tmp_path / 'missing.yaml')], None)


def test_summary_row_has_the_documented_keys_and_nulls():
    r = {'scenario_file': 'my_lift', 'limiter': True, 'max_lift': -0.004, 'max_front_lift': 0.01,
         'upright': True, 'delivered': 0.42, 'first_lift': math.nan, 'first_warning': 0.7,
         'lead': math.nan}
    row = summary_row(r)
    assert list(row) == ['scenario', 'limiter', 'max_rear_lift_mm', 'max_front_lift_mm',
                         'upright', 'motion_delivered', 'first_lift_s', 'first_warning_s',
                         'warning_lead_s']
    assert row['max_rear_lift_mm'] == pytest.approx(-4.0) and row['first_lift_s'] is None
    assert json.loads(json.dumps({'runs': [row]}))['runs'][0]['warning_lead_s'] is None
