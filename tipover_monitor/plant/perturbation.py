# SPDX-License-Identifier: Apache-2.0
"""Truth machines (``config/plants/*.yaml``): how the plant differs from the monitor's machine.

The monitor knows one machine (``config/cat215b.yaml``); the plant may be another: a whole
truth machine file, and/or changes on top of it (stiffness, damping, friction, link and payload
masses and CoM offsets, hydraulics, the spring-top height x0 the seed does not give), and/or
random draws of them (the closed-loop campaigns sample plants). All are transformations of the
frozen :class:`~tipover_monitor.model.params.MachineParams` (``dataclasses.replace``), checked
against the parameters' physical ranges after every change.

File format (``schema: tipover_monitor/plant/1``)::

    name: stiff_springs
    description: what it changes and why that is plausible
    machine: other_machine.yaml        # optional: a truth machine file (relative to this file)
    friction: low                      # optional: a friction set of the machine file
    slope: {value: 0.0873, unit: rad, source|assumed: ...}      # optional, + = front uphill
    ground_model: eq17                 # optional: the ground forces' form (GROUND_MODELS)
    changes:                           # optional: dotted MachineParams path -> one operation
      suspension.k_rear: {scale: 1.5, why: ...}    # set: value | scale: factor | add: offset
    random:                            # optional: drawn per run by perturb()
      suspension.k_rear: {dist: lognormal, sigma: 0.2, why: ...}   # factor exp(N(0, sigma))
      payload.com: {dist: normal, std: [0.2, 0.1, 0.0]}            # offset N(0, std)
      kinematics.x0: {dist: uniform, lo: 0.6, hi: 1.5}             # value U(lo, hi)
      friction.mu_s: {dist: lognormal, sigma: 0.15, also: [friction.mu_c]}   # one draw for both

Paths name numeric leaves of ``MachineParams`` (``kinematics.x0``, ``stick.mass``,
``payload.com``, ``hydraulics.boom.bore``, ...); a vector leaf takes a scalar (every element)
or a list of its length. Errors name the file and the key.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, is_dataclass, replace
import math
from pathlib import Path
from typing import Any

import numpy as np

from tipover_monitor.model.params import Cylinder, MachineParams
from tipover_monitor.plant import files as F

SCHEMA = 'tipover_monitor/plant/1'
OPS = ('set', 'scale', 'add')
DISTS = {'lognormal': ('sigma',), 'normal': ('std',), 'uniform': ('lo', 'hi')}
Value = float | tuple[float, ...]


@dataclass(frozen=True)
class Change:
    """``op`` (set, scale, add) of ``value`` at the dotted MachineParams ``path``."""

    path: str
    op: str
    value: Value
    why: str = ''


@dataclass(frozen=True)
class Draw:
    """A distribution of the parameter at ``path``: lognormal (a factor), normal (an offset),
    uniform (a value)."""

    path: str
    dist: str
    a: Value                 # sigma | std | lo
    b: Value = 0.0           # - | - | hi
    why: str = ''
    also: tuple[str, ...] = ()   # further paths that take the same draw (e.g. both wheels)


@dataclass(frozen=True)
class PlantSpec:
    name: str = 'nominal'
    description: str = "the monitor's own machine"
    machine: Path | None = None
    friction: str | None = None
    slope: float = 0.0
    changes: tuple[Change, ...] = ()
    random: tuple[Draw, ...] = ()
    source: str = '<built-in>'
    ground_model: str | None = None      # the machine file's when None


def _leaf_field(path: str) -> tuple[Any, Any]:
    """(dataclass type holding the leaf, its field) of a dotted path; KeyError if none."""
    cls: Any = MachineParams
    parts = path.split('.')
    for i, part in enumerate(parts):
        f = {x.name: x for x in fields(cls)}.get(part)
        if f is None:
            raise KeyError(part)
        if i == len(parts) - 1:
            return cls, f
        sub = _SECTIONS.get((cls, part))
        if sub is None:
            raise KeyError(part)
        cls = sub
    raise KeyError(path)


_SECTIONS: dict[tuple[Any, str], Any] = {}


def _index_sections() -> None:
    from typing import get_type_hints

    def walk(cls: Any) -> None:
        for name, hint in get_type_hints(cls).items():
            if is_dataclass(hint):
                _SECTIONS[(cls, name)] = hint
                walk(hint)

    walk(MachineParams)


_index_sections()


def numeric_paths() -> list[str]:
    """Every path a change or a draw may name (floats and vectors of floats)."""
    out: list[str] = []

    def walk(cls: Any, prefix: str) -> None:
        for f in fields(cls):
            sub = _SECTIONS.get((cls, f.name))
            if sub is not None:
                walk(sub, f'{prefix}{f.name}.')
            elif f.metadata.get('unit') is not None and not (
                    cls is Cylinder and f.name in ('count', 'command_sign')):
                out.append(prefix + f.name)
            elif f.name == 'gravity':
                out.append(prefix + f.name)

    walk(MachineParams, '')
    return out


PATHS = frozenset(numeric_paths())


def _is_vector(path: str) -> bool:
    return 'len' in _leaf_field(path)[1].metadata


def get(params: MachineParams, path: str) -> Value:
    obj: Any = params
    for part in path.split('.'):
        obj = getattr(obj, part)
    return obj


def _set(obj: Any, parts: list[str], value: Value) -> Any:
    if len(parts) == 1:
        return replace(obj, **{parts[0]: value})
    return replace(obj, **{parts[0]: _set(getattr(obj, parts[0]), parts[1:], value)})


def _scalar(old: float, op: str, v: float) -> float:
    return v if op == 'set' else old * v if op == 'scale' else old + v


def _combine(old: Value, op: str, v: Value, where: str) -> Value:
    if isinstance(old, tuple):
        vec = v if isinstance(v, tuple) else (v,) * len(old)
        if len(vec) != len(old):
            raise F.ConfigFileError(f'{where}: expected {len(old)} numbers, got {len(vec)}')
        return tuple(_scalar(o, op, e) for o, e in zip(old, vec, strict=True))
    if isinstance(v, tuple):
        raise F.ConfigFileError(f'{where}: a scalar parameter takes a number, not a list')
    return _scalar(old, op, v)


def _check_range(params: MachineParams, path: str, where: str) -> None:
    _, f = _leaf_field(path)
    value = get(params, path)
    lo, hi, lo_open = f.metadata.get('lo'), f.metadata.get('hi'), f.metadata.get('lo_open')
    for v in value if isinstance(value, tuple) else (value,):
        if not math.isfinite(v):
            raise F.ConfigFileError(f'{where}: {path} = {v!r} is not finite')
        if lo is not None and (v < lo or (lo_open and v == lo)):
            raise F.ConfigFileError(f'{where}: {path} = {v:g} is not physically possible '
                                    f'(must be {">" if lo_open else ">="} {lo})')
        if hi is not None and v > hi:
            raise F.ConfigFileError(f'{where}: {path} = {v:g} is not physically possible '
                                    f'(must be <= {hi})')


def _check_machine(p: MachineParams, where: str) -> None:
    """The cross-field rules of a machine that a single change can break."""
    if p.friction.mu_c > p.friction.mu_s:
        raise F.ConfigFileError(f'{where}: friction.mu_c = {p.friction.mu_c:g} exceeds mu_s = '
                                f'{p.friction.mu_s:g} (no Stribeck curve)')
    for name in ('boom', 'stick'):
        c: Cylinder = getattr(p.hydraulics, name)
        if c.rod >= c.bore:
            raise F.ConfigFileError(f'{where}: hydraulics.{name}.rod {c.rod:g} m must be smaller '
                                    f'than the bore {c.bore:g} m')
        if c.closed_length <= c.stroke:
            raise F.ConfigFileError(f'{where}: hydraulics.{name}.closed_length '
                                    f'{c.closed_length:g} m cannot hold a {c.stroke:g} m stroke')


def apply_changes(params: MachineParams, changes: tuple[Change, ...] | list[Change],
                  where: str = 'changes') -> MachineParams:
    """``params`` with every change applied in order, each checked against its range."""
    for c in changes:
        if c.path not in PATHS:
            raise F.ConfigFileError(f'{where}.{c.path}: not a numeric machine parameter')
        if c.op not in OPS:
            raise F.ConfigFileError(f'{where}.{c.path}: unknown operation {c.op!r}')
        new = _combine(get(params, c.path), c.op, c.value, f'{where}.{c.path}')
        params = _set(params, c.path.split('.'), new)
        _check_range(params, c.path, f'{where}.{c.path}')
    _check_machine(params, where)
    return params


def draw(spec: PlantSpec, rng: np.random.Generator) -> tuple[Change, ...]:
    """One draw of the spec's random parameters, as changes (for the run's record)."""
    out = []
    for d in spec.random:
        def each(fn: Any, d: Draw = d) -> Value:
            if isinstance(d.a, tuple):
                b = d.b if isinstance(d.b, tuple) else (d.b,) * len(d.a)
                return tuple(float(fn(x, y)) for x, y in zip(d.a, b, strict=True))
            assert not isinstance(d.b, tuple)
            return float(fn(d.a, d.b))

        if d.dist == 'lognormal':
            op, v = 'scale', each(lambda s, _: math.exp(s * rng.normal()))
        elif d.dist == 'normal':
            op, v = 'add', each(lambda s, _: s * rng.normal())
        else:
            op, v = 'set', each(lambda lo, hi: rng.uniform(lo, hi))
        out += [Change(p, op, v, d.why) for p in (d.path, *d.also)]
    return tuple(out)


def perturb(params: MachineParams, spec: PlantSpec, rng: np.random.Generator
            ) -> MachineParams:
    """The spec's fixed changes, then one random draw of its distributions."""
    params = apply_changes(params, spec.changes, f'{spec.source}: changes')
    return apply_changes(params, draw(spec, rng), f'{spec.source}: random')


def _value(r: F.Reader, v: Any, key: str) -> Value:
    if isinstance(v, list):
        if not v:
            raise r.fail(key, 'empty list')
        return tuple(r.number(e, f'{key}[{i}]') for i, e in enumerate(v))
    return r.number(v, key)


def _why(r: F.Reader, node: dict[str, Any], key: str) -> str:
    return r.text(node['why'], f'{key}.why') if 'why' in node else ''


def load_plant_spec(name_or_path: str | Path) -> PlantSpec:
    """A plant file by built-in name (``nominal``, ``stiff_springs``, ...) or path."""
    path = F.resolve(F.PLANTS, str(name_or_path))
    r = F.Reader(path)
    doc = r.mapping(F.read_yaml(path), '', {'schema', 'name', 'description'},
                    {'machine', 'friction', 'slope', 'changes', 'random', 'ground_model'})
    if doc['schema'] != SCHEMA:
        raise r.fail('schema', f'{doc["schema"]!r}, expected {SCHEMA!r}')
    machine = None
    if doc.get('machine') is not None:
        machine = Path(r.text(doc['machine'], 'machine'))
        machine = machine if machine.is_absolute() else path.parent / machine
    friction = r.text(doc['friction'], 'friction') if doc.get('friction') is not None else None
    ground_model = None
    if doc.get('ground_model') is not None:
        from tipover_monitor.model.params import GROUND_MODELS

        ground_model = r.text(doc['ground_model'], 'ground_model')
        if ground_model not in GROUND_MODELS:
            raise r.fail('ground_model', f'{ground_model!r}: expected one of '
                         f'{", ".join(GROUND_MODELS)}')
    slope = 0.0
    if 'slope' in doc:
        node = r.mapping(doc['slope'], 'slope', {'value', 'unit'}, {'source', 'assumed'})
        if node['unit'] != 'rad':
            raise r.fail('slope.unit', f'{node["unit"]!r}, expected \'rad\'')
        if 'source' not in node and 'assumed' not in node:
            raise r.fail('slope', 'needs a source or an assumed note')
        slope = r.number(node['value'], 'slope.value')
    changes = []
    for p, node in (doc.get('changes') or {}).items():
        key = f'changes.{p}'
        if p not in PATHS:
            raise r.fail(key, 'not a numeric machine parameter (known: '
                         f'{", ".join(sorted(PATHS))})')
        node = r.mapping(node, key, set(), {*OPS, 'why'})
        ops = [o for o in OPS if o in node]
        if len(ops) != 1:
            raise r.fail(key, f'exactly one of {", ".join(OPS)}')
        changes.append(Change(p, ops[0], _value(r, node[ops[0]], f'{key}.{ops[0]}'),
                              _why(r, node, key)))
    draws = []
    for p, node in (doc.get('random') or {}).items():
        key = f'random.{p}'
        if p not in PATHS:
            raise r.fail(key, 'not a numeric machine parameter')
        dist = node.get('dist') if isinstance(node, dict) else None
        if dist not in DISTS:
            raise r.fail(f'{key}.dist', f'{dist!r}: expected one of {", ".join(DISTS)}')
        node = r.mapping(node, key, {'dist', *DISTS[dist]}, {'why', 'also'})
        also = node.get('also', [])
        if not isinstance(also, list) or not all(isinstance(q, str) for q in also):
            raise r.fail(f'{key}.also', 'expected a list of parameter paths')
        for q in also:
            if q not in PATHS or q == p:
                raise r.fail(f'{key}.also', f'{q!r}: not another numeric machine parameter')
            if _is_vector(q) != _is_vector(p):
                raise r.fail(f'{key}.also', f'{q!r}: not the same shape as {p}')
        a, *b = (_value(r, node[k], f'{key}.{k}') for k in DISTS[dist])
        lo = a if isinstance(a, tuple) else (a,)
        if dist != 'uniform' and any(v < 0 for v in lo):
            raise r.fail(f'{key}.{DISTS[dist][0]}', 'must be >= 0')
        if dist == 'uniform':
            hi = b[0] if isinstance(b[0], tuple) else (b[0],)
            if len(hi) != len(lo) or any(x > y for x, y in zip(lo, hi, strict=True)):
                raise r.fail(f'{key}.hi', 'needs as many values as lo, each >= lo')
        draws.append(Draw(p, dist, a, b[0] if b else 0.0, _why(r, node, key), tuple(also)))
    spec = PlantSpec(r.text(doc['name'], 'name'), r.text(doc['description'], 'description'),
                     machine, friction, slope, tuple(changes), tuple(draws), str(path),
                     ground_model)
    return spec
