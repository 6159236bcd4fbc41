# SPDX-License-Identifier: Apache-2.0
"""The limit search of a predictor cycle: the largest admissible command per actuator and
direction, the braking profile the limiter is to use, and whether the operator's own stop needs
shaping (a predictive safety filter with a braking backup manoeuvre; ``docs/limits.md``).

**Admissible.** A candidate command passes if, applied until the next cycle can act
(``hold`` = the cycle period + ``act_latency``) and then braked to rest with the braking
profile (``monitor/braking.py``), the rollout keeps the load-transfer margin at or above
``safe_margin`` with no edge unloading, until ``settle_time`` after the arm is at rest, for
every member of the ensemble (the model, and the model with the payload ``payload_spread``
heavier and lighter: plants the monitor cannot tell apart; see ``ensemble`` in
``predictor_cycle.py``). Holding the command for the whole
horizon is the warning's question, not this one.

**Braking.** The stop from the command now, braked at each rate of ``brake_rates`` (fastest
first) and at :data:`~tipover_monitor.monitor.braking.ABRUPT_RATE` (the operator letting go).
The limiter's own braking (its cuts; the backup manoeuvre of every candidate) is the least
harmful of them (the highest worst-case margin; an unloading counts below any margin, a later
one less): early in a motion a quick stop excites least, at speed a gentle one. If the
abrupt stop is not admissible the limiter shapes the operator's own stops (soft stop) at the
fastest admissible rate: the least travel after the operator has let go or reversed, the
operator keeps control. If no rate gives an admissible stop there is *no safe stop*: the
least harmful rate is used for both and the result is flagged.

**Which directions.** A moving actuator whose commanded direction brings the centre of mass
towards the tipping edge of the edge at risk (``monitor/directions.py``) is *worsening*,
and searched as below. The other direction of each actuator *restores* stability: it is never
cut below ``restore_floor``, so the operator can always move back (EN 13000's deadlock
release), and it is free where a full-speed move back (held, then braked) is admissible;
else capped at the largest of half speed, the move back in progress and the floor that is
admissible (the floor if none is).
(A fast move back is not harmless here: starting and stopping a full-speed stick-in or
boom-up of a heavy load can lift the rear edge itself.)

**Starts towards the edge.** Each worsening direction that is not being commanded (the arm
at rest, the actuator still, or moving back) is limited to the largest admissible start (full,
half, a quarter, a tenth of full command from the command in force; held, then braked; 0 if
none), so a limit does not spring open because the arm has stopped, and a reversal from a
move back towards the edge is never free.

**Soft start.** A restoring direction none of whose starts (held, then braked) is admissible
as a step is tried again with each start taken as a soft start (a rise at no more than
``braking.RISE_RATE``, the limiter's then); the largest admissible one is its limit and the
direction is marked for the soft start (``DirectionLimit.rise``): a step to the floor lifts
an overloaded machine's rear edge where the same start ramped does not. If none passes, the
floor with the soft start (the gentler of the two).

**Search.** Along the ray of the worsening components of the applied command (the restoring
ones held as they are), scaled from 0 to full stick: a grid in one compiled batch (every
ensemble member), then bisection between the largest admissible grid point and the next one.
Each rollout ends at its first unloading. With nothing admissible the worsening motions are
stopped (limit 0) with the least harmful braking profile (flagged not admissible).
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
from typing import Any

import numpy as np

from tipover_monitor.model import integrator as IN
from tipover_monitor.model.errors import ModelDivergence
from tipover_monitor.monitor import braking as BR
from tipover_monitor.monitor.codes import WHATIF_BRAKE, WHATIF_LIMIT, WHATIF_STOP
from tipover_monitor.monitor.directions import MOVING, restoring, worsening
from tipover_monitor.monitor.outcomes import WhatIfResult
from tipover_monitor.settings.schema import Settings, setting

GRID = (1.0, 0.75, 0.5, 0.25, 0.0)   # fractions of full stick along the ray
REST_FRACTIONS = (1.0, 0.5, 0.25, 0.1)   # starts from rest tried, of full stick


@dataclass(frozen=True)
class LimitSearchConfig(Settings):
    """The limit search (predictor side): admissibility, braking, ensemble."""

    enabled: bool = setting(True, unit='', description='Search the admissible limits (off: '
                            'no limit entries; the warning then leaves every direction free)')
    safe_margin: float = setting(0.05, unit='1', lo=0.0, hi=1.0,
                                 description='Admissible: the rollout keeps the margin at or '
                                 'above this, with no edge unloading')
    act_latency: float = setting(0.1, unit='s', lo=0.0, hi=1.0,
                                 description='From a cycle stamp until its limits act on the '
                                 'valves (compute, transport, the next operator command, the '
                                 'plant tick); hold = 1/rate + this',
                                 source='DDS on the shared 2-core machine: a cycle 15-70 ms wall, '
                                 '<= 20 ms to the next 50 Hz command, <= 10 ms plant tick')
    brake_rates: tuple[float, ...] = setting(
        (4.0, 2.0, 1.0, 0.5, 0.25), unit='1/s', lo=0.1, hi=50.0, min_len=1, max_len=6,
        description='Spool-closing rates of the braking profile tried each cycle, fastest '
        'first: the limiter brakes at the least harmful, shapes the operator\'s stops at the '
        'fastest admissible',
        source='closed loop: with 0.25/s in the family pick-and-place keeps 54 % instead of '
        '36 % and rocks less than unlimited')
    max_rollout: float = setting(5.0, unit='s', lo=0.5, hi=10.0,
                                 description='Longest rollout of the search (a slow stop from '
                                 'full command plus settle_time)')
    settle_time: float = setting(1.0, unit='s', lo=0.1, hi=5.0,
                                 description='Rollouts go on this long after the arm is at '
                                 'rest (the base settles: ~3.5 Hz, damping ~0.47)')
    refine_steps: int = setting(2, unit='1', lo=0, hi=8,
                                description='Bisection steps after the grid')
    restore_floor: float = setting(0.25, unit='1', lo=0.05, hi=1.0,
                                   description='A direction that restores stability is never '
                                   'limited below this |command| (the operator can always '
                                   'move back); above it only where a safe stop remains')
    payload_spread: float = setting(0.15, unit='1', lo=0.0, hi=1.0,
                                    description='Ensemble: the model also with a payload this '
                                    'fraction heavier than the heavier and lighter than the '
                                    'lighter of the model\'s and the estimate (0 and '
                                    'payload_spread_min 0: the model alone)',
                                    source='the payload estimate runs 10-15 % low until valid '
                                    '(harness: 4300-4600 for 5000 kg, 5300-5600 for 6500 kg)')
    payload_spread_min: float = setting(250.0, unit='kg', lo=0.0, hi=5000.0,
                                        description='Ensemble: at least this many kg beyond')
    payload_step: float = setting(250.0, unit='kg', lo=10.0, hi=5000.0,
                                  description='Ensemble payloads are rounded outwards to this '
                                  'grid (models are built once per grid value)')

    def check(self) -> None:
        if list(self.brake_rates) != sorted(self.brake_rates, reverse=True):
            raise ValueError('brake_rates must be listed fastest first')


@dataclass
class Candidate:
    """One tested command (worst case over the ensemble)."""

    command: np.ndarray        # (2,) the candidate held until ``hold``
    rate: float
    min_margin: float
    t_unload: float            # NaN if none
    overturn: bool
    admissible: bool

    @property
    def score(self) -> float:
        """Higher is less harmful: the margin if nothing unloads, else below 0 by how soon."""
        if math.isfinite(self.t_unload):
            return -2.0 + 1.0 / (1.0 + math.exp(-self.t_unload)) - (1.0 if self.overturn else 0)
        return self.min_margin


@dataclass
class DirectionLimit:
    actuator: int
    direction: int             # +1 / -1
    command: float             # the largest admissible command (signed); +-1 = free
    candidate: Candidate | None   # the rollout behind it (None: free without a test)
    rise: float = math.inf     # the soft start of a rise in this direction (1/s; inf: none)


@dataclass
class SearchResult:
    brake_rate: float                   # the limiter's braking (cuts, the backup manoeuvre)
    abrupt_stop: Candidate | None       # the operator's unshaped stop
    brake_stop: Candidate | None        # the stop now at brake_rate
    limits: list[DirectionLimit] = field(default_factory=list)
    n_rollouts: int = 0
    soft_rate: float = math.nan         # the operator's shaped stop (fastest admissible)

    @property
    def soft_stop(self) -> bool:
        return self.abrupt_stop is not None and not self.abrupt_stop.admissible

    @property
    def no_safe_stop(self) -> bool:
        return self.brake_stop is not None and not self.brake_stop.admissible


class _Batch:
    """Candidate tables for every ensemble member, rolled out in one compiled call each: the
    worse side first, then each other member only for the candidates every member before it
    admitted (a candidate that fails on one member is not admissible whatever the others say;
    its figures are then those of the members it was rolled out on)."""

    def __init__(self, models: list[Any], x0: np.ndarray, cfg: LimitSearchConfig) -> None:
        self.models, self.x0, self.cfg = models, x0, cfg
        self.dt = models[0].dt
        self.count = 0

    def run(self, u_now: np.ndarray, cands: list[np.ndarray], hold: float,
            rates: list[float], rises: list[float] | None = None) -> list[Candidate]:
        """``rises``: per candidate its soft start (1/s; ``inf``, the default: rises at once)."""
        n = len(cands)
        uts = np.empty((n, BR.N_PTS))
        uvs = np.empty((n, BR.N_PTS, 2))
        t_rest = np.empty(n)
        BR.candidate_tables(u_now, np.array(cands, dtype=float).reshape(n, 2), hold,
                            np.array(rates, dtype=float),
                            np.full(n, math.inf) if rises is None else np.array(rises, float),
                            uts, uvs, t_rest)
        t_end = np.minimum(self.cfg.max_rollout, t_rest + self.cfg.settle_time)
        steps = np.ceil(t_end / self.dt).astype(np.int64)
        n_m = len(self.models)
        summaries = np.empty((n_m, n, IN.N_SUMMARY))
        todo = np.arange(n)
        for m in range(n_m - 1, -1, -1):     # the worse side (last) first, the model last
            sub = np.empty((todo.size, IN.N_SUMMARY))
            if todo.size:
                BR.rollout_tables(self.x0, uts[todo], uvs[todo], self.dt, steps[todo],
                                  self.models[m].machine.P, sub, True)
            if m < n_m - 1:      # failed on a worse member already: not rolled out again
                summaries[m] = summaries[m + 1]
            summaries[m, todo] = sub
            self.count += int(todo.size)
            if np.any(sub[:, IN.S_STATUS] == IN.STATUS_DIVERGED):
                raise ModelDivergence(float(sub[0, IN.S_T_END]), 'limit search rollout diverged')
            todo = todo[self._passes(sub)]
        admitted = np.zeros(n, bool)        # by every member (what is left to do after all)
        admitted[todo] = True
        tu = summaries[:, :, IN.S_T_UNLOAD]          # worst case over the members
        fin = np.isfinite(tu)
        t_unload = np.where(fin, tu, math.inf).min(axis=0)      # inf: none (NaN below)
        mm = summaries[:, :, IN.S_MIN_MARGIN].min(axis=0)
        over = (summaries[:, :, IN.S_STATUS] == IN.STATUS_OVERTURNED).any(axis=0)
        return [Candidate(np.array(cands[i], dtype=float), rates[i], float(mm[i]),
                          float(t_unload[i]) if math.isfinite(t_unload[i]) else math.nan,
                          bool(over[i]), bool(admitted[i]))
                for i in range(n)]

    def first(self, u_now: np.ndarray, cands: list[np.ndarray], hold: float,
              rates: list[float], rises: list[float] | None = None) -> list[Candidate]:
        """The candidates (listed largest first) rolled out one at a time up to and including
        the first admissible one: the largest admissible, as if all were rolled out (the ones
        after it, admissible or not, change nothing), without the long rollouts of the smaller
        candidates that would pass too. Returns those rolled out."""
        out: list[Candidate] = []
        for c, r, q in zip(cands, rates, rises or [math.inf] * len(cands), strict=True):
            out += self.run(u_now, [c], hold, [r], [q])
            if out[-1].admissible:
                break
        return out

    def _passes(self, sub: np.ndarray) -> np.ndarray:
        """Which members' summaries (rows of ``sub``) admit their candidates (no unload or
        overturn, the margin)."""
        return (~np.isfinite(sub[:, IN.S_T_UNLOAD]) & (sub[:, IN.S_STATUS] !=
                IN.STATUS_OVERTURNED) & (sub[:, IN.S_MIN_MARGIN] >= self.cfg.safe_margin))


def search(models: list[Any], x0: np.ndarray, u_now: np.ndarray, rear_at_risk: bool,
           hold: float, cfg: LimitSearchConfig) -> SearchResult:
    """The limits for the applied command ``u_now`` from state ``x0`` (see the module);
    ``models[0]`` is the monitor's model, the others the ensemble. Raises ModelDivergence."""
    batch = _Batch(models, np.ascontiguousarray(x0, dtype=float), cfg)
    u_now = np.asarray(u_now, float)
    rates = list(cfg.brake_rates)
    P = models[0].machine.P
    back = restoring(x0, P, rear_at_risk)
    if not np.any(np.abs(u_now) > MOVING):
        return _from_rest(batch, u_now, back, hold, rates[len(rates) // 2], cfg)
    # 1. stops from now: the operator's abrupt one and the limiter's at each rate
    zero = np.zeros(2)
    stops = batch.run(u_now, [zero] * (len(rates) + 1), 0.0, [BR.ABRUPT_RATE] + rates)
    abrupt, braked = stops[0], stops[1:]
    brake = max(braked, key=lambda c: c.score)     # first (fastest) of equals
    ok = [c for c in braked if c.admissible]
    res = SearchResult(brake.rate, abrupt, brake, soft_rate=ok[0].rate if ok else brake.rate)
    # 2. the worsening directions, searched along the ray of their commands
    worse = worsening(x0, u_now, P, rear_at_risk)
    limited = u_now.copy()                 # the command with the worsening parts at their limit
    if any(worse):
        w = np.array(worse)
        k_full = 1.0 / float(np.abs(u_now[w]).max())

        def cand(k: float) -> np.ndarray:
            c = u_now.copy()
            c[w] = np.clip(u_now[w] * k, -1.0, 1.0)
            return c

        ks = sorted({k_full * f for f in GRID} | {1.0}, reverse=True)
        grid = batch.first(u_now, [cand(k) for k in ks], hold, [brake.rate] * len(ks))
        if grid[-1].admissible:
            i = len(grid) - 1
            best, k_best = grid[i], ks[i]
            if i > 0:                       # bisection towards the inadmissible neighbour
                lo, hi = ks[i], ks[i - 1]
                for _ in range(cfg.refine_steps):
                    mid = 0.5 * (lo + hi)
                    c = batch.run(u_now, [cand(mid)], hold, [brake.rate])[0]
                    if c.admissible:
                        lo, best = mid, c
                    else:
                        hi = mid
                k_best = lo
        else:                               # nothing admissible: stop the worsening motions
            best, k_best = grid[-1], 0.0
        limited = cand(k_best)
        for a in (0, 1):
            if worse[a]:
                lim = 1.0 if k_best >= k_full - 1e-9 else min(1.0, abs(u_now[a]) * k_best)
                d = 1 if u_now[a] > 0 else -1
                res.limits.append(DirectionLimit(a, d, d * lim, best))
    _worsening_starts(batch, res, u_now, limited, [not w for w in worse], back, hold,
                      brake.rate)
    _restoring_limits(batch, res, u_now, limited, back, hold, brake.rate, cfg)
    res.n_rollouts = batch.count
    return res


def _worsening_starts(batch: _Batch, res: SearchResult, u_now: np.ndarray, base: np.ndarray,
                      which: list[bool], back: tuple[int, int], hold: float,
                      rate: float) -> None:
    """The worsening direction of each actuator in ``which`` (at rest, or moving back) is
    limited to the largest admissible start (REST_FRACTIONS of full command; from ``base``,
    the command in force, held, then braked at ``rate``), 0 if none: a reversal or a start
    towards the edge is never free because the arm was moving the other way."""
    for a in (0, 1):
        if not which[a]:
            continue
        cands = []
        for f in REST_FRACTIONS:
            c = base.copy()
            c[a] = -back[a] * f
            cands.append(c)
        tested = batch.first(u_now, cands, hold, [rate] * len(cands))
        f = REST_FRACTIONS[len(tested) - 1] if tested[-1].admissible else 0.0
        res.limits.append(DirectionLimit(a, -back[a], -back[a] * f, tested[-1]))


def _from_rest(batch: _Batch, u_now: np.ndarray, back: tuple[int, int], hold: float,
               rate: float, cfg: LimitSearchConfig) -> SearchResult:
    """At rest: each actuator started alone in its worsening direction at REST_FRACTIONS of
    full command (held, then braked at the middle rate of the family), the largest
    admissible one its limit (0 if none); the restoring directions as when moving."""
    res = SearchResult(rate, None, None)
    _worsening_starts(batch, res, u_now, np.zeros(2), [True, True], back, hold, rate)
    _restoring_limits(batch, res, u_now, u_now, back, hold, rate, cfg)
    res.n_rollouts = batch.count
    return res


def _restoring_limits(batch: _Batch, res: SearchResult, u_now: np.ndarray,
                      limited: np.ndarray, back: tuple[int, int], hold: float, rate: float,
                      cfg: LimitSearchConfig) -> None:
    """The restoring directions: never below restore_floor (the operator can always move
    back), free where a full-speed move back still has a safe stop."""
    for a in (0, 1):
        now = abs(u_now[a]) if u_now[a] * back[a] > 0.0 else 0.0
        floor = cfg.restore_floor       # never below it, the fallback included
        fracs = sorted({f for f in (1.0, 0.5, now) if f > floor} | {floor}, reverse=True)
        cands = []
        for f in fracs:
            c = limited.copy()
            c[a] = back[a] * f
            cands.append(c)
        tested = batch.first(u_now, cands, hold, [rate] * len(cands))
        rise = math.inf
        if not tested[-1].admissible:       # no step start: the same starts, soft
            soft = batch.first(u_now, cands, hold, [rate] * len(cands),
                               [BR.RISE_RATE] * len(cands))
            tested, rise = soft, BR.RISE_RATE
        # the first admissible, else the floor (the last) all the same
        f = fracs[len(tested) - 1]
        res.limits.append(DirectionLimit(a, back[a], back[a] * f, tested[-1], rise))


def search_entries(res: SearchResult, u: np.ndarray) -> list[WhatIfResult]:
    """The limit search as WhatIf entries (STOP, BRAKE, one LIMIT per searched direction)."""
    out = []
    if res.abrupt_stop is not None:     # brake_rate: how the limiter is to shape it
        a = res.abrupt_stop
        out.append(WhatIfResult(0, 0, 0.0, a.min_margin, a.t_unload, WHATIF_STOP, 0.0,
                                a.rate if a.admissible else res.soft_rate, a.admissible))
    if res.brake_stop is not None:
        b = res.brake_stop
        out.append(WhatIfResult(0, 0, 0.0, b.min_margin, b.t_unload, WHATIF_BRAKE, 0.0, b.rate,
                                b.admissible))
    for d in res.limits:
        c = d.candidate
        held = float(u[d.actuator])
        out.append(WhatIfResult(
            d.actuator, d.direction, d.command / held if abs(held) > MOVING else math.nan,
            c.min_margin if c else math.nan, c.t_unload if c else math.nan, WHATIF_LIMIT,
            d.command, res.brake_rate, c.admissible if c else True,
            d.rise if math.isfinite(d.rise) else 0.0))
    return out
