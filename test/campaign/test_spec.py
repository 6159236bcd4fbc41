# SPDX-License-Identifier: Apache-2.0
"""Campaign files: the shipped ones load; bad ones fail naming the file and the key."""

from __future__ import annotations

from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st
import pytest
import yaml

from tipover_monitor.campaign.generate import make_trial
from tipover_monitor.campaign.spec import BOUNDS, CampaignError, campaign_dir, load_campaign

SHIPPED = sorted(p.stem for p in campaign_dir().glob('*.yaml'))


def _write(tmp: Path, doc: dict) -> Path:
    p = tmp / 'c.yaml'
    p.write_text(yaml.safe_dump(doc), encoding='utf-8')
    return p


def test_the_shipped_campaigns_load():
    assert {'quick', 'standard', 'stress'} <= set(SHIPPED)
    sizes = {n: load_campaign(n).n_trials for n in SHIPPED}
    assert sizes['quick'] <= 20
    assert 900 <= sizes['standard'] <= 1100


@pytest.mark.parametrize('doc, key', [
    ({'trials': 2, 'colour': 1}, 'colour'),
    ({'trials': 2, 'generator': {'boom': [0.5, 0.1]}}, 'generator.boom'),
    ({'trials': 2, 'generator': {'payload': [-5, 100]}}, 'generator.payload'),
    ({'trials': 2, 'generator': {'initial': {'q6': 1}}}, 'generator.initial.q6'),
    ({'trials': 2, 'generator': {'segments': [1.5, 2]}}, 'generator.segments'),
    ({'trials': 2, 'generator': {'reversal': 'often'}}, 'generator.reversal'),
    ({'trials': 'many'}, 'trials'),
    ({'trials': 0}, 'trials'),
    ({'trials': 2, 'limiter': 'yes'}, 'limiter'),
    ({'trials': 2, 'plants': ['no_such_plant']}, 'plants[0]'),
    ({'trials': 2, 'sensor_profile': 'no_such_profile'}, 'sensor_profile'),
    ({'trials': 0, 'scenarios': [{'file': 'no_such_scenario'}]}, 'scenarios[0].file'),
    ({'trials': 0, 'scenarios': [{'file': 'slow_safe', 'repeat': 0}]}, 'scenarios[0].repeat'),
    ({'trials': 2, 'schema': 'other/1'}, 'schema'),
])
def test_errors_name_the_file_and_the_key(tmp_path, doc, key):
    p = _write(tmp_path, doc)
    with pytest.raises(CampaignError) as e:
        load_campaign(p)
    msg = str(e.value)
    assert str(p) in msg and key in msg, msg


def test_unreadable_and_not_a_mapping(tmp_path):
    with pytest.raises(CampaignError, match='cannot read'):
        load_campaign(tmp_path / 'missing.yaml')
    p = tmp_path / 'list.yaml'
    p.write_text('- 1\n', encoding='utf-8')
    with pytest.raises(CampaignError, match='mapping'):
        load_campaign(p)


ranges = st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)).map(sorted)


@settings(max_examples=40, deadline=None)
@given(boom=ranges, stick=ranges, q4=st.tuples(st.floats(0.2, 0.9), st.floats(0.0, 0.5)),
       payload=st.tuples(st.floats(0.0, 8000.0), st.floats(0.0, 4000.0)),
       seed=st.integers(0, 2 ** 31 - 1), abrupt=st.floats(0.0, 1.0),
       reversal=st.floats(0.0, 1.0))
def test_generated_trials_stay_inside_their_ranges(tmp_path_factory, boom, stick, q4, payload,
                                                   seed, abrupt, reversal):
    doc = {'trials': 3, 'seed': seed, 'limiter': [False, True], 'generator': {
        'boom': list(boom), 'stick': list(stick), 'initial': {'q4': [q4[0], q4[0] + q4[1]]},
        'payload': [payload[0], payload[0] + payload[1]], 'abrupt_stop': abrupt,
        'reversal': reversal, 'segments': [1, 3]}}
    spec = load_campaign(_write(tmp_path_factory.mktemp('c'), doc))
    for i in range(spec.n_trials):
        t = make_trial(spec, i)
        assert q4[0] - 1e-4 <= t.q4 <= q4[0] + q4[1] + 1e-4
        assert payload[0] - 0.1 <= t.payload <= payload[0] + payload[1] + 0.1
        lo_b, hi_b = min(boom[0], -boom[1]), max(boom[1], -boom[0])   # reversals negate
        lo_s, hi_s = min(stick[0], -stick[1]), max(stick[1], -stick[0])
        assert all(lo_b - 1e-3 <= b <= hi_b + 1e-3 or b == 0.0 for b in t.boom)
        assert all(lo_s - 1e-3 <= s <= hi_s + 1e-3 or s == 0.0 for s in t.stick)
        t.scenario()   # a valid valve profile (strictly increasing knots, |u| <= 1)
        assert t.limiter == bool(i % 2)


@given(v=st.floats(allow_nan=False, allow_infinity=False))
@settings(max_examples=30, deadline=None)
def test_any_out_of_bounds_value_is_refused_by_key(tmp_path_factory, v):
    lo, hi = BOUNDS['ramp']
    doc = {'trials': 1, 'generator': {'ramp': v}}
    p = _write(tmp_path_factory.mktemp('c'), doc)
    if lo <= v <= hi:
        assert load_campaign(p).generator.ramp == (v, v)
    else:
        with pytest.raises(CampaignError, match='generator.ramp'):
            load_campaign(p)
