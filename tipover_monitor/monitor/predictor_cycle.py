# SPDX-License-Identifier: Apache-2.0
"""The predictor node's per-cycle logic, ROS-free (shared with ``bag_analyze`` and the
closed-loop harness). Every ``now`` is in seconds on one clock (the node's ROS clock live, the
bag's receive time offline, the harness's virtual clock).

* :meth:`PredictorCycle.add_sample`: the input gate (stamps, physics), then the estimator;
* :meth:`PredictorCycle.set_command`: the held valve command; a changed one asks for a cycle;
* :meth:`PredictorCycle.plan` (cheap, stateful): no state -> ``STATUS_NO_STATE``; a stale
  stream or a state older than ``input_timeout`` -> ``STATUS_STALE_INPUT``; payload-model
  rebuild; the held command (zero after ``command_timeout``). Returns a :class:`RolloutJob` or
  a finished :class:`PredictionOutcome`;
* :func:`compute` (expensive, pure given the job): nominal rollout, the stop rollout (worse of
  hold and stop), and when that is not clearly safe the limit search
  (``monitor/limit_search.py``: the largest admissible command per worsening direction, the
  braking profile, whether the operator's stop needs shaping) on the model and its ensemble.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable
import math
import threading
import time
from typing import Any

import numpy as np

from tipover_monitor.monitor import limit_search as LS
from tipover_monitor.monitor.codes import (
    EDGE_NONE,
    EDGE_REAR,
    ESTIMATE_DEGRADED,
    ESTIMATE_NO_STATE,
    ESTIMATE_OK,
    ESTIMATE_STALE,
    STATUS_FAILED,
    STATUS_NO_STATE,
    STATUS_OK,
    STATUS_STALE_INPUT,
)
from tipover_monitor.monitor.config import PredictorConfig
from tipover_monitor.monitor.estimator import StateEstimator
from tipover_monitor.monitor.gate import InputGate, input_limits
from tipover_monitor.monitor.outcomes import (
    EstimateOutcome,
    PredictionOutcome,
    RolloutJob,
    WhatIfResult,
)
from tipover_monitor.monitor.samples import Sample, stream_of

MAX_MODEL_SLOPE = 0.3   # rad: the steepest ground the model takes (model/params: 20 degrees)
MOVING = LS.MOVING     # |u| above this counts as a commanded motion
COMMAND_CHANGE = 1e-3  # normalized command: smaller changes do not trigger their own cycle


class PredictorCycle:
    """Gate + estimator + schedule + model of the predictor node. ``make_predictor(payload,
    slope)`` builds a :class:`~tipover_monitor.model.prediction.Predictor` for a payload (kg) on
    a ground slope (rad, seed convention)."""

    def __init__(self, cfg: PredictorConfig,
                 make_predictor: Callable[[float, float], Any] | None = None) -> None:
        self.cfg = cfg
        self._make = make_predictor or (lambda payload, slope: make_model_predictor(
            cfg, payload, slope))
        self.model_payload = cfg.payload_prior
        self.model_slope = cfg.estimator.assumed_slope
        self.pred = self._make(self.model_payload, self.model_slope)
        self.machine = self.pred.machine
        self.est = StateEstimator(self.machine, cfg.payload_prior, cfg.estimator,
                                  cfg.command_timeout)
        self.gate = InputGate(input_limits(self.machine, cfg.plausibility),
                              cfg.input_timeout, cfg.future_tolerance)
        self.u = np.zeros(2)
        self.u_stamp_ns: int | None = None
        self.u_rx = -math.inf
        self.last_run = -math.inf
        self.pending = False  # a command arrived within min_period of the last cycle
        self.n_rebuilds = 0

    def apply(self, cfg: PredictorConfig) -> None:
        """New run-time settings (only the changeable ones differ; the schema made sure)."""
        self.cfg = cfg
        self.gate.input_timeout = cfg.input_timeout
        self.gate.future_tolerance = cfg.future_tolerance
        self.gate.limits = input_limits(self.machine, cfg.plausibility)
        self.est.command_timeout = cfg.command_timeout
        self.est.apply(cfg.estimator)

    # --- inputs ---------------------------------------------------------------------------
    def add_sample(self, s: Sample, now: float) -> str | None:
        """Gate and fuse one sample; None if used, else the rejection reason."""
        reason = self.gate.check(s, now)
        if reason is None:
            try:
                self.est.add(s, now)
            except ValueError as exc:
                self.gate.reject(stream_of(s), 'unusable', str(exc))
                return 'unusable'
        return reason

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
        self.est.add_command(self._command_time(stamp_ns, now), boom, stick)
        if not changed:
            return False
        due = now - self.last_run >= self.cfg.min_period
        self.pending = not due
        return due

    def _command_time(self, stamp_ns: int, now: float) -> float:
        """When the plant applied the command, on the samples' clock: its header stamp (the
        publisher's send time; the valves take it within milliseconds), not when this cycle
        got to it: a predictor busy with a rollout takes commands tens of ms late, and a valve
        model that late turned the arm's forces against the measured motion (live, the
        pick-and-place estimate stayed lifted after the edge was down again). A stamp beyond
        ``future_tolerance`` ahead or ``input_timeout`` behind (another clock, an unstamped
        message) gives the receive time; never earlier than the last command's."""
        t = stamp_ns * 1e-9
        if not now - self.cfg.input_timeout <= t <= now + self.cfg.future_tolerance:
            t = now
        return max(t, self.est.commands.t_last)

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
            sample_period=self.pred.every * cfg.dt,
            payload_estimate=self.est.payload_estimate, command=(float(u[0]), float(u[1])),
            command_stamp_ns=self.u_stamp_ns)
        if self.est.x is None:
            out.status = STATUS_NO_STATE
            missing = self.est.missing_streams()
            out.status_detail = (f'no state yet: waiting for {", ".join(missing)}' if missing
                                 else f'state lost ({self.est.lost}): re-initializing'
                                 if self.est.lost else
                                 'no state yet: waiting for a pose that stands')
            return out
        out.state_stamp = self.est.stamp
        stale = self.est.stale_streams(now, cfg.input_timeout)
        age = self.est.state_age(now)
        if stale or not age <= cfg.input_timeout:
            out.status = STATUS_STALE_INPUT
            why = [f'state {age:.3f} s old (> {cfg.input_timeout} s)'] if not stale else []
            for s in stale:
                problem = self.gate.last_problem.get(s)
                why.append(f'{s} stale' + (f' (last rejected: {problem})' if problem else ''))
            out.status_detail = '; '.join(why)
            return out
        self._maybe_rebuild()
        x_now = self.est.state_at(now)
        if x_now is None:
            out.status = STATUS_FAILED
            out.status_detail = 'model diverged bringing the state forward to now'
            return out
        return RolloutJob(out, x_now, u, self.model_payload, self.model_slope)

    def _maybe_rebuild(self) -> None:
        """A new model when the payload estimate (once valid) or the slope estimate moved
        beyond its threshold from the model's."""
        payload, slope = self.model_payload, self.model_slope
        est = self.est.payload_estimate
        if self.est.payload.valid and math.isfinite(est) and abs(est - payload) > \
                self.cfg.payload_rebuild_threshold:
            payload = est
        s = self.est.slope
        if math.isfinite(s) and abs(s - slope) > self.cfg.slope_rebuild_threshold:
            slope = max(-MAX_MODEL_SLOPE, min(MAX_MODEL_SLOPE, s))
        if (payload, slope) != (self.model_payload, self.model_slope):
            self.pred = self._make(payload, slope)
            self.machine = self.pred.machine
            self.est.set_machine(self.machine)
            self.model_payload, self.model_slope = payload, slope
            self.n_rebuilds += 1

    def estimate(self, now: float) -> EstimateOutcome:
        """What the estimator knows at ``now`` (a StateEstimate): STALE on the same rules as
        the predictions, DEGRADED where the machine lacks the IMU."""
        from tipover_monitor.monitor.samples import IMU

        est = self.est
        used = tuple(s for s in est.streams if s in est.t_avail)
        missing = tuple(s for s in est.streams if s not in est.t_avail)
        if est.x is None:
            return EstimateOutcome(now, ESTIMATE_NO_STATE, 'no state yet', streams_used=used,
                                   streams_missing=missing)
        stale = est.stale_streams(now, self.cfg.input_timeout)
        age = est.state_age(now)
        if stale or not age <= self.cfg.input_timeout:
            status, detail = ESTIMATE_STALE, (f'stale: {", ".join(stale)}' if stale else
                                              f'state {age:.3f} s old')
            missing = tuple(sorted(set(missing) | set(stale)))
        elif IMU not in est.streams:
            status, detail = ESTIMATE_DEGRADED, ('no imu: base from the model alone, slope '
                                                 f'assumed {est.slope:+.3f} rad')
        else:
            status, detail = ESTIMATE_OK, 'ok'
        x = est.x
        sd = est.std()
        from tipover_monitor.model.ground import load_margin

        fn_r, fn_f = est.normal_forces
        return EstimateOutcome(
            now, status, detail, state_stamp=est.stamp, q2=float(x[1]), q3=float(x[2]),
            qd1=float(x[5]), qd2=float(x[6]), qd3=float(x[7]), slope=est.slope,
            std=tuple(float(v) for v in sd[[0, 1, 2, 3, 4, 7]]), q4=float(x[3]),
            q5=float(x[4]), qd4=float(x[8]), qd5=float(x[9]), payload=est.payload_estimate,
            payload_std=est.payload.std(), fn_rear=fn_r, fn_front=fn_f,
            margin=float(load_margin(fn_r, fn_f)), streams_used=used,
            streams_missing=missing)

    def run_once(self, now: float) -> PredictionOutcome:
        """plan + compute on this process's model (what the node does each cycle)."""
        t0 = time.perf_counter()
        job = self.plan(now)
        out = job if isinstance(job, PredictionOutcome) else compute(self.pred, job, self.cfg)
        out.compute_time = time.perf_counter() - t0
        return out


def make_model_predictor(cfg: PredictorConfig, payload: float, slope: float = 0.0) -> Any:
    """The model and its look-ahead for a payload (kg) on a slope (rad), as the node builds
    them."""
    from tipover_monitor.model import load_machine
    from tipover_monitor.model.prediction import Predictor

    machine = load_machine(cfg.machine or None, payload=payload, friction=cfg.friction,
                           slope=slope)
    return Predictor(machine, horizon=cfg.horizon, dt=cfg.dt, sample_dt=cfg.sample_period)


def compute(pred: Any, job: RolloutJob, cfg: PredictorConfig) -> PredictionOutcome:
    """Nominal + stop rollout + the limit search from ``job`` on the Predictor ``pred``.

    ``pred`` must be built for ``job.model_payload`` and ``job.model_slope``. The nominal
    rollout holds the command over the horizon and the stop rollout zeroes it (the warning
    takes the worse: "if you keep this up"); when that is not clearly safe (an unload, or a min
    margin below ``what_if_margin``) the limit search (``monitor/limit_search.py``) finds the
    largest admissible command per worsening direction, the braking profile and whether the
    operator's stop needs shaping, on the model and its ensemble. A diverged model ->
    STATUS_FAILED."""
    from tipover_monitor.model import ModelDivergence

    out = job.outcome
    x0, u = job.x0, job.u          # x0: the state brought forward to the cycle stamp
    try:
        p = pred.predict(x0, u)
        min_margin, t_unload, edge = p.min_margin, p.t_unload, p.unload_edge
        t_lift, lift_edge = p.t_lift, p.lift_edge
        overturn = p.status == 'overturned'
        rear_at_risk = bool(np.nanmin(p.fn_rear) <= np.nanmin(p.fn_front))
        if cfg.stop_rollout and np.any(np.abs(u) > MOVING):
            # the operator will stop at some point: the stop transient (boom deceleration) is
            # what often tips; take the worse of hold and stop
            ps = pred.predict(x0, np.zeros(2))
            min_margin = min(min_margin, ps.min_margin)
            overturn = overturn or ps.status == 'overturned'
            if math.isfinite(ps.t_unload) and not ps.t_unload >= t_unload:
                t_unload, edge = ps.t_unload, ps.unload_edge
            if math.isfinite(ps.t_lift) and not ps.t_lift >= t_lift:
                t_lift, lift_edge = ps.t_lift, ps.lift_edge
        wis: list[WhatIfResult] = []
        search_cfg = cfg.limit_search
        if search_cfg.enabled and (math.isfinite(t_unload) or min_margin < cfg.what_if_margin):
            if math.isfinite(t_unload):
                rear_at_risk = edge == EDGE_REAR
            res = LS.search(ensemble(pred, job, cfg, rear_at_risk), x0, u, rear_at_risk,
                            1.0 / cfg.rate + search_cfg.act_latency, search_cfg)
            wis = LS.search_entries(res, u)
    except ModelDivergence as exc:
        out.status = STATUS_FAILED
        out.status_detail = f'model diverged: {exc}'
        return out
    out.status = STATUS_OK
    out.status_detail = 'overturn predicted' if overturn else p.status
    out.overturn = overturn
    out.time = p.t.tolist()
    out.normal_force_rear = p.fn_rear.tolist()
    out.normal_force_front = p.fn_front.tolist()
    out.q3 = p.x[:, 2].tolist()
    out.load_transfer_margin = np.nan_to_num(p.margin, nan=0.0).tolist()
    out.margin_now = float(p.margin[0]) if math.isfinite(p.margin[0]) else 0.0
    out.min_margin = float(min_margin)
    out.time_to_unload = float(t_unload)
    out.unload_edge = int(edge) if math.isfinite(t_unload) else EDGE_NONE
    out.time_to_lift_off = float(t_lift)
    out.lift_off_edge = int(lift_edge) if math.isfinite(t_lift) else EDGE_NONE
    zmp = p.zmp[np.isfinite(p.zmp)]
    out.zmp_min = float(zmp.min()) if zmp.size else math.nan
    out.zmp_max = float(zmp.max()) if zmp.size else math.nan
    kin = pred.machine.params.kinematics
    out.support_rear, out.support_front = -kin.br, kin.bf
    out.what_ifs = wis
    return out


_MEMBERS: OrderedDict[tuple[Any, ...], Any] = OrderedDict()
MAX_MEMBERS = 8     # ensemble models kept (a few payload grid values around the estimate)


def _member(cfg: PredictorConfig, payload: float, slope: float) -> Any:
    """The model for an ensemble payload, built once and shared by every cycle (LRU)."""
    key = (cfg.machine, cfg.friction, cfg.horizon, cfg.dt, cfg.sample_period, payload, slope)
    with _MEMBERS_LOCK:
        if key in _MEMBERS:
            _MEMBERS.move_to_end(key)
            return _MEMBERS[key]
    pred = make_model_predictor(cfg, payload, slope)
    with _MEMBERS_LOCK:
        _MEMBERS[key] = pred
        while len(_MEMBERS) > MAX_MEMBERS:
            _MEMBERS.popitem(last=False)
    return pred


_MEMBERS_LOCK = threading.Lock()


def ensemble(pred: Any, job: RolloutJob, cfg: PredictorConfig,
             rear_at_risk: bool | None = None) -> list[Any]:
    """``pred`` and, with a ``limit_search.payload_spread``, the same model with a heavier and
    a lighter payload: beyond both the model's payload and the current estimate (which differ
    until the estimate is valid, or between rebuilds) by the spread, on a grid of
    ``payload_step`` kg (built once per grid value and shared). With the edge at risk known,
    only the worse side: the heavier payload when the rear edge is at risk (the load at the
    grapple is ahead of the machine's centre in every working pose: more of it tips it
    forward), the lighter one for the front edge (``test/filter/test_search.py`` checks the
    order on rollouts)."""
    sc = cfg.limit_search
    if sc.payload_spread <= 0.0 and sc.payload_spread_min <= 0.0:
        return [pred]
    m0 = job.model_payload
    est = job.outcome.payload_estimate
    est = est if math.isfinite(est) and est >= 0.0 else m0
    lo, hi = min(m0, est), max(m0, est)
    q = sc.payload_step
    heavy = math.ceil((hi + max(sc.payload_spread * hi, sc.payload_spread_min)) / q) * q
    light = max(0.0, math.floor((lo - max(sc.payload_spread * lo, sc.payload_spread_min)) / q)
                * q)
    sides = (heavy, light) if rear_at_risk is None else (heavy,) if rear_at_risk else (light,)
    return [pred] + [_member(cfg, m, job.model_slope) for m in sides if m != m0]
