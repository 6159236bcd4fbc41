# SPDX-License-Identifier: Apache-2.0
"""Directional command limits from the predictor's limit search: cut only the motions that
make it worse, by no more than needed, smoothly.

The predictor (``monitor/limit_search.py``) reports, per moving actuator and direction, the
largest admissible command (a ``WHATIF_LIMIT`` entry: held until the next cycle can act, then
braked at the braking profile's rate, the machine keeps its margin), the braking profile
(``WHATIF_BRAKE``: its rate, and whether any safe stop exists) and whether the operator's
abrupt stop is safe (``WHATIF_STOP``). :func:`target_limits` turns them into :class:`Limits`;
a direction without an entry is free. An entry with a ``rise_rate`` asks for a soft start in
its direction (``braking.soft_start``: a step start there was predicted to unload an edge).

:class:`LimitTracker` publishes a limit that tightens at once (the limiter then brings the
command down at the braking rate, which is what the predictor assumed) and relaxes at no more
than ``relax_rate`` per second, and only towards the tightest target of the last
``relax_delay`` s, so a limit does not chatter with the prediction (nor with the phase of a
rocking base), and only after a prediction whose own level (the held command's, before
hysteresis and hold time: :func:`risk.raw_level`) is at most ``relax_until``: CAUTION, so that
no limit loosens while the held command is predicted to come near unloading an edge (a
restoring direction keeps its floor: the operator can always move back). With no trustworthy
prediction (stale/failed) every direction is capped at +/- ``fail_safe_limit``, intersected
with the limits in force.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, field
import math
from typing import Protocol

from tipover_monitor.monitor.codes import (
    LEVEL_NAMES,
    WHATIF_BRAKE,
    WHATIF_LIMIT,
    WHATIF_STOP,
    level_known,
    soft_start_bit,
)
from tipover_monitor.settings.schema import Settings, setting

BOOM, STICK = 0, 1
NAMES = ('boom', 'stick')


@dataclass(frozen=True)
class LimitConfig(Settings):
    """How the search results become the published limits."""

    relax_rate: float = setting(1.0, unit='1/s', lo=0.01, hi=100.0, ros='limit_relax_rate',
                                description='Fastest rate at which a limit relaxes towards a '
                                'looser admissible one')
    relax_delay: float = setting(0.5, unit='s', lo=0.0, hi=5.0, ros='limit_relax_delay',
                                 description='A limit relaxes only towards the tightest target '
                                 'of this last stretch of time (a rocking base makes the '
                                 'admissible command swing with its phase: ~1.5-3.5 Hz)')
    relax_until: str = setting(
        'CAUTION', unit='', choices=('SAFE', 'CAUTION', 'WARNING', 'DANGER', 'TIPPING'),
        ros='limit_relax_until', description='Limits relax only after a prediction whose own '
        'level (before hysteresis and hold) is at most this (CAUTION: not while the held '
        'command is predicted to come near unloading an edge; TIPPING: always)',
        source='campaign trials, 2026-12-16: relaxing while the held command was predicted to '
        'unload (the search admitted more on a favourable phase of the rocking base) let the '
        '4 limited standard trials that lifted most lift the rear edge 12-47 mm; held above '
        'CAUTION none of them lifts (docs/limits.md)')
    fail_safe_limit: float = setting(0.2, unit='1', lo=0.0, hi=1.0,
                                     description='|command| cap when stale/unknown (never above '
                                     'the limits in force: the cap is intersected with them)')


class SearchEntry(Protocol):
    """What :func:`target_limits` reads of a ``WhatIfResult``."""

    kind: int
    actuator: int
    direction: int
    command: float
    brake_rate: float
    admissible: bool
    min_margin: float
    time_to_unload: float
    rise_rate: float


@dataclass
class Limits:
    lo: list[float] = field(default_factory=lambda: [-1.0, -1.0])   # boom, stick
    hi: list[float] = field(default_factory=lambda: [1.0, 1.0])
    reasons: list[str] = field(default_factory=lambda: ['', ''])
    brake_rate: float = 0.0          # 1/s; 0: not given (the limiter's own cut_rate)
    soft_stop: bool = False          # shape the operator's stops at soft_stop_rate
    no_safe_stop: bool = False       # no braking profile was found safe
    soft_stop_rate: float = 0.0      # 1/s; 0: not given (brake_rate)
    soft_start: int = 0              # SOFT_START_* bits: directions whose rises are shaped
    rise_rate: float = 0.0           # 1/s: their soft start; 0: not given (at once)

    def clip(self, u: tuple[float, float]) -> tuple[float, float]:
        return (min(max(u[0], self.lo[0]), self.hi[0]), min(max(u[1], self.lo[1]), self.hi[1]))

    def shapes_rise(self, actuator: int, value: float) -> bool:
        """A rise of ``actuator``'s command towards ``value`` is to be a soft start."""
        return (value != 0.0 and self.rise_rate > 0.0
                and bool(self.soft_start & soft_start_bit(actuator, value)))

    def copy(self) -> Limits:
        return Limits(list(self.lo), list(self.hi), list(self.reasons), self.brake_rate,
                      self.soft_stop, self.no_safe_stop, self.soft_stop_rate, self.soft_start,
                      self.rise_rate)


def target_limits(entries: Sequence[SearchEntry]) -> Limits:
    """The limits one prediction's search results call for (free where it has none)."""
    out = Limits()
    for w in entries:
        if w.kind == WHATIF_BRAKE:
            out.brake_rate = float(w.brake_rate) if math.isfinite(w.brake_rate) else 0.0
            out.no_safe_stop = not w.admissible
        elif w.kind == WHATIF_STOP:
            out.soft_stop = not w.admissible
            if out.soft_stop and math.isfinite(w.brake_rate):
                out.soft_stop_rate = float(w.brake_rate)
    for w in entries:
        if w.kind != WHATIF_LIMIT or w.actuator not in (BOOM, STICK) or w.direction == 0:
            continue
        a, c = w.actuator, float(w.command)
        sign = '+' if w.direction > 0 else '-'
        rise = float(w.rise_rate)
        if math.isfinite(rise) and rise > 0.0:
            out.soft_start |= soft_start_bit(a, w.direction)
            out.rise_rate = rise
            soft = f'{NAMES[a]} {sign} soft start at {rise:g}/s'
            out.reasons[a] = f'{out.reasons[a]}; {soft}' if out.reasons[a] else soft
        if not math.isfinite(c) or abs(c) >= 1.0:
            continue
        why = (f'{NAMES[a]} {sign} capped at {abs(c):.2f}: '
               + (f'beyond it no safe stop (min margin {w.min_margin:.2f})' if w.admissible
                  else 'no admissible command, least harmful'))
        if w.direction > 0:
            out.hi[a] = max(0.0, min(out.hi[a], c))
        else:
            out.lo[a] = min(0.0, max(out.lo[a], c))
        out.reasons[a] = f'{out.reasons[a]}; {why}' if out.reasons[a] else why
    if out.no_safe_stop:
        for a in (BOOM, STICK):
            out.reasons[a] = ('no safe stop predicted; ' + out.reasons[a]).rstrip('; ')
    return out


FAIL_SAFE = 'fail-safe'
KEPT = ' | kept: '


def intersect_fail_safe(current: Limits, cap: float, reason: str) -> Limits:
    """``current`` with every bound also within [-cap, cap]; never looser than ``current``."""
    out = current.copy()
    for a in (BOOM, STICK):
        prev = current.reasons[a]
        if prev.startswith(FAIL_SAFE):      # failed safe already: keep what it kept
            kept = prev.split(KEPT, 1)[1] if KEPT in prev else ''
        else:
            kept = prev if (current.lo[a] > -cap or current.hi[a] < cap) else ''
        out.lo[a] = min(0.0, max(current.lo[a], -cap))
        out.hi[a] = max(0.0, min(current.hi[a], cap))
        out.reasons[a] = f'{FAIL_SAFE} (cap {cap:g}): {reason}' + (f'{KEPT}{kept}' if kept
                                                                  else '')
    return out


class LimitTracker:
    """Tighten at once; relax at ``relax_rate`` towards the tightest target of the last
    ``relax_delay`` s; the braking profile and flags follow the latest prediction."""

    def __init__(self, cfg: LimitConfig) -> None:
        self.cfg = cfg
        self.current = Limits()
        self._t = math.nan
        self._recent: deque[tuple[float, Limits]] = deque()

    def _tightest(self, target: Limits, now: float) -> Limits:
        """``target`` bounded by every target of the last ``relax_delay`` s."""
        self._recent.append((now, target))
        while self._recent and self._recent[0][0] < now - self.cfg.relax_delay:
            self._recent.popleft()
        out = target.copy()
        for _, t in self._recent:
            for a in (BOOM, STICK):
                if t.lo[a] > out.lo[a]:
                    out.lo[a], out.reasons[a] = t.lo[a], t.reasons[a] or out.reasons[a]
                if t.hi[a] < out.hi[a]:
                    out.hi[a], out.reasons[a] = t.hi[a], t.reasons[a] or out.reasons[a]
        return out

    def fail_safe(self, now: float, reason: str) -> Limits:
        """Stale or failed predictions: every direction capped at +/- ``fail_safe_limit``,
        *intersected* with the limits in force (a direction cut to 0 stays at 0)."""
        self.current = intersect_fail_safe(self.current, self.cfg.fail_safe_limit, reason)
        self._t = now
        return self.current.copy()

    def relaxes_at(self, level: int) -> bool:
        """Whether the limits may loosen after a prediction of raw ``level``
        (``relax_until``)."""
        until = next(k for k, v in LEVEL_NAMES.items() if v == self.cfg.relax_until)
        return level_known(level) and level <= until

    def update(self, target: Limits, now: float, relax: bool = True) -> Limits:
        """The limits to publish for ``target`` at ``now``; ``relax`` False (the prediction's
        level above ``relax_until``, :meth:`relaxes_at`): they tighten but do not loosen."""
        target = self._tightest(target, now)
        dt = 0.0 if math.isnan(self._t) else max(0.0, now - self._t)
        self._t = now
        step = self.cfg.relax_rate * dt if relax else 0.0
        cur = self.current
        for a in (BOOM, STICK):
            held = not relax and (target.lo[a] < cur.lo[a] or target.hi[a] > cur.hi[a])
            if target.lo[a] >= cur.lo[a]:      # tighter (or as tight): at once
                cur.lo[a] = target.lo[a]
            else:
                cur.lo[a] = max(target.lo[a], cur.lo[a] - step)
            if target.hi[a] <= cur.hi[a]:
                cur.hi[a] = target.hi[a]
            else:
                cur.hi[a] = min(target.hi[a], cur.hi[a] + step)
            free = cur.lo[a] <= -1.0 and cur.hi[a] >= 1.0
            if free:      # a free direction keeps only a soft start's reason
                soft = target.soft_start & (soft_start_bit(a, 1) | soft_start_bit(a, -1))
                cur.reasons[a] = target.reasons[a] if soft else ''
                continue
            if held:
                cur.reasons[a] = (f'{NAMES[a]}: held, risk above {self.cfg.relax_until} (the '
                                  f'search: {target.reasons[a] or "free"})')
            else:
                cur.reasons[a] = (target.reasons[a]
                                  or f'{NAMES[a]}: relaxing at {self.cfg.relax_rate:g}/s')
        cur.brake_rate, cur.soft_stop_rate = target.brake_rate, target.soft_stop_rate
        cur.soft_start, cur.rise_rate = target.soft_start, target.rise_rate
        cur.soft_stop, cur.no_safe_stop = target.soft_stop, target.no_safe_stop
        return cur.copy()
