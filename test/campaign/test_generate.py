# SPDX-License-Identifier: Apache-2.0
"""Trials: re-runnable alone by id, paired across the limiter settings, their profiles as the
generator describes them."""

from __future__ import annotations

import numpy as np
import pytest

from tipover_monitor.campaign.generate import (
    ABRUPT_RAMP,
    Trial,
    make_trial,
    parse_trial_id,
    trials_of,
)
from tipover_monitor.campaign.spec import CampaignError, load_campaign, with_overrides


def test_a_trial_is_the_same_alone_and_in_its_campaign():
    spec = load_campaign('standard')
    alone = [make_trial(spec, i) for i in (0, 5, 400, spec.n_trials - 1)]
    again = [make_trial(spec, i) for i in (0, 5, 400, spec.n_trials - 1)]
    assert alone == again
    quick = load_campaign('quick')
    assert trials_of(quick)[3] == make_trial(quick, 3)


def test_limiter_settings_share_the_scenario_and_the_plant_draw():
    spec = load_campaign('quick')
    a, b = make_trial(spec, 4), make_trial(spec, 5)
    assert (a.limiter, b.limiter) == (False, True)
    assert (a.times, a.boom, a.stick, a.seed, a.payload) == (b.times, b.boom, b.stick, b.seed,
                                                           b.payload)
    c = make_trial(spec, 6)
    assert c.seed != a.seed and c.times != a.times


def test_scenario_files_come_first_each_repeat_with_its_own_seed():
    spec = load_campaign('standard')
    files = [make_trial(spec, i) for i in range(0, 2 * sum(s.repeat for s in spec.scenarios),
                                                 2)]
    assert all(t.source != 'generated' for t in files)
    assert len({t.seed for t in files}) == len(files)
    n_files = 2 * sum(s.repeat for s in spec.scenarios)
    assert make_trial(spec, n_files).source == 'generated'


def test_abrupt_stops_and_reversals_are_in_the_profile():
    spec = load_campaign('stress')
    seen_abrupt = seen_rev = False
    for i in range(0, 60, len(spec.limiter)):
        t = make_trial(spec, i)
        if t.source != 'generated':
            continue
        v = np.column_stack([t.boom, t.stick])
        dt = np.diff(t.times)
        steps = np.abs(np.diff(v, axis=0)).max(axis=1)
        if t.abrupt_stop:   # some move from a held command to zero within the abrupt ramp
            seen_abrupt = True
            assert np.any((dt <= ABRUPT_RAMP + 1e-9) & (steps > 0.0))
        if t.reversal:      # a command goes to its negative without passing zero
            seen_rev = True
            assert np.any(np.all(v[1:] * v[:-1] < 0.0, axis=1) | np.any(v[1:] * v[:-1] < 0.0,
                                                                       axis=1))
    assert seen_abrupt and seen_rev


def test_change_starts_are_where_the_command_starts_to_move():
    t = Trial(id='x', index=0, name='x', source='x', q4=0.5, q5=-2.0, payload=1.0,
              friction=None, slope=0.0, times=(0.0, 0.5, 1.0, 2.0, 2.5, 3.0, 3.1, 4.0),
              boom=(0.0, 0.0, 0.5, 0.5, 0.0, 0.0, -0.3, -0.3),
              stick=(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), duration=5.0, plant='nominal',
              sensor_profile='perfect', seed=1, limiter=False)
    np.testing.assert_allclose(t.change_starts(), [0.5, 2.0, 3.0])


def test_trial_ids():
    assert parse_trial_id('00042', 100) == 42 and parse_trial_id('7', 8) == 7
    with pytest.raises(ValueError, match='00000..00007'):
        parse_trial_id('8', 8)
    with pytest.raises(ValueError, match='not a trial id'):
        parse_trial_id('abc', 8)


def test_another_plant_keeps_the_scenarios_and_seeds():
    spec = load_campaign('standard')
    x0 = with_overrides(spec, plant='x0_low', limiter='off')
    for i in (0, 40, 300):
        a, b = make_trial(spec, 2 * i), make_trial(x0, i)   # the limiter-off trial of scenario i
        assert (a.times, a.boom, a.q4, a.payload, a.seed) == (b.times, b.boom, b.q4, b.payload,
                                                             b.seed)
        assert (a.plant, b.plant, b.limiter) == ('campaign_spread', 'x0_low', False)
    with pytest.raises(CampaignError, match='plants'):
        with_overrides(spec, plant='no_such_plant')
    with pytest.raises(CampaignError, match='--limiter'):
        with_overrides(spec, limiter='sometimes')


def test_every_start_stands_on_its_own_plant_draw():
    """A start pose the trial's truth plant cannot hold at rest (a slope steeper than the drawn
    friction holds; an overload at or near the static tipping load) is drawn again: before,
    34 of the standard campaign's first 600 trials were refused by the plant and 12 stress
    trials lifted an edge while the plant settled, before the profile started."""
    from tipover_monitor.campaign.generate import MIN_START_MARGIN, start_stands

    for name in ('standard', 'stress'):
        spec = load_campaign(name)
        trials = [make_trial(spec, i) for i in range(0, min(spec.n_trials, 400), 2)]
        redrawn = [t for t in trials if t.redraws]
        assert redrawn, f'{name}: no start was drawn again'
        for t in redrawn + trials[:10]:
            assert start_stands(t.plant, t.seed, t.payload, t.friction, t.slope, t.q4, t.q5), t.id
    assert 0.0 < MIN_START_MARGIN < 0.25


def test_a_start_that_cannot_stand_is_named_by_the_check():
    """The check itself: 9 t held far out tips the 215B statically; a steep slope on the seed's
    friction slides it; the seed's pick-and-place start stands."""
    from tipover_monitor.campaign.generate import start_stands

    assert start_stands('nominal', 1, 5000.0, None, 0.0, 0.9, -2.4)
    assert not start_stands('nominal', 1, 9000.0, None, 0.0, 0.31, -1.06)
    assert not start_stands('nominal', 1, 5000.0, None, 0.2, 0.9, -2.4)


def test_a_start_beyond_an_end_stop_is_drawn_again():
    """q4 0.97 rad puts the boom cylinder past its stroke (stop at ~0.94 rad): not a start
    (before, 14 stress trials started there and lifted an edge in the plant's first tenths of
    a second, before their profile); no stress start lies beyond either stop."""
    from tipover_monitor.campaign.generate import start_stands
    from tipover_monitor.model import load_machine
    from tipover_monitor.model.load_chart import inside_stroke

    assert start_stands('nominal', 1, 4000.0, None, 0.0, 0.93, -2.0)
    assert not start_stands('nominal', 1, 4000.0, None, 0.0, 0.97, -2.0)
    m = load_machine()
    spec = load_campaign('stress')
    for t in (make_trial(spec, i) for i in range(0, spec.n_trials, 3)):
        assert inside_stroke(m, 3, t.q4) and inside_stroke(m, 4, t.q5), t.id
