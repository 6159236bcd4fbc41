# SPDX-License-Identifier: Apache-2.0
"""Scenario files (``config/scenarios/*.yaml``): initial pose + valve-command profile.

Format::

    name: pick_and_place
    description: free text
    initial: {q4: 0.9, q5: -2.4}     # rad; the base settles statically on its springs
    payload: 5000.0                   # kg (optional, default: the machine file's)
    friction: nominal                 # friction set (optional)
    ramp: 0.3                         # s, joystick ramp at each segment start and end
    duration: 12.0                    # s
    segments:                         # valve commands, zero between segments
      - {t0: 0.5, t1: 5.0, boom: -0.6, stick: 0.9}

Every error names the file and the key.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from pathlib import Path
from typing import Any

import yaml

from .valve_profile import ValveProfile

SCENARIO_DIR = Path(__file__).resolve().parents[2] / 'config' / 'scenarios'


class ScenarioError(ValueError):
    """A scenario file is unreadable or invalid; the message names the file and the key."""


@dataclass(frozen=True)
class Scenario:
    name: str
    description: str
    q4: float
    q5: float
    payload: float | None
    friction: str | None
    duration: float
    profile: ValveProfile
    source: str


def scenario_dir() -> Path:
    """Directory of the built-in scenarios (repo config/, else the installed share/)."""
    if SCENARIO_DIR.is_dir():
        return SCENARIO_DIR
    try:
        from ament_index_python.packages import get_package_share_directory

        return Path(get_package_share_directory('tipover_monitor')) / 'config' / 'scenarios'
    except Exception as exc:  # noqa: BLE001
        raise ScenarioError(f'scenario directory not found: {exc}') from exc


def _num(doc: dict[str, Any], key: str, where: str, lo: float = -math.inf,
         hi: float = math.inf) -> float:
    if key not in doc:
        raise ScenarioError(f'{where}: missing key {key!r}')
    v = doc[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ScenarioError(f'{where}.{key}: {v!r} is not a finite number')
    if not lo <= v <= hi:
        raise ScenarioError(f'{where}.{key}: {v!r} outside [{lo}, {hi}]')
    return float(v)


def load_scenario(name_or_path: str | Path) -> Scenario:
    """Load a scenario by built-in name (``pick_and_place``) or by path."""
    p = Path(name_or_path)
    if not p.suffix:
        p = scenario_dir() / f'{name_or_path}.yaml'
    try:
        doc = yaml.safe_load(p.read_text(encoding='utf-8'))
    except OSError as exc:
        raise ScenarioError(f'{p}: cannot read: {exc.strerror or exc}') from exc
    except yaml.YAMLError as exc:
        raise ScenarioError(f'{p}: not valid YAML: {exc}') from exc
    f = str(p)
    if not isinstance(doc, dict):
        raise ScenarioError(f'{f}: expected a mapping at the top level')
    allowed = {'name', 'description', 'initial', 'payload', 'friction', 'ramp', 'duration',
               'segments'}
    unknown = sorted(set(doc) - allowed)
    if unknown:
        raise ScenarioError(f'{f}: {unknown[0]}: unknown key')
    init = doc.get('initial')
    if not isinstance(init, dict):
        raise ScenarioError(f'{f}: initial: expected a mapping {{q4, q5}}')
    q4 = _num(init, 'q4', f'{f}: initial', -1.0, 1.5)
    q5 = _num(init, 'q5', f'{f}: initial', -3.0, 0.0)
    payload = _num(doc, 'payload', f, 0.0, 1.0e5) if 'payload' in doc else None
    friction = doc.get('friction')
    if friction is not None and not isinstance(friction, str):
        raise ScenarioError(f'{f}: friction: expected a friction set name')
    ramp = _num(doc, 'ramp', f, 0.0, 5.0) if 'ramp' in doc else 0.3
    duration = _num(doc, 'duration', f, 0.1, 3600.0)
    segs = doc.get('segments')
    if not isinstance(segs, list) or not segs:
        raise ScenarioError(f'{f}: segments: expected a non-empty list')
    rows = []
    for i, s in enumerate(segs):
        w = f'{f}: segments[{i}]'
        if not isinstance(s, dict):
            raise ScenarioError(f'{w}: expected a mapping {{t0, t1, boom, stick}}')
        extra = sorted(set(s) - {'t0', 't1', 'boom', 'stick'})
        if extra:
            raise ScenarioError(f'{w}.{extra[0]}: unknown key')
        t0 = _num(s, 't0', w, 0.0, duration)
        t1 = _num(s, 't1', w, t0, duration)
        rows.append((t0, t1, _num(s, 'boom', w, -1.0, 1.0), _num(s, 'stick', w, -1.0, 1.0)))
    rows.sort()
    for (_, a1, _, _), (b0, _, _, _) in zip(rows, rows[1:], strict=False):
        if b0 < a1:
            raise ScenarioError(f'{f}: segments overlap at t = {b0} s')
    try:
        profile = ValveProfile.from_segments(rows, ramp=ramp)
    except ValueError as exc:
        raise ScenarioError(f'{f}: segments: {exc}') from exc
    return Scenario(name=str(doc.get('name', p.stem)), description=str(doc.get('description', '')),
                    q4=q4, q5=q5, payload=payload, friction=friction, duration=duration,
                    profile=profile, source=f)
