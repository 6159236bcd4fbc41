# SPDX-License-Identifier: Apache-2.0
"""Truth machines: each plant file changes exactly what it says; random draws follow their
distributions and are reproduced by the seed; invalid files and impossible machines are named
errors; the x0 files move the pick-and-place lift as the model says they do."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from tipover_monitor.model import load_machine
from tipover_monitor.model.equilibrium import rest_state
from tipover_monitor.model.machine import Machine
from tipover_monitor.model.scenario import load_scenario
from tipover_monitor.model.simulate import simulate
from tipover_monitor.plant import files as F
from tipover_monitor.plant.perturbation import (
    PATHS,
    Change,
    PlantSpec,
    apply_changes,
    draw,
    get,
    load_plant_spec,
    perturb,
)
from tipover_monitor.plant.truth_machine import machine_slope, on_slope, truth_machine

NOMINAL = load_machine(payload=5000.0).params


def flat(params) -> dict[str, float]:
    out = {}
    for p in PATHS:
        v = get(params, p)
        for i, e in enumerate(v if isinstance(v, tuple) else (v,)):
            out[f'{p}[{i}]'] = e
    return out


def changed(a, b) -> dict[str, tuple[float, float]]:
    fa, fb = flat(a), flat(b)
    return {k: (fa[k], fb[k]) for k in fa if fa[k] != fb[k]}



@pytest.mark.parametrize('name', [n for n in F.builtin_names(F.PLANTS)
                                  if n not in ('campaign_spread', 'slope_5deg')])
def test_each_plant_file_changes_exactly_what_it_says(name):
    spec = load_plant_spec(name)
    m = truth_machine(spec, payload=5000.0, friction='nominal')
    diff = changed(NOMINAL, m.params)
    expect = set()
    for c in spec.changes:
        old, new = get(NOMINAL, c.path), get(m.params, c.path)
        olds = old if isinstance(old, tuple) else (old,)
        news = new if isinstance(new, tuple) else (new,)
        vals = c.value if isinstance(c.value, tuple) else (c.value,) * len(olds)
        for i, (o, n, v) in enumerate(zip(olds, news, vals, strict=True)):
            want = {'set': v, 'scale': o * v, 'add': o + v}[c.op]
            assert n == pytest.approx(want), (c.path, i)
            if n != o:
                expect.add(f'{c.path}[{i}]')
    if spec.friction is not None:
        low = load_machine(payload=5000.0, friction=spec.friction).params.friction
        assert m.params.friction == low
        expect |= {'friction.mu_s[0]', 'friction.mu_c[0]'}
    assert set(diff) == expect, (name, diff)
    assert m.params.ground_model == (spec.ground_model or NOMINAL.ground_model)
    assert spec.description and (spec.changes or spec.friction or spec.ground_model
                                 or name == 'nominal')


def test_the_ground_model_plant_runs_eq17_under_the_same_machine():
    """``ground_eq17``: the only difference is the form of the ground forces, and it moves
    the pick-and-place lift (docs/model.md: 29.6 mm with eq. 17 against 30.5 mm)."""
    m = truth_machine(load_plant_spec('ground_eq17'), payload=5000.0)
    assert m.params.ground_model == 'eq17' and NOMINAL.ground_model == 'virtual_work'
    s = load_scenario('pick_and_place')
    lifts = {}
    for name, mach in (('eq17', m), ('virtual_work', Machine(NOMINAL))):
        r = simulate(mach, rest_state(mach, s.q4, s.q5), s.profile, 8.0, dt=2e-3)
        lifts[name] = float(r.edge_heights[:, 0].max()) - mach.params.kinematics.x0
    print({k: f'{1e3 * v:.1f} mm' for k, v in lifts.items()})
    assert lifts['eq17'] != pytest.approx(lifts['virtual_work'], abs=1e-4)
    assert lifts['eq17'] == pytest.approx(lifts['virtual_work'], rel=0.15)


def test_nominal_is_the_monitors_machine():
    m = truth_machine(load_plant_spec('nominal'), payload=5000.0)
    assert m.params == NOMINAL


def test_slope_file():
    spec = load_plant_spec('slope_5deg')
    assert spec.slope == pytest.approx(math.radians(5.0), abs=1e-4)
    m = truth_machine(spec, payload=5000.0)
    assert machine_slope(m) == spec.slope and m.params.friction.set_name == 'high'
    with pytest.raises(F.ConfigFileError, match='slope 0.5 rad'):
        on_slope(load_machine(), 0.5)                  # steeper than the model takes
    assert on_slope(load_machine(), 0.0).params == load_machine().params


def test_x0_moves_the_pick_and_place_lift():
    """x0 = 0.6 m and 1.5 m bracket the pick-and-place rear lift: ~24 mm and ~38 mm."""
    s = load_scenario('pick_and_place')
    lifts = {}
    for name in ('x0_low', 'x0_high'):
        m = truth_machine(load_plant_spec(name), payload=s.payload)
        r = simulate(m, rest_state(m, s.q4, s.q5), s.profile, s.duration)
        lifts[name] = float(np.max(r.edge_heights[:, 0])) - m.params.kinematics.x0
    assert lifts['x0_low'] == pytest.approx(0.024, abs=0.002), lifts
    assert lifts['x0_high'] == pytest.approx(0.038, abs=0.002), lifts


def test_random_draws_follow_their_distributions_and_the_seed():
    spec = load_plant_spec('campaign_spread')
    assert perturb(NOMINAL, spec, np.random.default_rng(4)) == \
        perturb(NOMINAL, spec, np.random.default_rng(4))
    assert perturb(NOMINAL, spec, np.random.default_rng(4)) != \
        perturb(NOMINAL, spec, np.random.default_rng(5))
    n = 2000
    rng = np.random.default_rng(0)
    draws = [{c.path: c.value for c in draw(spec, rng)} for _ in range(n)]
    k = np.log([d['suspension.k_rear'] for d in draws])
    assert abs(k.mean()) < 5 * 0.2 / math.sqrt(n)
    assert abs(k.std() / 0.2 - 1) < 5 / math.sqrt(2 * n)
    assert all(d['suspension.k_rear'] == d['suspension.k_front'] for d in draws)   # 'also'
    x0 = np.array([d['kinematics.x0'] for d in draws])
    assert x0.min() >= 0.6 and x0.max() <= 1.5 and abs(x0.mean() - 1.05) < 0.02
    com = np.array([d['payload.com'] for d in draws])
    assert np.allclose(com.std(axis=0), [0.2, 0.15, 0.0], atol=0.02)
    for seed in range(100):                               # every draw is a valid machine
        Machine(perturb(NOMINAL, spec, np.random.default_rng(seed)))


@pytest.mark.parametrize('change, words', [
    (Change('stick.mass', 'set', -5.0), 'stick.mass = -5 is not physically possible'),
    (Change('friction.mu_c', 'scale', 3.0), 'mu_c = 0.09 exceeds mu_s'),
    (Change('hydraulics.boom.rod', 'set', 0.2), 'rod 0.2 m must be smaller than the bore'),
    (Change('payload.com', 'add', (1.0, 2.0)), 'expected 3 numbers'),
    (Change('stick.mass', 'add', (1.0, 2.0)), 'takes a number, not a list'),
    (Change('stick.colour', 'set', 1.0), 'not a numeric machine parameter'),
    (Change('hydraulics.boom.count', 'set', 3.0), 'not a numeric machine parameter'),
    (Change('kinematics.x0', 'set', 0.0), 'must be > 0'),
])
def test_impossible_changes_are_named(change, words):
    with pytest.raises(F.ConfigFileError, match=words):
        apply_changes(NOMINAL, [change], 'test.yaml: changes')


def _write(tmp: Path, doc: dict) -> Path:
    p = tmp / 'plant.yaml'
    p.write_text(yaml.safe_dump(doc))
    return p


BASE = {'schema': 'tipover_monitor/plant/1', 'name': 'x', 'description': 'a test plant'}


@pytest.mark.parametrize('extra, words', [
    ({'changes': {'stick.mas': {'scale': 2.0}}}, r'changes.stick.mas: not a numeric'),
    ({'changes': {'stick.mass': {'scale': 2.0, 'add': 1.0}}}, 'exactly one of'),
    ({'changes': {'stick.mass': {'scale': 'big'}}}, r'stick.mass.scale: .* not a finite'),
    ({'changes': {'stick.mass': 2.0}}, 'expected a mapping'),
    ({'random': {'stick.mass': {'dist': 'cauchy', 'scale': 1}}}, r'random.stick.mass.dist'),
    ({'random': {'stick.mass': {'dist': 'lognormal'}}}, r'random.stick.mass.sigma: missing'),
    ({'random': {'stick.mass': {'dist': 'normal', 'std': -1.0}}}, 'must be >= 0'),
    ({'random': {'kinematics.x0': {'dist': 'uniform', 'lo': 2.0, 'hi': 1.0}}}, 'each >= lo'),
    ({'random': {'stick.mass': {'dist': 'normal', 'std': 1.0, 'also': ['payload.com']}}},
     'not the same shape'),
    ({'slope': {'value': 0.1, 'unit': 'deg', 'assumed': 'x'}}, "slope.unit: 'deg'"),
    ({'slope': {'value': 0.1, 'unit': 'rad'}}, 'needs a source'),
    ({'schema': 'other'}, 'schema'),
    ({'ground_model': 'eq18'}, r"ground_model: 'eq18': expected one of virtual_work"),
    ({'colour': 'red'}, 'colour: unknown key'),
])
def test_invalid_plant_files_are_named(tmp_path, extra, words):
    doc = copy.deepcopy(BASE)
    doc.update(extra)
    path = _write(tmp_path, doc)
    with pytest.raises(F.ConfigFileError, match=words) as e:
        load_plant_spec(path)
    assert str(path) in str(e.value)


def test_truth_machine_file_relative_to_the_plant_file(tmp_path):
    src = F.REPO_CONFIG / 'cat215b.yaml'
    doc = yaml.safe_load(src.read_text())
    doc['links']['stick']['mass']['value'] = 900.0
    (tmp_path / 'truth.yaml').write_text(yaml.safe_dump(doc))
    spec = load_plant_spec(_write(tmp_path, {**BASE, 'machine': 'truth.yaml'}))
    m = truth_machine(spec, payload=5000.0)
    assert m.params.stick.mass == 900.0
    assert set(changed(NOMINAL, m.params)) == {'stick.mass[0]'}
    with pytest.raises(F.ConfigFileError, match='one of them'):
        truth_machine(spec, machine_file=src, payload=5000.0)


def test_slope_given_twice_and_random_without_a_generator():
    with pytest.raises(F.ConfigFileError, match='slope'):
        truth_machine(PlantSpec(slope=0.1), slope=0.2)
    with pytest.raises(ValueError, match='generator'):
        truth_machine(load_plant_spec('campaign_spread'))
