# SPDX-License-Identifier: Apache-2.0
"""Tip-over risk levels from a stability prediction, with hysteresis and a minimum hold time.

Raw level (rising thresholds; falling ones are shifted by the hysteresis):

* TIPPING: an edge carries no load *now* (margin_now <= tipping_margin) or the rollout overturns
  within ``danger_time``;
* DANGER: an edge unloads within ``danger_time`` s;
* WARNING: an edge unloads within the horizon, or min margin < ``warning_margin``;
* CAUTION: min margin < ``caution_margin``;
* SAFE otherwise.

A level rises at once; it falls only after it has been held ``hold_time`` s and the lower level
is met with the hysteresis (margins + ``margin_hysteresis``, times + ``time_hysteresis``).
A missing, stale or failed prediction gives STALE / UNKNOWN, never SAFE.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

SAFE, CAUTION, WARNING, DANGER, TIPPING = 0, 1, 2, 3, 4
STALE, UNKNOWN = 254, 255
NAMES = {SAFE: 'SAFE', CAUTION: 'CAUTION', WARNING: 'WARNING', DANGER: 'DANGER',
         TIPPING: 'TIPPING', STALE: 'STALE', UNKNOWN: 'UNKNOWN'}


@dataclass(frozen=True)
class RiskConfig:
    caution_margin: float = 0.38
    warning_margin: float = 0.25
    tipping_margin: float = 0.01
    danger_time: float = 1.0
    margin_hysteresis: float = 0.05
    time_hysteresis: float = 0.3
    hold_time: float = 0.5

    def validate(self) -> None:
        if not 0.0 <= self.tipping_margin < self.warning_margin < self.caution_margin <= 1.0:
            raise ValueError('need 0 <= tipping_margin < warning_margin < caution_margin <= 1')
        if self.danger_time <= 0 or self.hold_time < 0:
            raise ValueError('need danger_time > 0 and hold_time >= 0')
        if self.margin_hysteresis < 0 or self.time_hysteresis < 0:
            raise ValueError('hysteresis must be >= 0')


@dataclass(frozen=True)
class PredictionSummary:
    """What the risk logic needs from one prediction (times NaN if no event)."""

    margin_now: float
    min_margin: float
    time_to_unload: float
    overturned: bool


def raw_level(p: PredictionSummary, cfg: RiskConfig, margin_shift: float = 0.0,
              time_shift: float = 0.0) -> int:
    t = p.time_to_unload
    unload = math.isfinite(t)
    if p.margin_now <= cfg.tipping_margin + margin_shift:
        return TIPPING
    if p.overturned and unload and t <= cfg.danger_time + time_shift:
        return TIPPING
    if unload and t <= cfg.danger_time + time_shift:
        return DANGER
    if unload or p.overturned or p.min_margin < cfg.warning_margin + margin_shift:
        return WARNING
    if p.min_margin < cfg.caution_margin + margin_shift:
        return CAUTION
    return SAFE


def risk_score(p: PredictionSummary, horizon: float) -> float:
    """Scalar in [0, 1]: 1 - min margin, raised towards 1 as the unload time approaches."""
    r = 1.0 - max(0.0, min(1.0, p.min_margin))
    if math.isfinite(p.time_to_unload) and horizon > 0:
        r = max(r, 1.0 - 0.5 * max(0.0, p.time_to_unload) / horizon)
    return max(0.0, min(1.0, r))


class RiskTracker:
    """Stateful level with hysteresis + minimum hold (times in s, any monotonic clock)."""

    def __init__(self, cfg: RiskConfig) -> None:
        cfg.validate()
        self.cfg = cfg
        self.level = UNKNOWN
        self.since = -math.inf

    def fail(self, level: int, now: float) -> int:
        """Inputs stale (STALE) or prediction failed (UNKNOWN): immediately, no hold."""
        if level not in (STALE, UNKNOWN):
            raise ValueError('fail() takes STALE or UNKNOWN')
        if self.level != level:
            self.level, self.since = level, now
        return self.level

    def update(self, p: PredictionSummary, now: float) -> int:
        up = raw_level(p, self.cfg)
        if self.level in (STALE, UNKNOWN) or up > self.level:
            # recovering from a failure, or rising: take the raw level at once
            self.level, self.since = up, now
            return self.level
        if up < self.level and now - self.since >= self.cfg.hold_time:
            down = raw_level(p, self.cfg, self.cfg.margin_hysteresis, self.cfg.time_hysteresis)
            if down < self.level:
                self.level, self.since = down, now
        return self.level
