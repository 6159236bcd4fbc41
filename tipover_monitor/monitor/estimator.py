# SPDX-License-Identifier: Apache-2.0
"""State estimate from what a real machine measures, each sample used at its own stamp.

Inputs (``monitor/samples.py``, after the input gate): joint angles (and, if the controller
sends them, rates), a base IMU, the cylinder chamber pressures (spool positions where the
machine has them), odometry where it has RTK, and the valve commands.

* **Order.** Samples are buffered per stream and processed in stamp order up to the *release
  time*: the latest stamp every configured stream has reached (each stream is in order, the
  gate guarantees it), so a sample that arrives late because its stream is slow is never
  skipped. The estimate therefore lags ``now`` by the slowest stream's period + latency; at
  prediction time :meth:`StateEstimator.state_at` brings it forward to ``now`` through the model
  under the commands received since (latency compensation).
* **Arm.** A constant-acceleration Kalman filter per joint on the measured angles (and rates)
  gives q4, q5, their rates and accelerations at any sample time; a joint held against its end
  stop is left to the model's stop, and one at rest behind a closed valve or at relief in its
  stop is held by its cylinder (``monitor/arm_hold.py``: not by the pressures it reads).
* **Base.** Heave, pitch, skid velocity, the ground slope and the gyro bias come from a Kalman
  filter (``model/base_observer.py``) whose process model is the full model itself (eq. 4 with the
  ground forces of eq. 9-17 and the hydraulics), driven by the measured arm and pressures: the
  base moves as the model says the measured loads move it, and the IMU (rate, specific force,
  orientation) corrects it. Without an IMU the model alone carries the base (DEGRADED).
  Where the tracker's arm rates replace the model's, the base rates keep the base rows of the
  generalized momentum M qd (``kalman.write_arm_conserving``).
* **Hidden states.** The LuGre bristles follow the estimated slip velocities through the
  model's eq. (13)-(14); the spools follow the commands through the valve lag (or the measured
  spool positions); the pressures are the measured ones, the model's in between.
* **Payload** from the pressures (``model/estimation.PayloadEstimator``), gated.

The state represents the release time ``stamp``; its age is ``now - stamp``.
"""

from __future__ import annotations

from collections import deque
import heapq
import math

import numpy as np

from tipover_monitor.model import base_observer as BO
from tipover_monitor.model import kalman as KF
from tipover_monitor.model import packing as K
from tipover_monitor.model.estimation import PayloadEstimator, joint_torques_from_pressures
from tipover_monitor.model.ground import FN_F, FN_R, N_GA, ground_forces
from tipover_monitor.model.machine import Machine
from tipover_monitor.model.rhs import AUX_G, N_AUX
from tipover_monitor.monitor import arm_hold as AH
from tipover_monitor.monitor import plausibility as PL
from tipover_monitor.monitor.command_history import CommandHistory
from tipover_monitor.monitor.estimator_config import EstimatorConfig
from tipover_monitor.monitor.estimator_init import initial_state, rest_base
from tipover_monitor.monitor.rest_relock import REST_SHARE, RestWatch
from tipover_monitor.monitor.samples import (
    IMU,
    HydraulicSample,
    ImuSample,
    JointSample,
    OdomSample,
    Sample,
    pitch_of_quaternion,
    stream_of,
)

BRISTLE_PSD = 1e-9       # m^2/s: the LuGre bristle model is the model's
PAYLOAD_PERIOD = 0.0195  # s: the payload regression takes a pressure sample at most this often
SLOPE_CONTACT = 0.05    # each edge's share of the normal load for the IMU to move the slope
IMU_ROWS = np.array([BO.Z_GYRO, BO.Z_FX, BO.Z_FZ])
IMU_ROWS_PITCH = np.array([BO.Z_GYRO, BO.Z_FX, BO.Z_FZ, BO.Z_PITCH])
ODOM_VAR = np.array([1e-6, 1e-6, 1e-4, 1e-4, 1e-4])   # heave, pitch, their rates and skid's
INITIAL_STD = np.array([0.01, 0.01, 0.02, 0.02, 0.02, 1e-3, 1e-3, 0.15, 0.01])  # s at start (BO)


class StateEstimator:
    def __init__(self, machine: Machine, payload_prior: float, cfg: EstimatorConfig,
                 command_timeout: float = 0.25) -> None:
        self.cfg = cfg
        self.machine = machine
        self.P = machine.P.copy()
        self.payload = PayloadEstimator(machine, prior=payload_prior,
                                        time_constant=cfg.payload_time_constant)
        self.streams = tuple(cfg.streams)
        self.pending: dict[str, deque[Sample]] = {s: deque() for s in self.streams}
        self.t_avail: dict[str, float] = {}
        self.rx: dict[str, float] = {}
        self.x: np.ndarray | None = None
        self.stamp = math.nan
        self.s = np.zeros(BO.N_S)
        self.Pc = np.diag(INITIAL_STD ** 2)
        self.js = np.zeros((2, 3))
        self.Jp = np.zeros((2, 3, 3))
        self.commands = CommandHistory(command_timeout)
        self.aux = np.zeros(N_AUX)
        self._qdd = np.zeros(5)
        self._J = np.zeros((BO.N_DYN, BO.N_JAC))
        self._scratch = BO.make_scratch()
        from tipover_monitor.monitor.gate import stroke_limits

        self.strokes = np.array(stroke_limits(machine), dtype=float)   # (2, 2) rad
        self.z_max = float(machine.P[K.MUS] / machine.P[K.SIG0])
        self.max_heave = float(machine.P[K.X0] + max(machine.P[K.BR], machine.P[K.BF]))
        self._g = float(machine.P[K.GRAV])
        self.q_diag = np.zeros(BO.N_S)
        self.apply(cfg)
        self._t_payload = math.nan
        self.n_fused = self.n_imu = self.n_outliers = self.n_diverged = 0
        self.n_lost = self.n_skid_resets = 0
        self.rest = RestWatch()         # re-locks a model left on one edge at rest
        self.hold = AH.ArmHold()        # joints their cylinders or stops hold at rest
        self.lost = ''                  # why the last state was dropped
        self.last_nis = math.nan
        self._fn = np.empty(N_GA)

    # --- configuration --------------------------------------------------------------------
    def apply(self, cfg: EstimatorConfig) -> None:
        """New settings (the read-only ones, streams among them, are unchanged)."""
        self.cfg = cfg
        self.q_diag[:] = (0.0, 0.0, cfg.base_accel_psd, cfg.base_accel_psd,
                          cfg.base_accel_psd * 4.0, BRISTLE_PSD, BRISTLE_PSD, cfg.slope_psd,
                          cfg.gyro_bias_psd)
        if IMU not in cfg.streams:          # nothing observes the slope and the gyro bias
            self.q_diag[BO.S_SLOPE] = self.q_diag[BO.S_BG] = 0.0

    def set_machine(self, machine: Machine) -> None:
        """The model was rebuilt (a new payload estimate): run the filter on it from now."""
        self.machine = machine
        self.P = machine.P.copy()
        BO.set_slope(self.P, self.slope)

    # --- inputs ---------------------------------------------------------------------------
    def add_command(self, t: float, boom: float, stick: float) -> None:
        self.commands.add(t, boom, stick)

    @property
    def command_timeout(self) -> float:
        return self.commands.timeout

    @command_timeout.setter
    def command_timeout(self, value: float) -> None:
        self.commands.timeout = value

    def command_table(self, t0: float, t1: float) -> tuple[np.ndarray, np.ndarray]:
        return self.commands.table(t0, t1)

    def add(self, sample: Sample, now: float) -> bool:
        """Buffer one accepted sample; process what can be released. True if the state moved."""
        stream = stream_of(sample)
        if stream not in self.pending:
            return False                 # a stream this machine is not configured with
        self.pending[stream].append(sample)
        self.t_avail[stream] = sample.stamp
        self.rx[stream] = now
        return self._release()

    def _release(self) -> bool:
        if len(self.t_avail) < len(self.streams):
            return False
        t_rel = min(self.t_avail.values())
        if self.x is None:
            self._initialize(t_rel)
            return self.x is not None
        heap: list[tuple[float, int, Sample]] = []
        for i, q in enumerate(self.pending.values()):
            while q and q[0].stamp <= t_rel:
                s = q.popleft()
                heapq.heappush(heap, (s.stamp, i, s))
        moved = False
        while heap:
            _, _, s = heapq.heappop(heap)
            if s.stamp < self.stamp:
                continue                    # before the state (an initialization leftover)
            try:
                self._advance(s.stamp)
                self._use(s)
                self._constrain()
                problem = self._unphysical()
            except (np.linalg.LinAlgError, ValueError, ZeroDivisionError) as exc:
                problem = f'numerical failure: {exc}'
            if problem is not None:
                self._lose(problem)
                return True
            moved = True
        if moved:
            self.n_fused += 1
        return moved

    def _constrain(self) -> None:
        """Joints their cylinders hold, held (``arm_hold``), once the payload estimate was valid:
        the hold balances the model's gravity, and the prior's (3000 kg for 5000) put up to
        12 kN on the wrong edge; a runaway skid rate back to rest (``plausibility``)."""
        assert self.x is not None
        if self.payload.known:
            self.hold.apply(self.stamp, self.P, self.x, self.js, self.strokes,
                            self.cfg.hold_rate, self.cfg.hold_stop_zone)
        self.n_skid_resets += PL.bound_skid(self.x, self.s, self.Pc, INITIAL_STD[BO.S_QD1])

    def _unphysical(self) -> str | None:
        assert self.x is not None
        return PL.state_problem(self.x, self.Pc, self.max_heave)

    def _lose(self, why: str) -> None:
        """Drop the state: the next release initializes a new one (STALE until then)."""
        self.n_lost += 1
        self.lost = f'{why} at {self.stamp:.3f} s'
        self.x = None
        self.stamp = math.nan

    # --- the filter -----------------------------------------------------------------------
    def _latest(self, stream: str, t: float) -> Sample | None:
        got = None
        for s in self.pending.get(stream, ()):
            if s.stamp <= t:
                got = s
        return got

    def _initialize(self, t: float) -> None:
        """The first state, from the latest samples up to ``t`` (``initial_state``)."""
        latest = {st: self._latest(st, t) for st in self.streams}
        imus = [m for m in self.pending.get(IMU, ()) if isinstance(m, ImuSample)]
        got = initial_state(self.machine, latest, imus, self.cfg.assumed_slope)
        if got is None:
            return                          # the pose cannot stand statically: wait
        x, slope = got
        self.s[:] = 0.0
        self.hold.restart()
        self._set_base(x, slope)
        for j in range(2):
            self.js[j] = (x[3 + j], x[8 + j], 0.0)
            self.Jp[j] = np.diag([self.cfg.joint_noise ** 2, self.cfg.joint_rate_noise ** 2,
                                  1.0])
        self.x = x
        self.stamp = t
        for qd in self.pending.values():
            while qd and qd[0].stamp <= t:
                qd.popleft()
        BO.base_jacobian(self.x, np.zeros(2), self.P, self._qdd, self._J, self.aux)

    def _advance(self, t: float) -> None:
        """Model and covariance from the state's time to ``t``."""
        assert self.x is not None
        if t <= self.stamp:
            return
        ut, uv = self.command_table(self.stamp, t)
        x = self.x.copy()
        s = self.s.copy()
        if BO.advance(x, s, self.Pc, self._J, self._qdd, self.aux, self.stamp, t, ut, uv,
                      self.P, self.cfg.model_step, self.q_diag, self._scratch):
            self.x, self.s = x, s
        else:
            self.n_diverged += 1            # keep the last good state; it will age into STALE
        KF.joint_predict(self.js, self.Jp, t - self.stamp, self.cfg.jerk_psd)
        self._write_arm()
        self.stamp = t

    def _write_arm(self) -> None:
        """The arm tracker's angles and rates into x, the base's momentum kept and the stops
        respected (``kalman.write_arm_conserving``)."""
        assert self.x is not None
        KF.write_arm_conserving(self.js, self.x, self.strokes, self.P)
        BO.read_base(self.x, self.s)

    def _use(self, s: Sample) -> None:
        assert self.x is not None
        if isinstance(s, JointSample):
            has_qd = s.qd is not None
            qd = np.array(s.qd) if s.qd is not None else np.zeros(2)
            KF.joint_update(self.js, self.Jp, np.array(s.q), qd, has_qd,
                            self.cfg.joint_noise ** 2, self.cfg.joint_rate_noise ** 2)
            self._write_arm()
        elif isinstance(s, HydraulicSample):
            self.x[14:18] = s.pressures
            if s.spool is not None:
                self.x[12:14] = s.spool
            self._update_payload()
        elif isinstance(s, ImuSample):
            self._update_imu(s)
        elif isinstance(s, OdomSample):
            self._update_odom(s)

    def _update_payload(self) -> None:
        """One least-squares sample at a pressure sample: the measured joint torques against
        the model's inverse dynamics at the estimated q, qd and the tracker's qdd, the base at
        rest (its accelerations are the least certain part: with the realistic profile they
        pulled the pick-and-place estimate from 5000 to 3900 kg)."""
        assert self.x is not None
        dt = self.stamp - self._t_payload if math.isfinite(self._t_payload) else 0.0
        if 0.0 < dt < PAYLOAD_PERIOD:
            return                          # 50 Hz is plenty for a 3 s least squares
        self._t_payload = self.stamp
        if not 0.0 < dt < 0.5:
            return
        q, qd = self.x[0:5], self.x[5:10]
        qdd = np.zeros(5)
        qdd[3], qdd[4] = self.js[0, 2], self.js[1, 2]
        tau = joint_torques_from_pressures(self.machine, q, qd, self.x[14:18])
        self.payload.update(q, qd, qdd, tau, dt)

    def _update_imu(self, m: ImuSample) -> None:
        assert self.x is not None
        cfg = self.cfg
        z = [m.angular_velocity[1], m.linear_acceleration[0], m.linear_acceleration[2]]
        ground_forces(self.x[0:5], self.x[5:10], self.x[10], self.x[11], self.P, self._fn)
        f_r, f_f = self._fn[FN_R], self._fn[FN_F]
        bearing = min(f_r, f_f) > SLOPE_CONTACT * (f_r + f_f)
        # the sensor's variance (the message's, else the configured one) plus what the model
        # misses of each quantity (EstimatorConfig.accel_model_error_x: the skid along x)
        acc = m.linear_acceleration_var or cfg.accel_noise ** 2
        var = [(m.angular_velocity_var or cfg.gyro_noise ** 2) + cfg.gyro_model_error ** 2,
               acc + cfg.accel_model_error_x ** 2, acc + cfg.accel_model_error_z ** 2]
        rows = IMU_ROWS
        if m.orientation is not None and cfg.use_imu_orientation:
            z.append(pitch_of_quaternion(*m.orientation))
            var.append(m.orientation_var or cfg.orientation_noise ** 2)
            rows = IMU_ROWS_PITCH
        nis = BO.imu_update(self.x, self.s, self.Pc, self._J, self._qdd, np.array(z), rows,
                            np.array(var), cfg.imu_position[0], cfg.imu_position[1],
                            self._g, cfg.gate_nis,
                            BO.ALL_STATES if bearing else BO.BASE_STATES,
                            cfg.inflated_step_heave, cfg.inflated_step_pitch)
        BO.clamp_bristles(self.s, self.x, self.z_max)
        self.last_nis = nis
        self.n_imu += 1
        self.n_outliers += int(not nis <= cfg.gate_nis)
        ground_forces(self.x[0:5], self.x[5:10], self.x[10], self.x[11], self.P, self._fn)
        on_edge = min(self._fn[FN_R], self._fn[FN_F]) <= REST_SHARE * sum(self._fn[[FN_R, FN_F]])
        got = self.rest.observe(m.stamp, z[0] - self.s[BO.S_BG], z[1], z[2],
                                (self.js[0, 1], self.js[1, 1]), on_edge)
        if got is not None:
            self._relock(got)

    def _relock(self, fxz: tuple[float, float]) -> None:
        """The base settled anew on the slope the still IMU's gravity implies
        (``monitor/rest_relock.py``); unchanged where the pose cannot stand on both edges."""
        assert self.x is not None
        got = rest_base(self.machine, float(self.x[3]), float(self.x[4]), float(self.x[0]),
                        fxz, self.cfg.assumed_slope)
        if got is not None:
            self.x[0:3], self.x[5:8], self.x[10:12] = got[0][0:3], 0.0, got[1]
            self._set_base(self.x, got[2], bias_var=self.Pc[BO.S_BG, BO.S_BG])
            self.rest.n_relocks += 1

    def _set_base(self, x: np.ndarray, slope: float, bias_var: float | None = None) -> None:
        """The base filter from x on ``slope``, initial covariance (``bias_var``: the bias's)."""
        BO.read_base(x, self.s)
        self.s[BO.S_SLOPE] = slope
        std = INITIAL_STD.copy()
        if IMU not in self.streams:
            std[BO.S_SLOPE] = std[BO.S_BG] = 0.0
        self.Pc = np.diag(std ** 2)
        if bias_var is not None:
            self.Pc[BO.S_BG, BO.S_BG] = bias_var
        BO.set_slope(self.P, slope)

    def _update_odom(self, m: OdomSample) -> None:
        assert self.x is not None
        KF.odom_update(self.s, self.Pc, np.array([m.q[1], m.q[2], *m.qd]), ODOM_VAR)
        BO.clamp_bristles(self.s, self.x, self.z_max)

    # --- outputs --------------------------------------------------------------------------
    def state_at(self, now: float) -> np.ndarray | None:
        """The 18-state brought forward from ``stamp`` to ``now`` through the model under the
        commands received since; None without a state or if the model fails."""
        if self.x is None:
            return None
        x = self.x.copy()
        if now > self.stamp:
            ut, uv = self.command_table(self.stamp, now)
            if not BO.propagate(x, self.stamp, now, ut, uv, self.P, self.cfg.model_step):
                return None
        return x

    def state_age(self, now: float) -> float:
        """now minus the sample time the state represents; inf without a state."""
        return now - self.stamp if self.x is not None else math.inf

    def stale_streams(self, now: float, timeout: float) -> list[str]:
        """Configured streams with no accepted sample within ``timeout`` (by receive time) or
        whose latest sample is older than ``timeout`` (by stamp)."""
        return [s for s in self.streams if s not in self.t_avail
                or now - self.rx[s] > timeout or now - self.t_avail[s] > timeout]

    def missing_streams(self) -> list[str]:
        return [s for s in self.streams if s not in self.t_avail]

    def std(self) -> np.ndarray:
        """Standard deviations of the base filter state (N_S,)."""
        return np.sqrt(np.maximum(np.diag(self.Pc), 0.0))

    @property
    def slope(self) -> float:
        return float(self.s[BO.S_SLOPE])

    @property
    def normal_forces(self) -> tuple[float, float]:
        return float(self.aux[AUX_G + FN_R]), float(self.aux[AUX_G + FN_F])

    @property
    def payload_estimate(self) -> float:
        return self.payload.estimate
