# SPDX-License-Identifier: Apache-2.0
"""The braking profile: how the limiter takes a command away, and what every rollout of the
limit search assumes it does. One definition for both, so the predicted future is the one the
limiter produces.

**Profile.** A bounded spool-closing rate: when the limiter reduces a command (a cut to a
limit) the magnitude of the valve command falls linearly at no more than ``rate`` (1/s,
normalized command per second) towards the target; increases are not shaped (the spool's own
lag smooths them). Where the operator's own abrupt stop is predicted unsafe (the soft stop)
the operator's releases and reversals (through zero) are shaped the same way. A linear fall of the
valve opening is a near-constant deceleration of the cylinder (the flow follows the opening
with a load-sensing pump), the gentlest stop of a given duration; ``rate`` trades the
deceleration transient (fast: the arm's inertia rocks the base, a tip-over cause of its own)
against the travel before rest (slow: the arm goes on towards the static limit).

**Soft start.** Near the limit the start of a motion is a tip-over cause as much as its stop:
a step to a quarter of full command of a restoring stick-in or boom-up of a heavy load lifts
the rear edge of a machine standing at a margin of 0.08 by 5-100 mm on the model (the reaction
of accelerating the load), where the same start ramped at 0.25-0.5/s lifts it by a fraction of
that or not at all. Where the limit search finds every step start of a direction inadmissible
it tries the same starts as a soft start (a rise at no more than :data:`RISE_RATE`, from rest,
from a smaller command of the same sign or from zero after a reversal), and marks the
direction (``CommandLimits.soft_start``, ``rise_rate``) so that the limiter takes the rise so.

:func:`brake_step` is the limiter's step (``monitor/limiter.py`` calls it at each operator
command); :func:`candidate_table` is the same profile as the piecewise-linear command table
(``model/integrator.command_at``) of a candidate: from the applied command ``u_now``, the
candidate ``c`` (reached at ``rate`` if lower, at once if higher or reversed) held until
``hold`` s (the next cycle can act), then braked to rest at ``rate`` (the backup
manoeuvre); with a soft start, a rise towards ``c`` at no more than its rate. Its limit, as
the limiter steps at ever smaller intervals, is the table: ``test/filter/test_braking.py``.

:func:`candidate_tables` builds a batch of such tables and :func:`rollout_tables` rolls them
out, each in one compiled call (GIL released), each rollout to its own length and stopped at
its first unloading. The scalar steps are compiled too (the limiter and the tables share
them; :func:`warm_up` loads them before a limiter's first command).
"""

from __future__ import annotations

import math

from numba import njit
import numpy as np

from tipover_monitor.model import integrator as IN
from tipover_monitor.model.rhs import N_AUX
from tipover_monitor.model.state import N_X

ABRUPT_RATE = 20.0   # 1/s: an operator releasing the joystick (full to zero in 50 ms)
RISE_RATE = 0.5      # 1/s: the soft start (rest to a quarter of full command in 0.5 s)
N_PTS = 8            # rows of a candidate table (breakpoints, padded)


@njit(cache=True)
def move(a: float, b: float, d: float) -> float:
    """``a`` moved towards ``b`` by at most ``d`` (through zero if they differ in sign)."""
    return b if abs(b - a) <= d else a + math.copysign(d, b - a)


@njit(cache=True)
def rises(applied: float, target: float) -> bool:
    """A start from rest or a rise in the same direction (shaped only by the soft start)."""
    return applied == 0.0 or (target * applied > 0.0 and abs(target) >= abs(applied))


@njit(cache=True)
def brake_step(applied: float, target: float, max_step: float) -> float:
    """One limiter step from ``applied`` towards ``target``: a rise is taken at once, any
    other change (a fall, a reversal: through zero) by at most ``max_step``."""
    return target if rises(applied, target) else move(applied, target, max_step)


@njit(cache=True)
def rise_base(applied: float, out: float) -> float:
    """Where a rise towards ``out`` starts: ``applied`` in the same direction, else zero (a
    reversal falls to zero first)."""
    return applied if applied * out > 0.0 else 0.0


@njit(cache=True)
def soft_start(applied: float, out: float, max_rise: float) -> float:
    """``out`` with its rise beyond what was applied (from zero after a reversal) limited to
    ``max_rise`` (``inf``: ``out``): the soft start of a marked direction."""
    base = rise_base(applied, out)
    if abs(out) <= abs(base):
        return out
    return move(base, out, max_rise)


@njit(cache=True)
def _at_once(u0: float, c: float) -> bool:
    """The candidate's move from ``u0`` to ``c`` is a rise or a reversal: the operator's, taken
    at once (or as a soft start), not braked at the rate."""
    return rises(u0, c) or c * u0 < 0.0


@njit(cache=True)
def _value(u0: float, c: float, hold: float, rate: float, rise: float, t: float) -> float:
    """One actuator's candidate command at ``t`` (s from the cycle stamp): ``u0`` moved
    towards ``c`` as the limiter moves it without a soft stop (a fall at the rate; a rise or a
    reversal, the operator's, at once: with a soft stop the limiter takes a reversal more
    gently than this; with a soft start, ``rise`` finite, the rise beyond ``u0`` (from zero
    after a reversal) at that rate), until ``hold``; then braked to zero at the rate."""
    th = min(t, hold)
    if _at_once(u0, c):
        v = c if math.isinf(rise) else soft_start(u0, c, rise * th)
    else:
        v = move(u0, c, rate * th)
    return v if t <= hold else move(v, 0.0, rate * (t - hold))


@njit(cache=True)
def _breaks(u0: float, c: float, hold: float, rate: float, rise: float, out: np.ndarray,
            n: int) -> int:
    """Times where one actuator's candidate profile (:func:`_value`) changes slope, written
    to ``out`` from index ``n`` on; returns the new count."""
    if _at_once(u0, c):
        base = rise_base(u0, c)
        if not math.isinf(rise) and abs(c) > abs(base) and abs(c - base) / rise < hold:
            out[n] = abs(c - base) / rise
            n += 1
    elif abs(c - u0) / rate < hold:
        out[n] = abs(c - u0) / rate
        n += 1
    out[n] = hold
    out[n + 1] = hold + abs(_value(u0, c, hold, rate, rise, hold)) / rate
    return n + 2


@njit(cache=True)
def _table(u0: np.ndarray, cand: np.ndarray, hold: float, rate: float, rise: float,
           ut: np.ndarray, uv: np.ndarray) -> float:
    """:func:`candidate_table` (compiled)."""
    ts = np.empty(7)
    ts[0] = 0.0
    n = _breaks(u0[0], cand[0], hold, rate, rise, ts, 1)
    n = _breaks(u0[1], cand[1], hold, rate, rise, ts, n)
    ts = np.sort(ts[:n])
    k = 0                               # the distinct times, ascending (n <= 7 < N_PTS)
    for i in range(n):
        if ts[i] >= 0.0 and (k == 0 or ts[i] != ut[k - 1]):
            ut[k] = ts[i]
            k += 1
    t_rest = ut[k - 1]
    for i in range(k, N_PTS):           # padded a second apart
        ut[i] = ut[i - 1] + 1.0
    for i in range(N_PTS):
        uv[i, 0] = _value(u0[0], cand[0], hold, rate, rise, ut[i])
        uv[i, 1] = _value(u0[1], cand[1], hold, rate, rise, ut[i])
    return t_rest


def candidate_table(u_now: np.ndarray, cand: np.ndarray, hold: float, rate: float,
                    ut: np.ndarray, uv: np.ndarray, rise: float = math.inf) -> float:
    """Fill ``ut`` (N_PTS,) and ``uv`` (N_PTS, 2) with the candidate's command table; returns
    the time (s) the command is back to zero. ``rise``: the soft start of the candidate's
    rising components (1/s; ``inf``: they rise at once)."""
    return float(_table(np.asarray(u_now, float), np.asarray(cand, float), float(hold),
                        float(rate), float(rise), ut, uv))


@njit(cache=True)
def candidate_tables(u_now: np.ndarray, cands: np.ndarray, hold: float, rates: np.ndarray,
                     rises: np.ndarray, uts: np.ndarray, uvs: np.ndarray,
                     t_rest: np.ndarray) -> None:  # pragma: no cover - compiled
    """:func:`candidate_table` of each row of ``cands`` (n, 2) at its rate and soft start
    (``rates``, ``rises`` (n,)) into ``uts`` (n, N_PTS), ``uvs`` (n, N_PTS, 2), ``t_rest``."""
    for i in range(cands.shape[0]):
        t_rest[i] = _table(u_now, cands[i], hold, rates[i], rises[i], uts[i], uvs[i])


def warm_up() -> None:
    """Compile (or load from numba's cache) the scalar steps the limiter calls at each operator
    command, so that its first command does not wait for them (~1 s on this machine)."""
    brake_step(0.5, 0.25, 0.01)
    soft_start(0.25, 0.5, 0.01)


def stop_table(u_now: np.ndarray, rate: float, ut: np.ndarray, uv: np.ndarray) -> float:
    """The stop from ``u_now`` braked at ``rate`` from t = 0 (an operator's release, shaped or
    not): a candidate of zero with no hold."""
    return candidate_table(u_now, np.zeros(2), 0.0, rate, ut, uv)


@njit(cache=True, error_model='numpy', nogil=True)
def rollout_tables(x0: np.ndarray, uts: np.ndarray, uvs: np.ndarray, dt: float,
                   n_steps: np.ndarray, P: np.ndarray, summaries: np.ndarray,
                   stop_on_unload: bool) -> None:  # pragma: no cover - compiled
    """Rollout b of ``n_steps[b]`` steps under the table (``uts[b]``, ``uvs[b]``) from ``x0``;
    its summary into ``summaries[b]`` (``integrator.S_*``); the integrator's refinement near
    impacts at its default."""
    xs = np.empty((1, N_X))
    auxs = np.empty((1, N_AUX))
    for b in range(uts.shape[0]):
        IN.rollout_until(x0, 0.0, uts[b], uvs[b], dt, n_steps[b], n_steps[b] + 1, P, xs,
                         auxs, summaries[b], stop_on_unload, IN.DT_FINE)

