# SPDX-License-Identifier: Apache-2.0
"""Campaign files (``config/campaigns/*.yaml``): what to run, reproducibly.

Format (``schema: tipover_monitor/campaign/1``; ranges are ``[lo, hi]``, drawn uniformly)::

    name: quick
    description: free text
    seed: 1                          # the campaign's seed: every trial's draws follow from it
    trials: 16                       # generated scenarios
    sensor_profile: realistic        # config/sensors name or path
    plants: [campaign_spread]        # plant files (config/plants), one drawn per trial
    limiter: [false, true]           # every scenario runs once per setting (or one value)
    scenarios:                       # optional: scenario files, each run `repeat` times
      - {file: slow_safe, repeat: 2}
    generator:
      initial: {q4: [0.3, 0.9], q5: [-2.4, -1.8]}   # rad, start pose
      payload: [3000, 6500]          # kg
      slope: [-0.05, 0.05]           # rad (seed sense: + = rising towards the front)
      segments: [1, 2]               # number of command segments
      duration: [1.0, 3.0]           # s, each segment
      gap: [0.0, 1.0]                # s, before each segment
      boom: [-0.6, 0.6]              # valve command levels
      stick: [-0.2, 1.0]
      ramp: [0.2, 1.0]               # s, joystick ramp
      abrupt_stop: 0.2               # probability a segment stops in 0.05 s
      reversal: 0.2                  # probability a segment is followed at once by its reverse
      tail: 3.0                      # s after the last segment (the profile's end)

Every error names the file and the key.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from pathlib import Path
from typing import Any

SCHEMA = 'tipover_monitor/campaign/1'
Range = tuple[float, float]


class CampaignError(ValueError):
    """A campaign file is unreadable or invalid; the message names the file and the key."""


@dataclass(frozen=True)
class ScenarioFile:
    file: str
    repeat: int = 1


@dataclass(frozen=True)
class Generator:
    """Ranges of the generated scenarios (see the module docstring)."""

    q4: Range = (0.3, 0.9)
    q5: Range = (-2.4, -1.8)
    payload: Range = (3000.0, 6500.0)
    slope: Range = (0.0, 0.0)
    segments: tuple[int, int] = (1, 2)
    duration: Range = (1.0, 3.0)
    gap: Range = (0.0, 1.0)
    boom: Range = (-0.6, 0.6)
    stick: Range = (-0.2, 1.0)
    ramp: Range = (0.2, 1.0)
    abrupt_stop: float = 0.0
    reversal: float = 0.0
    tail: float = 3.0


@dataclass(frozen=True)
class CampaignSpec:
    name: str
    description: str
    seed: int
    trials: int
    sensor_profile: str
    plants: tuple[str, ...]
    limiter: tuple[bool, ...]
    scenarios: tuple[ScenarioFile, ...]
    generator: Generator
    source: str
    # the plants the start poses are checked on (generate.start_stands): the campaign's own,
    # kept when --plant runs its scenarios on another one (empty: ``plants``)
    start_plants: tuple[str, ...] = ()

    @property
    def n_scenarios(self) -> int:
        """Scenarios drawn (files x repeat + generated); each runs per limiter setting."""
        return self.trials + sum(s.repeat for s in self.scenarios)

    @property
    def n_trials(self) -> int:
        return self.n_scenarios * len(self.limiter)


# physical bounds of the generator's ranges (the scenario format's and the model's)
BOUNDS: dict[str, Range] = {
    'q4': (-1.0, 1.5), 'q5': (-3.0, 0.0), 'payload': (0.0, 2.0e4), 'slope': (-0.35, 0.35),
    'segments': (1, 20), 'duration': (0.05, 600.0), 'gap': (0.0, 600.0),
    'boom': (-1.0, 1.0), 'stick': (-1.0, 1.0), 'ramp': (0.0, 5.0),
    'abrupt_stop': (0.0, 1.0), 'reversal': (0.0, 1.0), 'tail': (0.0, 600.0)}


def _number(v: Any, where: str, lo: float, hi: float) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise CampaignError(f'{where}: {v!r} is not a finite number')
    if not lo <= v <= hi:
        raise CampaignError(f'{where}: {v!r} outside [{lo:g}, {hi:g}]')
    return float(v)


def _range(v: Any, where: str, key: str) -> Range:
    lo, hi = BOUNDS[key]
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        x = _number(v, where, lo, hi)
        return x, x
    if not isinstance(v, list) or len(v) != 2:
        raise CampaignError(f'{where}: expected [lo, hi] or a number, got {v!r}')
    a, b = (_number(x, where, lo, hi) for x in v)
    if a > b:
        raise CampaignError(f'{where}: lo {a:g} > hi {b:g}')
    return a, b


def _keys(doc: dict[str, Any], allowed: set[str], where: str) -> None:
    unknown = sorted(set(doc) - allowed)
    if unknown:
        raise CampaignError(f'{where}.{unknown[0]}: unknown key (known: '
                            f'{", ".join(sorted(allowed))})')


def _generator(doc: Any, f: str) -> Generator:
    w = f'{f}: generator'
    if doc is None:
        return Generator()
    if not isinstance(doc, dict):
        raise CampaignError(f'{w}: expected a mapping')
    _keys(doc, {'initial', 'payload', 'slope', 'segments', 'duration', 'gap', 'boom', 'stick',
                'ramp', 'abrupt_stop', 'reversal', 'tail'}, w)
    kw: dict[str, Any] = {}
    init = doc.get('initial', {})
    if not isinstance(init, dict):
        raise CampaignError(f'{w}.initial: expected a mapping {{q4, q5}}')
    _keys(init, {'q4', 'q5'}, f'{w}.initial')
    for k in ('q4', 'q5'):
        if k in init:
            kw[k] = _range(init[k], f'{w}.initial.{k}', k)
    for k in ('payload', 'slope', 'duration', 'gap', 'boom', 'stick', 'ramp'):
        if k in doc:
            kw[k] = _range(doc[k], f'{w}.{k}', k)
    if 'segments' in doc:
        a, b = _range(doc['segments'], f'{w}.segments', 'segments')
        if a != int(a) or b != int(b):
            raise CampaignError(f'{w}.segments: expected whole numbers, got {doc["segments"]!r}')
        kw['segments'] = (int(a), int(b))
    for k in ('abrupt_stop', 'reversal', 'tail'):
        if k in doc:
            kw[k] = _number(doc[k], f'{w}.{k}', *BOUNDS[k])
    return Generator(**kw)


def _names(v: Any, where: str) -> tuple[str, ...]:
    vs = [v] if isinstance(v, str) else v
    if not isinstance(vs, list) or not vs or not all(isinstance(x, str) and x for x in vs):
        raise CampaignError(f'{where}: expected a name or a non-empty list of names, got {v!r}')
    return tuple(vs)


def campaign_dir() -> Path:
    """Directory of the built-in campaigns (repo config/, else the installed share/)."""
    from tipover_monitor.plant.files import ConfigFileError, config_dir

    try:
        return config_dir('campaigns')
    except ConfigFileError as exc:
        raise CampaignError(str(exc)) from exc


def campaign_path(name_or_path: str | Path) -> Path:
    """A built-in campaign by name (``quick``) or a file by path."""
    p = Path(name_or_path)
    return campaign_dir() / f'{name_or_path}.yaml' if not p.suffix else p


def load_campaign(name_or_path: str | Path) -> CampaignSpec:
    """Read and check a campaign file; plant files, the sensor profile and scenario files
    named in it are loaded once here, so a wrong name fails before any trial runs."""
    from tipover_monitor.plant.files import ConfigFileError, read_yaml

    p = campaign_path(name_or_path)
    try:
        doc = read_yaml(p)
    except ConfigFileError as exc:
        raise CampaignError(str(exc)) from exc
    f = str(p)
    _keys(doc, {'schema', 'name', 'description', 'seed', 'trials', 'sensor_profile', 'plants',
                'limiter', 'scenarios', 'generator'}, f)
    if doc.get('schema', SCHEMA) != SCHEMA:
        raise CampaignError(f'{f}: schema: {doc["schema"]!r}, expected {SCHEMA!r}')
    seed = doc.get('seed', 1)
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2 ** 31:
        raise CampaignError(f'{f}: seed: expected an integer 0..2^31-1, got {seed!r}')
    trials = doc.get('trials', 0)
    if isinstance(trials, bool) or not isinstance(trials, int) or not 0 <= trials <= 10 ** 7:
        raise CampaignError(f'{f}: trials: expected an integer >= 0, got {trials!r}')
    lim = doc.get('limiter', [False])
    lims = [lim] if isinstance(lim, bool) else lim
    if not isinstance(lims, list) or not lims or not all(isinstance(x, bool) for x in lims):
        raise CampaignError(f'{f}: limiter: expected true, false or a list of them, got {lim!r}')
    scen = doc.get('scenarios', []) or []
    if not isinstance(scen, list):
        raise CampaignError(f'{f}: scenarios: expected a list of {{file, repeat}}')
    files = []
    for i, s in enumerate(scen):
        w = f'{f}: scenarios[{i}]'
        s = {'file': s} if isinstance(s, str) else s
        if not isinstance(s, dict) or not isinstance(s.get('file'), str):
            raise CampaignError(f'{w}: expected {{file: NAME_OR_PATH, repeat: N}}')
        _keys(s, {'file', 'repeat'}, w)
        rep = s.get('repeat', 1)
        if isinstance(rep, bool) or not isinstance(rep, int) or rep < 1:
            raise CampaignError(f'{w}.repeat: expected an integer >= 1, got {rep!r}')
        path = s['file']
        if Path(path).suffix and not Path(path).is_absolute():
            path = str((p.parent / path).resolve())   # relative to the campaign file
        files.append(ScenarioFile(path, rep))
    spec = CampaignSpec(
        name=str(doc.get('name', p.stem)), description=str(doc.get('description', '')),
        seed=seed, trials=trials,
        sensor_profile=_names(doc.get('sensor_profile', 'realistic'), f'{f}: sensor_profile')[0],
        plants=_names(doc.get('plants', ['nominal']), f'{f}: plants'), limiter=tuple(lims),
        scenarios=tuple(files), generator=_generator(doc.get('generator'), f), source=f)
    if spec.n_trials == 0:
        raise CampaignError(f'{f}: trials: no trials (trials 0 and no scenarios)')
    _check_names(spec, f)
    return spec


LIMITER_CHOICES = {'off': (False,), 'on': (True,), 'both': (False, True)}


def with_overrides(spec: CampaignSpec, *, plant: str = '', limiter: str = '') -> CampaignSpec:
    """The campaign with its plants replaced by one plant file and/or its limiter settings by
    ``off``/``on``/``both``. With one plant file in the campaign and one here, every trial keeps
    its scenario and seeds: the same scenarios on another plant (model-form studies; with
    ``limiter`` off, trial ``i`` is the campaign's scenario ``i``)."""
    from dataclasses import replace

    where = f'{spec.source} (command line)'
    if limiter:
        if limiter not in LIMITER_CHOICES:
            raise CampaignError(f'{where}: --limiter {limiter!r}: expected off, on or both')
        spec = replace(spec, limiter=LIMITER_CHOICES[limiter])
    if plant:
        spec = replace(spec, plants=(plant,), name=f'{spec.name}+{Path(plant).stem}',
                       start_plants=spec.start_plants or spec.plants)
        _check_names(spec, where)
    return spec


def _check_names(spec: CampaignSpec, f: str) -> None:
    from tipover_monitor.model.scenario import ScenarioError, load_scenario
    from tipover_monitor.plant.files import ConfigFileError
    from tipover_monitor.plant.perturbation import load_plant_spec
    from tipover_monitor.plant.profile import load_profile

    try:
        load_profile(spec.sensor_profile)
    except (ConfigFileError, ValueError) as exc:
        raise CampaignError(f'{f}: sensor_profile: {exc}') from exc
    for i, name in enumerate(spec.plants):
        try:
            load_plant_spec(name)
        except (ConfigFileError, ValueError) as exc:
            raise CampaignError(f'{f}: plants[{i}]: {exc}') from exc
    for i, s in enumerate(spec.scenarios):
        try:
            load_scenario(s.file)
        except ScenarioError as exc:
            raise CampaignError(f'{f}: scenarios[{i}].file: {exc}') from exc
