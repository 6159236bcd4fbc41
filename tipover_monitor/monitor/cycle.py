# SPDX-License-Identifier: Apache-2.0
"""The per-cycle logic of the predictor and warning nodes, ROS-free.

The nodes (``tipover_monitor/nodes/predictor.py``, ``warning.py``) are thin wrappers that convert
messages (``tipover_monitor/conversions.py``) and call these classes; the offline analyzer
(``tipover_monitor/bag/analyze.py``) calls the very same classes on a bag's messages with a
virtual clock. Every time argument ``now`` is in seconds on one clock (the node's ROS clock
live, the bag's receive time offline).

Predictor cycle (:class:`PredictorCycle`), split so the expensive part can run elsewhere:

* :meth:`PredictorCycle.plan` (cheap, stateful): no state yet -> ``STATUS_NO_STATE``; a stale
  input stream -> ``STATUS_STALE_INPUT``; payload-model rebuild when the estimate moved by more
  than the threshold; the held command (zero after ``command_timeout``). Returns a
  :class:`RolloutJob` or a finished :class:`PredictionOutcome`.
* :func:`compute` (expensive, pure given the job): nominal rollout, the stop rollout (worse of
  hold and stop), what-if variants when the nominal is not clearly safe.

Warning cycle (:class:`WarningCycle`): prediction -> risk level (hysteresis + hold) and
directional limits, STALE/UNKNOWN on missing, stale or failed predictions.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
import math
import time

import numpy as np

from tipover_monitor.monitor import limits as LM
from tipover_monitor.monitor import risk as RK
from tipover_monitor.monitor.estimator import StateEstimator

# StabilityPrediction.STATUS_* / EDGE_* (the message constants; checked in test/monitor)
STATUS_OK, STATUS_NO_STATE, STATUS_FAILED, STATUS_STALE_INPUT = 0, 1, 2, 3
EDGE_NONE, EDGE_REAR, EDGE_FRONT = 0, 1, 2
MOVING = 1e-3   # |u| above this counts as a commanded motion


COMMAND_CHANGE = 1e-3  # normalized command: smaller changes do not trigger their own cycle


@dataclass(frozen=True)
class PredictorConfig:
    """The predictor node's parameters (same names, defaults and meaning)."""

    rate: float = 25.0  # Hz: >= 20 Hz with margin (a 20 Hz timer counts 19-21 a second)
    min_period: float = 0.02
    horizon: float = 3.0
    dt: float = 3e-3  # s: within 0.5 % of the wheel load / 1 ms lift-off of the 1 ms run
    sample_period: float = 0.05
    payload_prior: float = 3000.0
    payload_rebuild_threshold: float = 100.0
    friction: str = 'nominal'
    input_timeout: float = 0.2
    command_timeout: float = 0.25
    what_if_scales: tuple[float, ...] = (0.5, 0.0)
    what_if_margin: float = 0.35
    stop_rollout: bool = True

    def validate(self) -> None:
        if not self.what_if_scales or any(not 0.0 <= s < 1.0 for s in self.what_if_scales):
            raise ValueError('what_if_scales: need a non-empty list of values in [0, 1)')


@dataclass
class WhatIfResult:
    actuator: int
    direction: int
    scale: float
    min_margin: float
    time_to_lift_off: float          # NaN if none

    @property
    def lift_off_predicted(self) -> bool:
        return math.isfinite(self.time_to_lift_off)


@dataclass
class PredictionOutcome:
    """Everything a StabilityPrediction carries (seed frames; conversions.py maps to ROS)."""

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
    time_to_lift_off: float = math.nan
    lift_off_edge: int = EDGE_NONE
    zmp_min: float = math.nan
    zmp_max: float = math.nan
    support_rear: float = math.nan
    support_front: float = math.nan
    what_ifs: list[WhatIfResult] = field(default_factory=list)

    @property
    def lift_off_predicted(self) -> bool:
        return self.status == STATUS_OK and math.isfinite(self.time_to_lift_off)


@dataclass
class RolloutJob:
    """What :func:`compute` needs: the planned outcome header, start state, held command."""

    outcome: PredictionOutcome
    x0: np.ndarray
    u: np.ndarray
    model_payload: float


class PredictorCycle:
    """Estimator + schedule + model of the predictor node. ``make_predictor(payload)`` builds
    a :class:`~tipover_monitor.model.prediction.Predictor` for a payload (kg)."""

    def __init__(self, cfg: PredictorConfig,
                 make_predictor: Callable[[float], object] | None = None) -> None:
        cfg.validate()
        self.cfg = cfg
        self._make = make_predictor or (lambda payload: make_model_predictor(cfg, payload))
        self.model_payload = cfg.payload_prior
        self.pred = self._make(self.model_payload)
        self.machine = self.pred.machine  # type: ignore[attr-defined]
        self.est = StateEstimator(self.machine, cfg.payload_prior)
        self.u = np.zeros(2)
        self.u_stamp_ns: int | None = None
        self.u_rx = -math.inf
        self.last_run = -math.inf
        self.pending = False  # a command arrived within min_period of the last cycle
        self.n_rebuilds = 0

    # --- inputs ---------------------------------------------------------------------------
    def add_measurement(self, stream: str, stamp: float, now: float, *values: np.ndarray) -> bool:
        return self.est.add(stream, stamp, now, *values)

    def set_command(self, boom: float, stick: float, stamp_ns: int, now: float) -> bool:
        """Store a validated valve command; True if a cycle should run now.

        Only a command that differs from the last one (by more than ``COMMAND_CHANGE``) asks
        for a cycle of its own: at once, or ``min_period`` after the last cycle. A repeated
        command (an operator holding the stick, a 50 Hz stream) is covered by the rate timer:
        the predictions already use that command value."""
        changed = (abs(boom - self.u[0]) > COMMAND_CHANGE
                   or abs(stick - self.u[1]) > COMMAND_CHANGE)
        self.u[:] = (boom, stick)
        self.u_stamp_ns = int(stamp_ns)
        self.u_rx = now
        if not changed:
            return False
        due = now - self.last_run >= self.cfg.min_period
        self.pending = not due
        return due

    def pending_time(self) -> float:
        """When a command that arrived too soon after the last cycle gets its own cycle
        (last cycle + ``min_period``); inf if none is waiting. Without it such a command would
        wait for the rate timer (up to 1/rate) and the command-to-risk latency tail grows."""
        return self.last_run + self.cfg.min_period if self.pending else math.inf

    def pending_due(self, now: float) -> bool:
        return now >= self.pending_time()

    def timer_due(self, now: float) -> bool:
        """The node's ``rate`` timer fired: run unless a command-triggered cycle just ran."""
        return now - self.last_run >= 0.5 / self.cfg.rate

    # --- the cycle ------------------------------------------------------------------------
    def plan(self, now: float) -> RolloutJob | PredictionOutcome:
        self.last_run = now
        self.pending = False
        cfg = self.cfg
        u = self.u.copy() if now - self.u_rx <= cfg.command_timeout else np.zeros(2)
        out = PredictionOutcome(
            status=STATUS_OK, status_detail='', stamp=now, horizon=cfg.horizon,
            sample_period=self.pred.every * cfg.dt,  # type: ignore[attr-defined]
            payload_estimate=self.est.payload_estimate, command=(float(u[0]), float(u[1])),
            command_stamp_ns=self.u_stamp_ns)
        if self.est.x is None:
            out.status = STATUS_NO_STATE
            out.status_detail = ('no complete measurement yet (joint_states, base_odom, '
                                 'hydraulic_state)')
            return out
        out.state_stamp = self.est.stamp
        stale = self.est.stale_streams(now, cfg.input_timeout)
        if stale:
            out.status = STATUS_STALE_INPUT
            out.status_detail = f'stale inputs (> {cfg.input_timeout} s): {", ".join(stale)}'
            return out
        self._maybe_rebuild()
        return RolloutJob(out, self.est.x.copy(), u, self.model_payload)

    def _maybe_rebuild(self) -> None:
        est = self.est.payload_estimate
        if self.est.payload.valid and abs(est - self.model_payload) > \
                self.cfg.payload_rebuild_threshold:
            self.pred = self._make(est)
            self.machine = self.pred.machine  # type: ignore[attr-defined]
            self.model_payload = est
            self.n_rebuilds += 1

    def run_once(self, now: float) -> PredictionOutcome:
        """plan + compute on this process's model (what the node does each cycle)."""
        t0 = time.perf_counter()
        job = self.plan(now)
        out = job if isinstance(job, PredictionOutcome) else compute(self.pred, job, self.cfg)
        out.compute_time = time.perf_counter() - t0
        return out


def make_model_predictor(cfg: PredictorConfig, payload: float):  # noqa: ANN201
    """The model and its look-ahead for a payload (kg), as the node builds them."""
    from tipover_monitor.model import load_machine
    from tipover_monitor.model.prediction import Predictor

    machine = load_machine(payload=payload, friction=cfg.friction)
    return Predictor(machine, horizon=cfg.horizon, dt=cfg.dt, sample_dt=cfg.sample_period)


def compute(pred, job: RolloutJob, cfg: PredictorConfig) -> PredictionOutcome:  # noqa: ANN001
    """Nominal + stop rollout + what-ifs from ``job`` on the Predictor ``pred``.

    ``pred`` must be built for ``job.model_payload``. A diverged model -> STATUS_FAILED."""
    from tipover_monitor.model import ModelDivergence

    out = job.outcome
    x0, u = job.x0, job.u
    try:
        p = pred.predict(x0, u)
        min_margin, t_unload, edge = p.min_margin, p.t_unload, p.unload_edge
        overturn = p.status == 'overturned'
        if cfg.stop_rollout and np.any(np.abs(u) > MOVING):
            # the operator will stop at some point: the stop transient (boom deceleration) is
            # what often tips; take the worse of hold and stop
            ps = pred.predict(x0, np.zeros(2))
            min_margin = min(min_margin, ps.min_margin)
            overturn = overturn or ps.status == 'overturned'
            if math.isfinite(ps.t_unload) and not ps.t_unload >= t_unload:
                t_unload, edge = ps.t_unload, ps.unload_edge
        wis = []
        if math.isfinite(t_unload) or min_margin < cfg.what_if_margin:
            variants = [(a, 1 if u[a] > 0 else -1, s) for a in (0, 1)
                        if abs(u[a]) > MOVING for s in cfg.what_if_scales]
            if variants:
                wis = pred.what_if(x0, u, variants)
    except ModelDivergence as exc:
        out.status = STATUS_FAILED
        out.status_detail = f'model diverged: {exc}'
        return out
    out.status = STATUS_OK
    out.status_detail = 'overturned' if overturn else p.status
    out.time = p.t.tolist()
    out.normal_force_rear = p.fn_rear.tolist()
    out.normal_force_front = p.fn_front.tolist()
    out.q3 = p.x[:, 2].tolist()
    out.load_transfer_margin = np.nan_to_num(p.margin, nan=0.0).tolist()
    out.margin_now = float(p.margin[0]) if math.isfinite(p.margin[0]) else 0.0
    out.min_margin = float(min_margin)
    out.time_to_lift_off = float(t_unload)
    out.lift_off_edge = int(edge) if math.isfinite(t_unload) else EDGE_NONE
    zmp = p.zmp[np.isfinite(p.zmp)]
    out.zmp_min = float(zmp.min()) if zmp.size else math.nan
    out.zmp_max = float(zmp.max()) if zmp.size else math.nan
    kin = pred.machine.params.kinematics
    out.support_rear, out.support_front = -kin.br, kin.bf
    out.what_ifs = [WhatIfResult(int(w.actuator), int(w.direction), float(w.scale),
                                 float(w.min_margin), float(w.t_unload)) for w in wis]
    return out


# --- warning -------------------------------------------------------------------------------

@dataclass(frozen=True)
class WarningConfig:
    stale_timeout: float = 0.3
    risk: RK.RiskConfig = field(default_factory=RK.RiskConfig)
    limits: LM.LimitConfig = field(default_factory=LM.LimitConfig)


@dataclass
class RiskOutcome:
    """Everything a TipOverRisk + CommandLimits pair carries."""

    stamp: float
    level: int
    reason: str
    limits: LM.Limits
    risk: float = 1.0
    margin_now: float = math.nan
    min_margin_predicted: float = math.nan
    lift_off_predicted: bool = False
    time_to_lift_off: float = math.nan
    edge: int = EDGE_NONE
    payload_estimate: float = 0.0
    command_stamp_ns: int | None = None

    @property
    def level_name(self) -> str:
        return RK.NAMES[self.level]


class WarningCycle:
    """The warning node's logic: call :meth:`on_prediction` for each prediction received and
    :meth:`on_timer` on the fixed-rate timer; each returns the outputs to publish."""

    def __init__(self, cfg: WarningConfig) -> None:
        self.cfg = cfg
        self.risk = RK.RiskTracker(cfg.risk)       # raise ValueError on a bad config
        self.lims = LM.LimitTracker(cfg.limits)
        self.last_pred: PredictionOutcome | None = None
        self.last_rx = -math.inf

    def on_prediction(self, p: PredictionOutcome, now: float) -> RiskOutcome:
        self.last_pred = p
        self.last_rx = now
        return self.evaluate(now, fresh=True)

    def on_timer(self, now: float) -> RiskOutcome:
        return self.evaluate(now, fresh=False)

    def evaluate(self, now: float, fresh: bool) -> RiskOutcome:
        p = self.last_pred
        fail = None
        if p is None:
            fail = (RK.UNKNOWN, 'no prediction received yet')
        elif now - self.last_rx > self.cfg.stale_timeout:
            fail = (RK.STALE, f'no prediction for {now - self.last_rx:.2f} s')
        elif p.status in (STATUS_STALE_INPUT, STATUS_NO_STATE):
            fail = (RK.STALE, f'predictor: {p.status_detail}')
        elif p.status != STATUS_OK:
            fail = (RK.UNKNOWN, f'prediction failed: {p.status_detail}')
        if fail is not None:
            level = self.risk.fail(fail[0], now)
            r = RiskOutcome(now, level, fail[1], self.lims.fail_safe(now, fail[1]))
        else:
            assert p is not None
            s = RK.PredictionSummary(p.margin_now, p.min_margin, p.time_to_lift_off,
                                     p.status_detail == 'overturned')
            level = self.risk.update(s, now)
            lifts = p.lift_off_predicted
            reason = (f'edge {"rear" if p.lift_off_edge == EDGE_REAR else "front"} unloads in '
                      f'{p.time_to_lift_off:.2f} s' if lifts else
                      f'min predicted margin {p.min_margin:.2f}')
            variants = [LM.Variant(w.actuator, w.direction, w.scale, w.min_margin,
                                   w.time_to_lift_off) for w in p.what_ifs]
            tgt, safe = LM.target_limits(p.command, p.min_margin, p.time_to_lift_off,
                                         variants, self.lims.cfg)
            lim = self.lims.update(tgt, safe, now) if fresh else self.lims.current.copy()
            r = RiskOutcome(now, level, reason, lim, risk=RK.risk_score(s, p.horizon),
                            margin_now=p.margin_now, min_margin_predicted=p.min_margin,
                            lift_off_predicted=lifts, time_to_lift_off=p.time_to_lift_off,
                            edge=p.lift_off_edge)
        if p is not None:
            r.payload_estimate = p.payload_estimate
            r.command_stamp_ns = p.command_stamp_ns
        return r
