# SPDX-License-Identifier: Apache-2.0
"""The estimation report's runs: the monitor's estimator against the plant's truth, ROS-free.

One case = a scenario x a sensor profile x a plant file (how the truth machine differs from
the monitor's) x a seed. The plant (``tipover_monitor/plant``: truth machine, sensor models
with their rates, delays, noise, bias and dropouts) is stepped on a virtual clock in 10 ms
ticks; the operator's commands go to the plant and the predictor at 50 Hz; every sample
reaches the predictor's input gate and estimator at its delivery time. At 25 Hz (the
predictor's rate) the state the rollouts would start from (the estimate brought forward to
now) is compared with the truth at that instant: base pitch and heave, the rear and front
normal forces (eq. 9-10 at the estimated state), the slope, and the payload estimate.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math

import numpy as np

from tipover_monitor.monitor.codes import (
    ESTIMATE_DEGRADED,
    ESTIMATE_NO_STATE,
    ESTIMATE_OK,
    ESTIMATE_STALE,
)

ESTIMATE_NAMES = {ESTIMATE_OK: 'OK', ESTIMATE_NO_STATE: 'NO_STATE',
                  ESTIMATE_DEGRADED: 'DEGRADED', ESTIMATE_STALE: 'STALE'}

TICK = 0.01            # s, plant tick of the loop
COMMAND_PERIOD = 0.02  # s, the operator stream
EVAL_PERIOD = 0.04     # s, the predictor's 25 Hz
TAIL = 2.0             # s after the scenario


@dataclass(frozen=True)
class Case:
    scenario: str
    profile: str = 'realistic'
    plant: str = 'nominal'
    seed: int = 1
    streams: tuple[str, ...] = ()     # the estimator's streams (empty: the predictor default)
    cut: str = ''                     # a stream that stops ...
    cut_after: float = math.inf       # ... from this time (s) on
    monitor: tuple[tuple[str, object], ...] = ()   # predictor settings (ROS names) changed
    command_delay: float = 0.0        # s: the predictor takes each command this late (busy)

    @property
    def label(self) -> str:
        extra = f' / streams {"+".join(self.streams)}' if self.streams else ''
        if self.cut:
            extra += f' / {self.cut} stops at {self.cut_after:g} s'
        if self.command_delay:
            extra += f' / commands taken {1e3 * self.command_delay:.0f} ms late'
        if self.monitor:
            extra += ' / monitor ' + ', '.join(f'{k}={v}' for k, v in self.monitor)
        return f'{self.scenario} / {self.profile} / {self.plant}{extra}'


@dataclass(frozen=True)
class Series:
    """Estimate and truth at the evaluation instants (s, rad REP 103, m, N, kg)."""

    t: np.ndarray
    pitch: np.ndarray          # (n, 2): estimate, truth (REP 103: -q3, relative to the ground)
    heave: np.ndarray          # (n, 2) above each machine's undeformed spring line (q2 - x0)
    fn_rear: np.ndarray        # (n, 2)
    fn_front: np.ndarray       # (n, 2)
    slope: np.ndarray          # (n, 2) REP 103 (+ = ground falls to the front)
    payload: np.ndarray        # (n, 2)
    state_age: np.ndarray      # (n,) s
    stale: np.ndarray          # (n,) bool: no estimate to start from (NO_STATE, STALE)
    status: np.ndarray         # (n,) the StateEstimate status (monitor.codes.ESTIMATE_*)


@dataclass(frozen=True)
class Errors:
    pitch_rms_mrad: float
    pitch_max_mrad: float
    heave_rms_mm: float
    heave_max_mm: float
    fn_rear_rms_kn: float
    fn_rear_max_kn: float
    slope_err_mrad: float      # at the last estimate
    payload_err_pct: float     # at the last estimate
    payload_err_5s_pct: float
    state_age_ms: float        # mean
    stale_pct: float
    status_pct: dict[str, float] = field(default_factory=dict)  # StateEstimate status: % time


@dataclass(frozen=True)
class CaseResult:
    case: Case
    series: Series
    errors: Errors
    true_payload: float
    first_lift: float          # s, NaN if none
    rejected: dict[str, int] = field(default_factory=dict)
    wall_s: float = 0.0


def _errors(s: Series, t_first_lift: float) -> Errors:
    ok = ~s.stale
    before = ok & ((s.t < t_first_lift) if math.isfinite(t_first_lift) else True)

    def rms(a: np.ndarray, sel: np.ndarray) -> float:
        d = a[sel, 0] - a[sel, 1]
        return float(np.sqrt(np.mean(d * d))) if d.size else math.nan

    def mx(a: np.ndarray, sel: np.ndarray) -> float:
        d = np.abs(a[sel, 0] - a[sel, 1])
        return float(d.max()) if d.size else math.nan

    valid = np.flatnonzero(ok)
    i_end = int(valid[-1]) if valid.size else len(s.t) - 1     # the last estimate given
    i5 = int(np.searchsorted(s.t, 5.0))
    i5 = min(i5, len(s.t) - 1)
    true_m = s.payload[i_end, 1]
    return Errors(
        pitch_rms_mrad=1e3 * rms(s.pitch, before), pitch_max_mrad=1e3 * mx(s.pitch, before),
        heave_rms_mm=1e3 * rms(s.heave, before), heave_max_mm=1e3 * mx(s.heave, before),
        fn_rear_rms_kn=1e-3 * rms(s.fn_rear, before),
        fn_rear_max_kn=1e-3 * mx(s.fn_rear, before),
        slope_err_mrad=1e3 * float(s.slope[i_end, 0] - s.slope[i_end, 1]),
        payload_err_pct=100.0 * float(s.payload[i_end, 0] - true_m) / max(true_m, 1.0),
        payload_err_5s_pct=100.0 * float(s.payload[i5, 0] - true_m) / max(true_m, 1.0),
        state_age_ms=1e3 * float(np.nanmean(s.state_age[ok])) if ok.any() else math.nan,
        stale_pct=100.0 * float(np.mean(s.stale)),
        status_pct={ESTIMATE_NAMES[k]: 100.0 * float(np.mean(s.status == k))
                    for k in sorted(set(s.status.tolist()))})


def run_case(case: Case, predictor_settings: object | None = None) -> CaseResult:
    """Run one case (see the module docstring)."""
    import time

    from tipover_monitor.model.ground import FN_F, FN_R, N_GA, ground_forces
    from tipover_monitor.model.scenario import load_scenario
    from tipover_monitor.monitor.codes import STATUS_OK
    from tipover_monitor.monitor.config import PredictorConfig
    from tipover_monitor.monitor.outcomes import RolloutJob
    from tipover_monitor.monitor.predictor_cycle import PredictorCycle
    from tipover_monitor.plant.build import build_simulation
    from tipover_monitor.plant.config import SimulatorConfig
    from tipover_monitor.plant.simulation import TRUTH
    from tipover_monitor.plant.truth import Truth
    from tipover_monitor.settings.schema import with_values

    t_wall = time.perf_counter()
    scen = load_scenario(case.scenario)
    sim, setup = build_simulation(SimulatorConfig(
        scenario=case.scenario, sensor_profile=case.profile, plant=case.plant,
        seed=case.seed))
    cfg = predictor_settings if isinstance(predictor_settings, PredictorConfig) else \
        PredictorConfig()
    changes: dict[str, object] = dict(case.monitor)
    if case.streams:
        changes['estimator.streams'] = case.streams
    if changes:
        cfg = with_values(cfg, changes, where=case.label)
    cyc = PredictorCycle(cfg)
    # heave is compared above each machine's spring line: a plant whose spring-top height x0
    # is not the model's stands that much higher or lower with the same deflection
    x0_plant = float(setup.machine.params.kinematics.x0)
    status: list[int] = []
    truth: dict[int, Truth] = {}
    rows: list[tuple[float, ...]] = []
    stale: list[bool] = []
    g = np.empty(N_GA)
    t_end = scen.duration + TAIL
    n_ticks = int(round(t_end / TICK))
    every_cmd = int(round(COMMAND_PERIOD / TICK))
    every_eval = int(round(EVAL_PERIOD / TICK))
    t_first_lift = math.nan
    sent: list[tuple[float, float, float]] = []       # commands on their way to the predictor
    for k in range(n_ticks + 1):
        t = k * TICK
        if k % every_cmd == 0:
            u = scen.profile.at(t) if t <= scen.duration else (0.0, 0.0)
            b, s_ = float(u[0]), float(u[1])
            sim.command(b, s_, t)
            sent.append((t, b, s_))
        while sent and sent[0][0] + case.command_delay <= t + 1e-9:
            t_sent, b, s_ = sent.pop(0)
            cyc.set_command(b, s_, int(round(t_sent * 1e9)), t)
        sim.advance(t, t)
        for d in sim.due(t):
            if d.stream == TRUTH:
                assert isinstance(d.sample, Truth)
                truth[int(round(d.t / TICK))] = d.sample
                if not math.isfinite(t_first_lift) and (d.sample.lift_rear > 0.0
                                                        or d.sample.lift_front > 0.0):
                    t_first_lift = d.t
            elif not (d.stream == case.cut and d.t >= case.cut_after):
                cyc.add_sample(d.sample, d.t)
        if k % every_eval or k * TICK < 0.5:
            continue
        tr = truth.get(k)
        if tr is None:
            continue
        e_status = cyc.estimate(t).status
        status.append(e_status)
        job = cyc.plan(t)
        true = (tr.pitch, tr.heave - x0_plant, tr.normal_force_rear, tr.normal_force_front,
                tr.ground_slope, tr.payload)
        if (e_status in (ESTIMATE_NO_STATE, ESTIMATE_STALE) or not isinstance(job, RolloutJob)
                or job.outcome.status != STATUS_OK):
            stale.append(True)
            rows.append((t, *(math.nan,) * 6, *true, cyc.est.state_age(t)))
            continue
        x = job.x0
        ground_forces(x[0:5], x[5:10], x[10], x[11], cyc.pred.machine.P, g)
        stale.append(False)
        est = (-x[2], x[1] - cyc.machine.params.kinematics.x0, g[FN_R], g[FN_F],
               -cyc.est.slope, cyc.est.payload_estimate)
        rows.append((t, *est, *true, cyc.est.state_age(t)))
    a = np.array(rows, dtype=float)
    series = Series(t=a[:, 0], pitch=a[:, [1, 7]], heave=a[:, [2, 8]], fn_rear=a[:, [3, 9]],
                    fn_front=a[:, [4, 10]], slope=a[:, [5, 11]], payload=a[:, [6, 12]],
                    state_age=a[:, 13], stale=np.array(stale, dtype=bool),
                    status=np.array(status, dtype=int))
    return CaseResult(case, series, _errors(series, t_first_lift), float(setup.payload),
                      t_first_lift, dict(cyc.gate.counts()), time.perf_counter() - t_wall)
