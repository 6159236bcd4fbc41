# SPDX-License-Identifier: Apache-2.0
"""How much of an operator's motion *any* limiter could let through on a scenario: references
for the "motion delivered" figure of the closed-loop runs (``RunResult.motion_delivered``:
``int |applied| dt / int |profile| dt``), measured on the truth plant with no monitor in the
loop.

Each is measured against a :class:`Criterion`: both edges lifted by at most 5 mm (issue 12's
target), or the limiter's own admissibility (the margin at or above ``safe_margin``
throughout, no unload).

* **Uniform share** ``s_uniform``: the largest factor ``s`` in [0, 1] such that the operator's
  profile scaled by ``s`` throughout (the same timing, every command times ``s``) passes. Its
  motion delivered is ``s`` exactly: what a limiter that holds the operator to a steady
  fraction of the command could deliver at most.
* **Oracle cut** ``s_cut``: the most a limiter that knows the future could deliver by letting
  the operator's command through untouched up to one moment and then closing a cap on it at
  one of the limiter's spool-closing rates (``LimitSearchConfig.brake_rates``; never more
  than the operator asks, as the limiter): every cut time on a grid (``cut_step``) and every
  rate simulated, the best that passes kept (passing need not be monotone in the cut time).
  Its motion delivered counts the braking tail.

(A slowed-down copy of the path is no static reference on this machine: at a tenth of the
command the boom does not move down at all, so the joint path is not the same.)

Both are references, not proofs: a limiter that changes the path (cuts one actuator more than
the other, or shapes the speed over time) reaches other poses and may deliver more.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
import math

import numpy as np

from tipover_monitor.model import load_machine
from tipover_monitor.model.equilibrium import rest_state
from tipover_monitor.model.machine import Machine
from tipover_monitor.model.scenario import Scenario, load_scenario
from tipover_monitor.model.simulate import SimulationResult, simulate
from tipover_monitor.model.valve_profile import ValveProfile


@dataclass(frozen=True)
class Criterion:
    """What a run must keep to pass: both edges lifted by at most ``lift_bound`` (m, above the
    undeformed spring line; issue 12's target), or, with ``min_margin`` set, the load-transfer
    margin at or above it throughout (the limiter's own admissibility, ``safe_margin``)."""

    lift_bound: float = 5e-3
    min_margin: float | None = None

    def excess(self, r: SimulationResult) -> float:
        """How far the run misses (<= 0: passes; inf after an overturn)."""
        if r.status == 'overturned':
            return math.inf
        if self.min_margin is not None:
            return self.min_margin - float(r.measure('margin').min())
        return max_lift(r) - self.lift_bound

    @property
    def label(self) -> str:
        if self.min_margin is not None:
            return f'margin >= {self.min_margin:g}'
        return f'lift <= {1e3 * self.lift_bound:g} mm'


@dataclass(frozen=True)
class DeliveryBound:
    scenario: str
    criterion: str
    s_uniform: float            # largest uniform share that passes
    s_cut: float                # the oracle cut's motion delivered
    cut_at_s: float             # its cut time (s from the profile start; NaN: no cut)
    cut_rate: float             # its braking rate (1/s; NaN: no cut)


@lru_cache(maxsize=8)
def _machine_and_rest(payload: float, friction: str, q4: float, q5: float) -> tuple[Machine,
                                                                                   np.ndarray]:
    """The scenario's machine and rest state, built once (the oracle cut runs ~400 times)."""
    m = load_machine(payload=payload, friction=friction)
    return m, rest_state(m, q4, q5)


def _run(scen: Scenario, profile: ValveProfile, t_end: float) -> SimulationResult:
    m, x0 = _machine_and_rest(scen.payload, scen.friction or 'nominal', scen.q4, scen.q5)
    return simulate(m, x0.copy(), profile, t_end)


def max_lift(r: SimulationResult) -> float:
    """Max lift of either edge (m, above the undeformed spring line); inf after an overturn."""
    if r.status == 'overturned':
        return math.inf
    return float(max(np.max(r.measure('lift_rear')), np.max(r.measure('lift_front'))))


def scaled(profile: ValveProfile, s: float) -> ValveProfile:
    return ValveProfile(profile.times, profile.values * s)


def _abs_integral(profile: ValveProfile, t_end: float) -> float:
    """``int_0^t_end |u_boom| + |u_stick| dt`` (the profile is linear between its points)."""
    ts = np.union1d(np.linspace(0.0, t_end, 2001), profile.times[profile.times < t_end])
    u = np.abs(np.array([profile.at(x) for x in ts])).sum(axis=1)
    return float(np.sum(0.5 * (u[1:] + u[:-1]) * np.diff(ts)))


def cut_profile(profile: ValveProfile, t_cut: float, rate: float) -> ValveProfile:
    """The operator's profile capped as a limiter caps it (never more than the operator
    asks, never reversed): no cap up to ``t_cut``, then a cap on each command closing from its
    value at ``t_cut`` towards 0 at ``rate`` (1/s). Exact: the breakpoints of the result are
    the profile's, the cut, each cap's closing time, and where a command crosses zero or its
    cap (between them every piece is linear)."""
    if not rate > 0.0:
        raise ValueError(f'cut_profile: rate must be > 0 (1/s), got {rate}')
    u0 = np.abs(profile.at(t_cut))
    pts = {float(x) for x in profile.times} | {t_cut} | {t_cut + float(c) / rate for c in u0}

    def cap(t: float, k: int) -> float:
        return max(float(u0[k]) - rate * (t - t_cut), 0.0)

    for k in (0, 1):             # zero crossings: then |u| is linear between the points
        ts = sorted(pts)
        for a, b in zip(ts, ts[1:], strict=False):
            ua, ub = profile.at(a)[k], profile.at(b)[k]
            if ua * ub < 0.0:
                pts.add(a + (b - a) * ua / (ua - ub))
    for k in (0, 1):             # then where a command crosses its cap
        ts = sorted(pts)
        for a, b in zip(ts, ts[1:], strict=False):
            if a >= t_cut:
                da = abs(profile.at(a)[k]) - cap(a, k)
                db = abs(profile.at(b)[k]) - cap(b, k)
                if da * db < 0.0:
                    pts.add(a + (b - a) * da / (da - db))
    ts_arr = np.array(sorted(pts))
    u = np.array([profile.at(t) for t in ts_arr])
    for i, t in enumerate(ts_arr):
        if t >= t_cut:
            c = np.array([cap(float(t), 0), cap(float(t), 1)])
            u[i] = np.sign(u[i]) * np.minimum(np.abs(u[i]), c)
    return ValveProfile(ts_arr, u)


def uniform_share(scen: Scenario, crit: Criterion, tol: float = 0.005) -> float:
    """The largest uniform share that passes (bisection: a steadier motion lifts less)."""
    if crit.excess(_run(scen, scen.profile, scen.duration)) <= 0.0:
        return 1.0
    lo, hi = 0.0, 1.0
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if crit.excess(_run(scen, scaled(scen.profile, mid), scen.duration)) <= 0.0:
            lo = mid
        else:
            hi = mid
    return lo


def oracle_cut(scen: Scenario, crit: Criterion, rates: tuple[float, ...],
               cut_step: float = 0.05) -> tuple[float, float, float]:
    """(motion delivered, cut time, rate) of the best cut that passes (module docstring); a
    profile that needs no cut gives (1, NaN, NaN), one that no cut saves (0, NaN, NaN)."""
    t_end = scen.duration
    if crit.excess(_run(scen, scen.profile, t_end)) <= 0.0:
        return 1.0, math.nan, math.nan
    total = _abs_integral(scen.profile, t_end)
    moving = scen.profile.times[np.any(scen.profile.values != 0.0, axis=1)]
    t_last = float(moving.max()) if moving.size else 0.0
    best = (0.0, math.nan, math.nan)
    for t_cut in np.arange(cut_step, t_last + 1e-9, cut_step):
        for rate in rates:
            prof = cut_profile(scen.profile, float(t_cut), rate)
            share = _abs_integral(prof, t_end) / total
            if share > best[0] and crit.excess(_run(scen, prof, t_end)) <= 0.0:
                best = (share, float(t_cut), rate)
    return best


def delivery_bound(scenario: str | Scenario, crit: Criterion | None = None,
                   rates: tuple[float, ...] | None = None,
                   payload: float | None = None) -> DeliveryBound:
    """Both references for one scenario (``rates``: the limiter's by default; ``payload``:
    the scenario's own by default, another to ask what a heavier load would allow)."""
    from dataclasses import replace

    from tipover_monitor.monitor.limit_search import LimitSearchConfig

    scen = load_scenario(scenario) if isinstance(scenario, str) else scenario
    if payload is not None:
        scen = replace(scen, payload=payload)
    crit = crit or Criterion()
    s_c, t_c, r_c = oracle_cut(scen, crit, rates or LimitSearchConfig().brake_rates)
    return DeliveryBound(scen.name, crit.label, uniform_share(scen, crit), s_c, t_c, r_c)


__all__ = ['Criterion', 'DeliveryBound', 'cut_profile', 'delivery_bound', 'max_lift',
           'oracle_cut', 'scaled', 'uniform_share']
