# SPDX-License-Identifier: Apache-2.0
"""What a predictor cycle and a warning cycle produce (seed frames; ``conversions.outcomes``
maps them to and from StabilityPrediction, TipOverRisk and CommandLimits).

Times of events (``time_to_unload``, ``time_to_lift_off``) count from the cycle's ``stamp``:
the estimated state (``state_stamp``, a few tens of ms earlier: the slowest stream's period and
latency) is brought forward to the stamp through the model under the commands received since,
and the rollout starts there, so "unloads in 0.8 s" means 0.8 s from the stamp.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math

import numpy as np

from tipover_monitor.monitor.codes import EDGE_NONE, STATUS_OK, WHATIF_HOLD, level_name
from tipover_monitor.monitor.limits import Limits


@dataclass
class WhatIfResult:
    """One tested future (``WhatIf.msg``). ``kind``: WHATIF_HOLD, the held command with one
    direction scaled; WHATIF_LIMIT, the largest admissible command of (actuator, direction)
    (``command``; +-1 free) found by the limit search, held until the next cycle can act, then
    braked at ``brake_rate``; WHATIF_STOP, the operator's abrupt stop from the command now
    (``admissible`` False: the limiter shapes it); WHATIF_BRAKE, the limiter's braking profile
    (``brake_rate``; ``admissible`` False: no safe stop exists, the least harmful one). A
    WHATIF_LIMIT's ``rise_rate`` > 0: the rise in its direction is to be a soft start."""

    actuator: int
    direction: int
    scale: float
    min_margin: float
    time_to_unload: float          # NaN if none
    kind: int = WHATIF_HOLD
    command: float = math.nan
    brake_rate: float = math.nan
    admissible: bool = False
    rise_rate: float = 0.0         # WHATIF_LIMIT: the soft start assumed (1/s); 0: at once

    @property
    def unload_predicted(self) -> bool:
        return math.isfinite(self.time_to_unload)


@dataclass
class PredictionOutcome:
    """Everything a StabilityPrediction carries."""

    status: int
    status_detail: str
    stamp: float                      # s, when the cycle ran (the header stamp)
    horizon: float
    sample_period: float
    payload_estimate: float
    command: tuple[float, float]
    command_stamp_ns: int | None = None
    state_stamp: float = math.nan
    compute_time: float = 0.0
    time: list[float] = field(default_factory=list)
    normal_force_rear: list[float] = field(default_factory=list)
    normal_force_front: list[float] = field(default_factory=list)
    q3: list[float] = field(default_factory=list)      # seed pitch (+ raises the front)
    load_transfer_margin: list[float] = field(default_factory=list)
    margin_now: float = math.nan
    min_margin: float = math.nan
    time_to_unload: float = math.nan
    unload_edge: int = EDGE_NONE
    time_to_lift_off: float = math.nan
    lift_off_edge: int = EDGE_NONE
    overturn: bool = False
    zmp_min: float = math.nan
    zmp_max: float = math.nan
    support_rear: float = math.nan
    support_front: float = math.nan
    what_ifs: list[WhatIfResult] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.status == STATUS_OK

    @property
    def unload_predicted(self) -> bool:
        return self.ok and math.isfinite(self.time_to_unload)

    @property
    def lift_off_predicted(self) -> bool:
        return self.ok and math.isfinite(self.time_to_lift_off)

    @property
    def state_age(self) -> float:
        return self.stamp - self.state_stamp if math.isfinite(self.state_stamp) else math.nan


@dataclass
class RolloutJob:
    """What the rollout step needs: the planned outcome header, start state, held command."""

    outcome: PredictionOutcome
    x0: np.ndarray
    u: np.ndarray
    model_payload: float
    model_slope: float = 0.0


@dataclass
class RiskOutcome:
    """Everything a TipOverRisk + CommandLimits pair carries."""

    stamp: float
    level: int
    reason: str
    limits: Limits
    risk: float = 1.0
    margin_now: float = math.nan
    min_margin_predicted: float = math.nan
    min_margin_hold: float = math.nan    # the hold rollout's (RiskConfig: WARNING)
    time_to_unload: float = math.nan
    lift_off_predicted: bool = False
    time_to_lift_off: float = math.nan
    edge: int = EDGE_NONE
    payload_estimate: float = 0.0
    command_stamp_ns: int | None = None
    state_age: float = math.nan

    @property
    def level_name(self) -> str:
        return level_name(self.level)


@dataclass
class EstimateOutcome:
    """Everything a StateEstimate carries (seed frames; conversions map to REP 103)."""

    stamp: float
    status: int                       # StateEstimate.STATUS_*
    status_detail: str
    state_stamp: float = math.nan
    q2: float = math.nan
    q3: float = math.nan
    qd1: float = math.nan
    qd2: float = math.nan
    qd3: float = math.nan
    slope: float = math.nan           # seed convention (+ rising to the front)
    std: tuple[float, ...] = ()       # q2, q3, qd1, qd2, qd3, slope
    q4: float = math.nan
    q5: float = math.nan
    qd4: float = math.nan
    qd5: float = math.nan
    payload: float = math.nan
    payload_std: float = math.nan
    fn_rear: float = math.nan
    fn_front: float = math.nan
    margin: float = math.nan          # load-transfer margin of fn_rear, fn_front
    streams_used: tuple[str, ...] = ()
    streams_missing: tuple[str, ...] = ()

    @property
    def state_age(self) -> float:
        return self.stamp - self.state_stamp if math.isfinite(self.state_stamp) else math.nan
