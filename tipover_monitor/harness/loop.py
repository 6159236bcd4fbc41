# SPDX-License-Identifier: Apache-2.0
"""The closed loop on a virtual clock, in one process and deterministic.

* plant (:mod:`tipover_monitor.harness.plants`): by default the truth model
  (:class:`tipover_monitor.plant.tick.Plant` at ``plant_dt``), one tick per ``1 / sample_rate``
  s under the command it holds (zero once older than its timeout), the sample source's samples
  (stamped at the tick) reaching the predictor ``sensor_latency`` s later; or the plant
  package's simulation (truth machine, sensor models with their own delays, noise and
  dropouts; ``plant=SimulatedPlant(SimulatorConfig(...))``), as the simulator node steps it;
* operator: the scenario's valve profile at ``command_rate`` Hz from ``lead_in`` s on (the
  scenario player), for the profile's duration + ``tail``; with the limiter its commands go
  through :class:`~tipover_monitor.monitor.limiter.CommandLimiter`, whose output reaches the
  plant and the predictor ``command_latency`` s later;
* predictor: :class:`~tipover_monitor.monitor.predictor_cycle.PredictorCycle` scheduled as the
  node (and ``bag/analyze.OfflinePredictor``) schedules it: the rate timer from the first
  input, a cycle right after a changed command (or ``min_period`` after the last one); its
  prediction reaches the warning ``compute_latency`` s after the cycle stamp;
* warning: :class:`~tipover_monitor.monitor.warning_cycle.WarningCycle` on each prediction and
  on its rate timer; its limits reach the limiter ``limits_latency`` s later, through the same
  contract check as the limiter node (``conversions.outcomes``).

Events at the same instant run in a fixed order (deliveries first, then plant, operator,
predictor, warning), so two runs of one configuration give the same numbers.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
import heapq
import math
import time
from types import SimpleNamespace
from typing import Any

import numpy as np

from tipover_monitor.harness.plants import ModelPlant, SimulatedPlant
from tipover_monitor.harness.result import RunResult
from tipover_monitor.harness.sources import PERFECT_STREAMS, SampleSource, perfect_samples
from tipover_monitor.monitor.config import PredictorConfig, WarningConfig
from tipover_monitor.monitor.limiter import CommandLimiter, LimiterConfig
from tipover_monitor.monitor.outcomes import PredictionOutcome, RiskOutcome
from tipover_monitor.monitor.predictor_cycle import PredictorCycle
from tipover_monitor.monitor.warning_cycle import WarningCycle
from tipover_monitor.settings.schema import Settings, setting

# event priorities within one instant
_DELIVER, _PLANT, _OPERATOR, _PRED_TIMER, _PRED_PENDING, _WARN_TIMER = range(6)


@dataclass(frozen=True)
class LoopTiming(Settings):
    """Rates and latencies of the closed loop (the defaults are the nodes' over local DDS)."""

    sample_rate: float = setting(100.0, unit='Hz', lo=10.0, hi=1000.0,
                                 description='Plant tick and sensor sample rate (simulator)')
    plant_dt: float = setting(1e-3, unit='s', lo=1e-4, hi=5e-3,
                              description='Truth model step (simulator)')
    command_rate: float = setting(50.0, unit='Hz', lo=1.0, hi=500.0,
                                  description='Operator command rate (scenario player)')
    command_timeout: float = setting(0.25, unit='s', lo=0.01, hi=5.0,
                                     description='Plant: a command older than this is zero')
    lead_in: float = setting(1.0, unit='s', lo=0.0, hi=60.0,
                             description='Time before the operator profile starts')
    tail: float = setting(1.5, unit='s', lo=0.0, hi=60.0,
                          description='Operator keeps sending (zero) commands this long after '
                          'the profile (scenario player tail)')
    sensor_latency: float = setting(1e-3, unit='s', lo=0.0, hi=1.0,
                                    description='Plant tick -> sample at the predictor')
    command_latency: float = setting(1e-3, unit='s', lo=0.0, hi=1.0,
                                     description='Operator/limiter -> plant and predictor')
    compute_latency: float = setting(0.01, unit='s', lo=0.0, hi=1.0,
                                     description='Predictor cycle stamp -> prediction at the '
                                     'warning (compute time + transport)')
    limits_latency: float = setting(2e-3, unit='s', lo=0.0, hi=1.0,
                                    description='Warning output -> limits at the limiter')



def _limits_msg(r: RiskOutcome) -> Any:
    """The CommandLimits the warning node would publish for ``r`` (fields only)."""
    from tipover_monitor.conversions.outcomes import fill_limits

    msg = SimpleNamespace(header=SimpleNamespace(stamp=SimpleNamespace(sec=0, nanosec=0),
                                                 frame_id=''))
    return fill_limits(msg, r, '')


class ClosedLoop:
    """One run; :meth:`run` returns the :class:`RunResult`."""

    def __init__(self, scenario: Any, *, limiter: bool,
                 predictor: PredictorConfig | None = None,
                 warning: WarningConfig | None = None,
                 limiter_cfg: LimiterConfig | None = None,
                 timing: LoopTiming | None = None,
                 plant_machine: Any = None,
                 samples: SampleSource = perfect_samples,
                 plant: SimulatedPlant | None = None) -> None:
        """``plant``: the plant package's simulation (its sensor streams; the predictor's
        default settings then match them); else the truth model ``plant_machine`` (default:
        the monitor's machine with the scenario's payload and friction) with ``samples``."""
        from tipover_monitor.model import load_machine
        from tipover_monitor.model.scenario import load_scenario

        self.scen = load_scenario(scenario) if isinstance(scenario, str) else scenario
        self.timing = tm = timing or LoopTiming()
        self.plant: ModelPlant | SimulatedPlant
        if plant is not None:
            self.plant = plant
            self.pcfg = predictor or PredictorConfig()
        else:
            machine = plant_machine or load_machine(
                payload=self.scen.payload, friction=self.scen.friction or 'nominal')
            self.plant = ModelPlant(machine, self.scen.q4, self.scen.q5, plant_dt=tm.plant_dt,
                                    sample_rate=tm.sample_rate,
                                    command_timeout=tm.command_timeout,
                                    sensor_latency=tm.sensor_latency, samples=samples)
            self.pcfg = predictor or perfect_sensor_config()
        self.cycle = PredictorCycle(self.pcfg)
        self.warn = WarningCycle(warning or WarningConfig())
        self.limiter = CommandLimiter(limiter_cfg or LimiterConfig()) if limiter else None
        self._q: list[tuple[float, int, int, str, Any]] = []
        self._seq = 0

    # --- event queue ----------------------------------------------------------------------
    def _push(self, t: float, prio: int, kind: str, payload: Any = None) -> None:
        self._seq += 1
        heapq.heappush(self._q, (t, prio, self._seq, kind, payload))

    def run(self) -> RunResult:  # noqa: C901
        tm, scen = self.timing, self.scen
        t_start = tm.lead_in
        t_op_end = t_start + scen.duration + tm.tail
        t_end = t_op_end + tm.command_timeout + 0.05
        tick = 1.0 / tm.sample_rate
        n_ticks = int(math.ceil(t_end / tick))
        rows: list[tuple[float, ...]] = []
        risk: list[tuple[float, int, float, tuple[float, float, float, float], bool]] = []
        risk_in: list[tuple[float, ...]] = []
        compute: list[float] = []
        compute_cpu: list[float] = []
        losses: list[float] = []
        op_u = np.zeros(2)
        pred_first: float | None = None
        pred_k = 1
        pred_period = 1.0 / self.pcfg.rate
        warn_period = 1.0 / self.warn.cfg.rate
        k0 = self.plant.first_tick
        for k in range(k0, n_ticks + k0):
            self._push(k * tick, _PLANT, 'tick', k - k0)
        n_cmd = int(math.floor((t_op_end - t_start) * tm.command_rate + 1e-9)) + 1
        for j in range(n_cmd):
            self._push(t_start + j / tm.command_rate, _OPERATOR, 'operator', j)
        self._push(warn_period, _WARN_TIMER, 'warn_timer', 1)
        wall0 = time.perf_counter()
        cycle, plant = self.cycle, self.plant

        def predict(now: float) -> None:
            c0 = time.thread_time()
            out = cycle.run_once(now)
            compute.append(out.compute_time)
            compute_cpu.append(time.thread_time() - c0)
            self._push(now + tm.compute_latency, _DELIVER, 'prediction', out)

        def warned(r: RiskOutcome) -> None:
            lim = r.limits
            risk.append((r.stamp, r.level, r.min_margin_predicted,
                         (lim.lo[0], lim.hi[0], lim.lo[1], lim.hi[1]),
                         lim.no_safe_stop))
            p = self.warn.last_pred
            risk_in.append((r.stamp, r.level, r.margin_now, r.min_margin_predicted,
                            r.time_to_unload, float(p is not None and p.overturn),
                            p.payload_estimate if p is not None else math.nan,
                            r.min_margin_hold))
            if self.limiter is not None:
                self._push(r.stamp + tm.limits_latency, _DELIVER, 'limits', _limits_msg(r))

        def to_predictor_timers(now: float) -> None:
            """The predictor node's timers up to ``now`` (rate timer, held-back commands)."""
            nonlocal pred_k
            assert pred_first is not None
            while True:
                t_tick = pred_first + pred_k * pred_period
                t_pend = cycle.pending_time()
                if min(t_tick, t_pend) > now:
                    return
                if t_pend <= t_tick:
                    predict(t_pend)
                else:
                    if cycle.timer_due(t_tick):
                        predict(t_tick)
                    pred_k += 1

        def predictor_input(now: float) -> None:
            nonlocal pred_first
            if pred_first is None:
                pred_first = now
            to_predictor_timers(now)

        while self._q:
            now, _, _, kind, payload = heapq.heappop(self._q)
            if now > t_end:
                break
            if kind == 'tick':
                new_rows, deliveries, stopped = plant.tick(now)
                rows.extend((*r[:7], op_u[0], op_u[1], r[7]) for r in new_rows)
                if stopped:
                    break
                for t_rx, s in deliveries:
                    self._push(t_rx, _DELIVER, 'sample', s)
            elif kind == 'operator':
                tp = now - t_start
                op_u = scen.profile.at(tp) if tp <= scen.duration else np.zeros(2)
                raw = (float(op_u[0]), float(op_u[1]))
                out = raw if self.limiter is None else self.limiter.apply(raw, now)[0]
                self._push(now + tm.command_latency, _DELIVER, 'command', out)
            elif kind == 'command':
                plant.command(payload[0], payload[1], now)
                predictor_input(now)
                if cycle.set_command(payload[0], payload[1], int(now * 1e9), now):
                    predict(now)
            elif kind == 'sample':
                predictor_input(now)
                n_lost = cycle.est.n_lost
                cycle.add_sample(payload, now)
                if cycle.est.n_lost > n_lost:
                    losses.append(now)
            elif kind == 'prediction':
                warned(self.warn.on_prediction(payload, now))
            elif kind == 'warn_timer':
                to_predictor_timers(now) if pred_first is not None else None
                warned(self.warn.on_timer(now))
                self._push((payload + 1) * warn_period, _WARN_TIMER, 'warn_timer', payload + 1)
            elif kind == 'limits':
                from tipover_monitor.conversions.outcomes import limits_from_msg, limits_problem

                problem = limits_problem(payload)
                assert self.limiter is not None
                self.limiter.on_limits(None if problem else limits_from_msg(payload), problem,
                                       now)
        a = np.array(rows, dtype=float).reshape(-1, 10)
        dt_p = 0.01
        prof = sum(float(np.abs(scen.profile.at(t)).sum())
                   for t in np.arange(0.0, scen.duration, dt_p)) * dt_p
        rk = np.array([r[:3] for r in risk]) if risk else np.zeros((0, 3))
        return RunResult(
            scenario=scen.name, limiter=self.limiter is not None, t_start=t_start,
            duration=scen.duration, t=a[:, 0], fn_rear=a[:, 1], fn_front=a[:, 2],
            lift_rear=a[:, 3], lift_front=a[:, 4], u_applied=a[:, 5:7],
            u_operator=a[:, 7:9], status=a[:, 9].astype(int), profile_abs=prof,
            risk_t=rk[:, 0], risk_level=rk[:, 1].astype(int), risk_margin=rk[:, 2],
            limits=np.array([r[3] for r in risk]).reshape(-1, 4),
            no_safe_stop=np.array([r[4] for r in risk], bool),
            risk_inputs=np.array(risk_in, dtype=float).reshape(-1, 8),
            compute_s=np.array(compute), compute_cpu_s=np.array(compute_cpu),
            state_losses=np.array(losses), skid_resets=cycle.est.n_skid_resets,
            wall_s=time.perf_counter() - wall0)


def perfect_sensor_config(cfg: PredictorConfig | None = None) -> PredictorConfig:
    """The predictor's settings with the estimator on the streams of :func:`perfect_samples`
    (the node's default is a real machine's: joints, IMU, pressures, no odometry)."""
    cfg = cfg or PredictorConfig()
    return replace(cfg, estimator=replace(cfg.estimator, streams=PERFECT_STREAMS))


def run_closed_loop(scenario: Any, limiter: bool = False, **kw: Any) -> RunResult:
    """One closed-loop run of ``scenario`` (a name, a path, or a loaded Scenario); keyword
    arguments as :class:`ClosedLoop`."""
    return ClosedLoop(scenario, limiter=limiter, **kw).run()


__all__ = ['ClosedLoop', 'LoopTiming', 'PredictionOutcome', 'run_closed_loop']
