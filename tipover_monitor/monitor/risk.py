# SPDX-License-Identifier: Apache-2.0
"""Tip-over risk levels from a stability prediction, with hysteresis and a minimum hold time.

Raw level (rising thresholds; falling ones are shifted by the hysteresis):

* TIPPING: an edge carries no load *now* (margin_now <= tipping_margin) or the rollout overturns
  within ``danger_time``;
* DANGER: an edge unloads within ``danger_time`` s;
* WARNING: an edge unloads within the horizon (the command held, or the operator letting go
  now: the stop rollout), or the margin with the command held falls below ``warning_margin``
  ("keep this up and you are near the limit"; a margin dip of the stop rollout without an
  unload is a CAUTION, not a WARNING);
* CAUTION: min margin (hold or stop) < ``caution_margin``;
* SAFE otherwise.

A WARNING from a low *current* margin alone (the held command's min margin within
:data:`NOW_BAND` of the margin now: the estimate's margin dipping, not a prediction that it
will fall) waits until the margin has been low for ``warning_persist`` (CAUTION until
then). Otherwise a level rises at once; it falls only after it has been held ``hold_time`` s
and the lower level is met with the hysteresis (margins + ``margin_hysteresis``, times +
``time_hysteresis``).
A missing, stale or failed prediction gives STALE / UNKNOWN, never SAFE.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from tipover_monitor.monitor.codes import (
    CAUTION,
    DANGER,
    SAFE,
    STALE,
    TIPPING,
    UNKNOWN,
    WARNING,
)
from tipover_monitor.settings.schema import Settings, setting

NOW_BAND = 0.02   # the held command's min margin this close to the margin now: "low now"


@dataclass(frozen=True)
class RiskConfig(Settings):
    """Thresholds of the risk levels (margins: the load-transfer margin, 1 even, 0 unloaded)."""

    caution_margin: float = setting(0.38, unit='1', lo=0.0, hi=1.0,
                                    description='Min predicted margin below which CAUTION')
    warning_margin: float = setting(0.25, unit='1', lo=0.0, hi=1.0,
                                    description='Min predicted margin with the command held '
                                    'below which WARNING (the stop rollout: by its unload)')
    warning_persist: float = setting(0.2, unit='s', lo=0.0, hi=2.0,
                                     description='A WARNING from a low current margin alone '
                                     '(the held command\'s min margin is the margin now; no '
                                     'unload, no overturn predicted) is raised once the margin '
                                     'has been below warning_margin this long (0: at once); a '
                                     'margin predicted to fall, an unload, DANGER and TIPPING '
                                     'are raised at once',
                                     source='safe work: the estimate\'s current margin dips '
                                     '0.1-0.35 below the truth for 0.08-0.16 s where a motion '
                                     'starts or stops; docs/campaigns.md')
    tipping_margin: float = setting(0.01, unit='1', lo=0.0, hi=1.0,
                                    description='Current margin at or below which TIPPING')
    danger_time: float = setting(1.0, unit='s', lo=0.05, hi=10.0,
                                 description='An unload predicted within this -> DANGER')
    margin_hysteresis: float = setting(0.05, unit='1', lo=0.0, hi=0.5,
                                       description='Margin hysteresis for lowering a level')
    time_hysteresis: float = setting(0.3, unit='s', lo=0.0, hi=5.0,
                                     description='Time hysteresis for lowering a level')
    hold_time: float = setting(0.5, unit='s', lo=0.0, hi=10.0,
                               description='Minimum time a level is held before it may drop')

    def check(self) -> None:
        if not self.tipping_margin < self.warning_margin < self.caution_margin:
            raise ValueError('need tipping_margin < warning_margin < caution_margin')


@dataclass(frozen=True)
class PredictionSummary:
    """What the risk logic needs from one prediction (times NaN if no event)."""

    margin_now: float
    min_margin: float
    time_to_unload: float
    overturned: bool
    min_margin_hold: float = math.nan   # the hold rollout's alone (NaN: min_margin)

    @property
    def margin_hold(self) -> float:
        return self.min_margin if math.isnan(self.min_margin_hold) else self.min_margin_hold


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
    if unload or p.overturned or p.margin_hold < cfg.warning_margin + margin_shift:
        return WARNING
    if p.min_margin < cfg.caution_margin + margin_shift:
        return CAUTION
    return SAFE


def hold_margin(margin: list[float] | np.ndarray, fallback: float) -> float:
    """The hold rollout's min margin: the min of the prediction's margin series (which is the
    hold rollout's, sampled every ``sample_period``); ``fallback`` (the prediction's
    ``min_margin``, hold or stop) if there is no finite series."""
    mm = np.asarray(margin, dtype=float)
    mm = mm[np.isfinite(mm)]
    return float(np.min(mm)) if mm.size else fallback


def risk_score(p: PredictionSummary, horizon: float) -> float:
    """Scalar in [0, 1]: 1 - min margin, raised towards 1 as the unload time approaches."""
    r = 1.0 - max(0.0, min(1.0, p.min_margin))
    if math.isfinite(p.time_to_unload) and horizon > 0:
        r = max(r, 1.0 - 0.5 * max(0.0, p.time_to_unload) / horizon)
    return max(0.0, min(1.0, r))


class RiskTracker:
    """Stateful level with hysteresis + minimum hold (times in s, any monotonic clock)."""

    def __init__(self, cfg: RiskConfig) -> None:
        self.cfg = cfg
        self.level = UNKNOWN
        self.since = -math.inf
        self.low_since = math.nan    # the margin below warning_margin since (NaN: it is not)

    def fail(self, level: int, now: float) -> int:
        """Inputs stale (STALE) or prediction failed (UNKNOWN): immediately, no hold."""
        if level not in (STALE, UNKNOWN):
            raise ValueError('fail() takes STALE or UNKNOWN')
        if self.level != level:
            self.level, self.since = level, now
        self.low_since = math.nan
        return self.level

    def update(self, p: PredictionSummary, now: float) -> int:
        up = raw_level(p, self.cfg)
        if p.margin_hold < self.cfg.warning_margin:
            if math.isnan(self.low_since):
                self.low_since = now
        else:
            self.low_since = math.nan
        if (up == WARNING and not math.isfinite(p.time_to_unload) and not p.overturned
                and p.margin_hold >= p.margin_now - NOW_BAND
                and now - self.low_since < self.cfg.warning_persist):
            up = CAUTION        # low now (not predicted to fall), not yet for warning_persist
        if self.level in (STALE, UNKNOWN) or up > self.level:
            # recovering from a failure, or rising: take the raw level at once
            self.level, self.since = up, now
            return self.level
        if up < self.level and now - self.since >= self.cfg.hold_time:
            down = raw_level(p, self.cfg, self.cfg.margin_hysteresis, self.cfg.time_hysteresis)
            if down < self.level:
                self.level, self.since = down, now
        return self.level
