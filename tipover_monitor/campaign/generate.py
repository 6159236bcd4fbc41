# SPDX-License-Identifier: Apache-2.0
"""The trials a campaign stands for, each one reproducible from the campaign file and its id.

Trial ``i`` draws from its own generator (``SeedSequence(campaign seed, spawn_key=(i // L,))``
with ``L`` the number of limiter settings: every drawn scenario and plant runs once per
limiter setting, so the limiter's cost and benefit are read off pairs). The scenario files
come first (each ``repeat`` times, with a new plant draw and sensor seed each), then the
generated scenarios.

A generated scenario (the operator's valve profile, :class:`ValveProfile` knots): segments
after a gap, each a ramp in, a hold at levels drawn from the ranges and a ramp out, the ramp
out 0.05 s when the segment is an *abrupt stop*; a *reversal* follows a segment at once by its
reverse (both commands negated within 0.1 s: the full-speed reversal of the stress cases).

A trial starts with the machine at rest: the start pose must stand on the trial's own truth
plant (its plant draw, payload, slope) with both edges loaded, a load-transfer margin of at
least ``MIN_START_MARGIN``, and the drawn ground friction holding it on the slope (on the
campaign's own plant draw also when ``--plant`` runs the scenarios on another plant, so that a
model-form study compares the same scenarios). Where the
first draw does not (a slope steeper than the drawn friction holds; an overload that tips the
machine statically, or one so near it that the edge lifts while the plant settles), the start
is drawn again from the trial's generator - the slope for a scenario file, the pose, payload
and slope for a generated one - up to ``MAX_REDRAWS`` times (``redraws`` counts them). A trial
whose first draw stands is unchanged by this rule (the profile is drawn before any redraw).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from tipover_monitor.campaign.spec import CampaignSpec, Range

ABRUPT_RAMP = 0.05    # s, an abrupt stop
REVERSAL_TIME = 0.1   # s, from a command to its reverse
START = 0.5           # s, before the first segment
MIN_START_MARGIN = 0.05   # load-transfer margin of the start pose at rest on the truth plant
MAX_REDRAWS = 50


@dataclass(frozen=True)
class Trial:
    """One trial: scenario x plant draw x sensor seed x limiter (plain data, picklable)."""

    id: str
    index: int
    name: str                    # scenario name (generated: gen-<scenario index>)
    source: str                  # 'generated' or the scenario file
    q4: float
    q5: float
    payload: float
    friction: str | None
    slope: float                 # rad, seed sense; 0 when the plant file sets its own
    times: tuple[float, ...]     # valve profile knots
    boom: tuple[float, ...]
    stick: tuple[float, ...]
    duration: float              # s, of the profile
    plant: str
    sensor_profile: str
    seed: int                    # the simulation's seed (plant draw, sensor noise)
    limiter: bool
    abrupt_stop: bool = False
    reversal: bool = False
    redraws: int = 0             # start draws refused before this one (module docstring)

    def scenario(self) -> object:
        """The :class:`~tipover_monitor.model.scenario.Scenario` the harness plays."""
        from tipover_monitor.model.scenario import Scenario
        from tipover_monitor.model.valve_profile import ValveProfile

        prof = ValveProfile(np.array(self.times), np.column_stack([self.boom, self.stick]))
        return Scenario(name=self.name, description=f'campaign trial {self.id}', q4=self.q4,
                        q5=self.q5, payload=self.payload, friction=self.friction,
                        duration=self.duration, profile=prof, source=self.source)

    def change_starts(self) -> np.ndarray:
        """Instants (s from the profile start) the operator's command starts to change: a
        knot after which the profile moves and before which it held (or the first)."""
        v = np.column_stack([self.boom, self.stick])
        moving = np.any(np.diff(v, axis=0) != 0.0, axis=1)      # segment i -> i+1 moves
        starts = [i for i in range(len(moving)) if moving[i] and (i == 0 or not moving[i - 1])]
        return np.array([self.times[i] for i in starts])


def trial_id(index: int) -> str:
    return f'{index:05d}'


def parse_trial_id(text: str, n: int) -> int:
    """The index of a trial id (``00042`` or ``42``); ValueError naming it if out of range."""
    try:
        i = int(text)
    except ValueError as exc:
        raise ValueError(f'--trial {text!r}: not a trial id (a number, e.g. 00042)') from exc
    if not 0 <= i < n:
        raise ValueError(f'--trial {text!r}: the campaign has trials 00000..{n - 1:05d}')
    return i


def _u(rng: np.random.Generator, r: Range) -> float:
    return float(r[0]) if r[0] == r[1] else float(rng.uniform(r[0], r[1]))


@lru_cache(maxsize=32)
def _plant_sets_slope(name: str) -> bool:
    from tipover_monitor.plant.perturbation import load_plant_spec

    return load_plant_spec(name).slope != 0.0


def start_stands(plant: str, seed: int, payload: float, friction: str | None, slope: float,
                 q4: float, q5: float) -> bool:
    """The start pose stands at rest on the trial's truth plant, built as the plant builds it
    (``plant.build``): both edges loaded with a margin of at least ``MIN_START_MARGIN``, the
    friction holding it on the slope."""
    from tipover_monitor.model.equilibrium import rest_state
    from tipover_monitor.model.ground import FN_F, FN_R, N_GA, ground_forces, load_margin
    from tipover_monitor.plant.build import plant_rng
    from tipover_monitor.plant.perturbation import load_plant_spec
    from tipover_monitor.plant.truth_machine import truth_machine

    m = truth_machine(load_plant_spec(plant), machine_file=None, payload=float(payload),
                      friction=friction or 'nominal', slope=slope, rng=plant_rng(seed))
    try:
        x = rest_state(m, q4, q5)
    except ValueError:
        return False
    fn = np.empty(N_GA)
    ground_forces(x[0:5], x[5:10], x[10], x[11], m.P, fn)
    return bool(load_margin(fn[FN_R], fn[FN_F]) >= MIN_START_MARGIN)


def _generated_profile(rng: np.random.Generator, spec: CampaignSpec
                       ) -> tuple[list[tuple[float, float, float]], bool, bool]:
    g = spec.generator
    knots: list[tuple[float, float, float]] = [(0.0, 0.0, 0.0)]
    t = START
    abrupt_any = reversal_any = False
    for _ in range(int(rng.integers(g.segments[0], g.segments[1] + 1))):
        t += _u(rng, g.gap)
        u = (round(_u(rng, g.boom), 3), round(_u(rng, g.stick), 3))
        d = _u(rng, g.duration)
        ramp = min(_u(rng, g.ramp), d / 3.0)
        abrupt = bool(rng.uniform() < g.abrupt_stop)
        reverse = bool(rng.uniform() < g.reversal)
        knots += [(t, 0.0, 0.0), (t + ramp, *u), (t + d - (ABRUPT_RAMP if abrupt else ramp), *u)]
        t += d
        if reverse:
            d2 = _u(rng, g.duration)
            t = knots[-1][0] + REVERSAL_TIME
            knots.append((t, -u[0], -u[1]))
            t += max(d2 - ramp, 2 * ramp)
            knots.append((t, -u[0], -u[1]))
            t += ABRUPT_RAMP if abrupt else ramp
        knots.append((t, 0.0, 0.0))
        abrupt_any |= abrupt
        reversal_any |= reverse
    out = [knots[0]]
    for k in knots[1:]:              # strictly increasing knots (drop ties of zero gaps)
        if k[0] > out[-1][0] + 1e-9:
            out.append(k)
        else:
            out[-1] = (out[-1][0], k[1], k[2]) if k[1:] != (0.0, 0.0) else out[-1]
    return out, abrupt_any, reversal_any


def make_trial(spec: CampaignSpec, index: int) -> Trial:
    """Trial ``index`` of the campaign (see the module docstring)."""
    from tipover_monitor.model.scenario import load_scenario

    if not 0 <= index < spec.n_trials:
        raise IndexError(f'trial {index} outside 0..{spec.n_trials - 1}')
    n_lim = len(spec.limiter)
    k, limiter = divmod(index, n_lim)
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(
        entropy=spec.seed, spawn_key=(k,))))
    g = spec.generator
    i_plant = int(rng.integers(len(spec.plants)))
    plant = spec.plants[i_plant]
    starts = spec.start_plants or spec.plants      # where the start must stand
    on = starts[min(i_plant, len(starts) - 1)]
    seed = int(rng.integers(0, 2 ** 31 - 1))
    slope = 0.0 if _plant_sets_slope(plant) else round(_u(rng, g.slope), 4)
    files = [s.file for s in spec.scenarios for _ in range(s.repeat)]
    common = dict(id=trial_id(index), index=index, plant=plant,
                  sensor_profile=spec.sensor_profile, seed=seed,
                  limiter=spec.limiter[limiter], slope=slope)
    if k < len(files):
        s = load_scenario(files[k])
        prof = s.profile
        pay = float(s.payload if s.payload is not None else 5000.0)
        redraws = 0
        while (slope != 0.0 and redraws < MAX_REDRAWS
               and not start_stands(on, seed, pay, s.friction, slope, s.q4, s.q5)):
            slope, redraws = round(_u(rng, g.slope), 4), redraws + 1
        common.update(slope=slope, redraws=redraws)
        return Trial(name=s.name, source=s.source, q4=s.q4, q5=s.q5, payload=pay,
                     friction=s.friction, times=tuple(map(float, prof.times)),
                     boom=tuple(map(float, prof.values[:, 0])),
                     stick=tuple(map(float, prof.values[:, 1])), duration=s.duration,
                     **common)  # type: ignore[arg-type]
    q4, q5 = round(_u(rng, g.q4), 4), round(_u(rng, g.q5), 4)
    payload = round(_u(rng, g.payload), 1)
    knots, abrupt, reversal = _generated_profile(rng, spec)
    redraws = 0
    while (redraws < MAX_REDRAWS
           and not start_stands(on, seed, payload, None, slope, q4, q5)):
        redraws += 1
        if not _plant_sets_slope(plant):
            slope = round(_u(rng, g.slope), 4)
        q4, q5 = round(_u(rng, g.q4), 4), round(_u(rng, g.q5), 4)
        payload = round(_u(rng, g.payload), 1)
    common.update(slope=slope, redraws=redraws)
    times, boom, stick = (tuple(float(k[j]) for k in knots) for j in range(3))
    return Trial(name=f'gen-{k - len(files):05d}', source='generated', q4=q4, q5=q5,
                 payload=payload, friction=None, times=times, boom=boom, stick=stick,
                 duration=round(times[-1] + g.tail, 3), abrupt_stop=abrupt,
                 reversal=reversal, **common)  # type: ignore[arg-type]


def trials_of(spec: CampaignSpec) -> list[Trial]:
    return [make_trial(spec, i) for i in range(spec.n_trials)]
