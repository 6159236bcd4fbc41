# SPDX-License-Identifier: Apache-2.0
"""Machine-file loading: the built-in 215B values, overrides, and bad files rejected by key."""

from pathlib import Path

import pytest
import yaml

from tipover_monitor.model import MachineFileError, load_machine, load_machine_params
from tipover_monitor.model.machine_file import builtin_machine_path


def test_builtin_values_match_the_seed() -> None:
    p = load_machine_params()
    k = p.kinematics
    assert (k.a3, k.a4, k.a5, k.bf, k.br, k.d3) == (1.5, 5.2, 1.8, 2.5, 2.5, 1.5)
    assert (p.base.mass, p.boom.mass, p.stick.mass) == (12000.0, 1830.0, 688.0)
    assert (p.base.inertia, p.boom.inertia, p.stick.inertia) == (90523.0, 15500.0, 610.0)
    assert p.base.com == (-2.0, -0.6, 0.0) and p.boom.com == (-2.9, 0.2, 0.0)
    assert p.stick.com == (-0.9, 0.1, 0.0)
    assert p.payload.mass == 5000.0
    assert (p.suspension.k_rear, p.suspension.c_front) == (3.5e6, 1.5e5)
    f = p.friction
    assert (f.sigma0, f.sigma1, f.sigma2, f.v_s, f.alpha) == (40.0, 4.9487, 0.0018, 12.5, 0.5)
    assert (f.mu_s, f.mu_c, f.set_name) == (0.05, 0.03, 'nominal')
    assert p.ground_model == 'virtual_work'


def test_overrides_without_editing_the_file() -> None:
    p = load_machine_params(payload=1234.0, friction='low', ground_model='eq17')
    assert p.payload.mass == 1234.0
    assert (p.friction.mu_s, p.friction.mu_c) == (0.02, 0.012)
    assert p.ground_model == 'eq17'
    high = load_machine_params(friction='high').friction
    assert (high.mu_s, high.mu_c) == (0.9, 0.5)
    # Fig. 12's "medium" mu_s = 0.005 < mu_c is a typo; the file uses the nominal 0.05
    med = load_machine_params(friction='medium').friction
    assert (med.mu_s, med.mu_c) == (0.05, 0.03)
    assert load_machine(payload=0.0).total_mass == pytest.approx(12000 + 1830 + 688)


def test_every_leaf_has_a_unit_and_a_source() -> None:
    doc = yaml.safe_load(builtin_machine_path().read_text())

    def leaves(node: object, key: str = '') -> list[tuple[str, dict]]:
        if isinstance(node, dict) and 'value' in node:
            return [(key, node)]
        if isinstance(node, dict):
            return [x for k, v in node.items() for x in leaves(v, f'{key}.{k}')]
        return []

    found = leaves(doc)
    assert len(found) > 60
    for key, leaf in found:
        assert 'unit' in leaf, key
        assert ('source' in leaf) != ('assumed' in leaf), key


def _write_modified(tmp_path: Path, edit) -> Path:
    doc = yaml.safe_load(builtin_machine_path().read_text())
    edit(doc)
    p = tmp_path / 'machine.yaml'
    p.write_text(yaml.safe_dump(doc))
    return p


def _set(path: str, value: object):
    def edit(doc: dict) -> None:
        node = doc
        keys = path.split('.')
        for k in keys[:-1]:
            node = node[k]
        node[keys[-1]] = value
    return edit


def _delete(path: str):
    def edit(doc: dict) -> None:
        node = doc
        keys = path.split('.')
        for k in keys[:-1]:
            node = node[k]
        del node[keys[-1]]
    return edit


BAD = [
    ('missing key', _delete('links.boom.mass'), 'links.boom.mass', 'missing'),
    ('unknown key', _set('suspension.k_middle', {'value': 1.0, 'unit': 'N/m', 'source': 'x'}),
     'suspension.k_middle', 'unknown'),
    ('non-numeric', _set('links.base.mass.value', 'heavy'), 'links.base.mass', 'not a number'),
    ('NaN', _set('kinematics.a4.value', float('nan')), 'kinematics.a4', 'finite'),
    ('negative mass', _set('links.stick.mass.value', -688.0), 'links.stick.mass',
     'physically'),
    ('zero inertia', _set('links.boom.inertia.value', 0.0), 'links.boom.inertia', 'physically'),
    ('wrong unit', _set('suspension.k_rear.unit', 'kN/m'), 'suspension.k_rear', 'unit'),
    ('no source', _set('gravity', {'value': 9.81, 'unit': 'm/s^2'}), 'gravity', 'source'),
    ('mu_c > mu_s', _set('friction.sets.low.mu_c.value', 0.5), 'friction.sets.low.mu_c',
     'exceeds'),
    ('rod >= bore', _set('hydraulics.stick.rod.value', 0.2), 'hydraulics.stick.rod', 'smaller'),
    ('wrong vector', _set('links.base.com.value', [1.0, 2.0]), 'links.base.com', 'list of 3'),
    ('unknown friction set', _set('friction.set', 'icy'), 'friction.set', 'not one of'),
]


@pytest.mark.parametrize(('case', 'edit', 'key', 'words'), BAD, ids=[b[0] for b in BAD])
def test_bad_machine_file_names_the_key(tmp_path: Path, case: str, edit, key: str,
                                        words: str) -> None:
    path = _write_modified(tmp_path, edit)
    with pytest.raises(MachineFileError) as err:
        load_machine_params(path)
    msg = str(err.value)
    assert str(path) in msg and key in msg and words in msg, msg


def test_unreadable_and_invalid_yaml(tmp_path: Path) -> None:
    with pytest.raises(MachineFileError, match='cannot read'):
        load_machine_params(tmp_path / 'nope.yaml')
    bad = tmp_path / 'bad.yaml'
    bad.write_text('kinematics: [unclosed\n')
    with pytest.raises(MachineFileError, match='not valid YAML'):
        load_machine_params(bad)


def test_bad_overrides() -> None:
    with pytest.raises(MachineFileError, match='payload'):
        load_machine_params(payload=-1.0)
    with pytest.raises(MachineFileError, match='ground_model'):
        load_machine_params(ground_model='ice')
    with pytest.raises(MachineFileError, match='friction.set'):
        load_machine_params(friction='icy')
