# SPDX-License-Identifier: Apache-2.0
"""predictor: state estimate from the published measurements only, model rollouts ahead.

Subscribes ``joint_states``, ``base_odom``, ``hydraulic_state`` (sensor QoS) and ``valve_cmd``;
publishes ``tipover/prediction`` (tipover_msgs/StabilityPrediction) at ``rate`` Hz and, rate
permitting (``min_period``), right after a new valve command. What-if variants (the commanded
direction of each moving actuator scaled by ``what_if_scales``) only run when the nominal
rollout is not clearly safe. The payload is estimated from the pressures; the model is rebuilt
when the estimate moves by more than ``payload_rebuild_threshold``.
"""

from __future__ import annotations

import math
import time

import numpy as np

from tipover_monitor import conversions as CV
from tipover_monitor.nodes._common import (
    ConfigError,
    command_qos,
    declare,
    diagnostic,
    run_node,
    sensor_qos,
)


def make_node():
    from diagnostic_msgs.msg import DiagnosticArray
    from nav_msgs.msg import Odometry
    from rclpy.node import Node
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState
    from tipover_msgs.msg import HydraulicState, StabilityPrediction, ValveCommand, WhatIf

    from tipover_monitor.model import MachineFileError, ModelDivergence, load_machine
    from tipover_monitor.model import integrator as IN
    from tipover_monitor.model.prediction import Predictor
    from tipover_monitor.monitor.estimator import StateEstimator

    SP = StabilityPrediction

    class PredictorNode(Node):
        def __init__(self) -> None:
            super().__init__('predictor')
            self.rate = declare(self, 'rate', 20.0, 'Prediction rate (Hz)', lo=1.0, hi=100.0,
                                read_only=True)
            self.min_period = declare(self, 'min_period', 0.02, 'Shortest interval between '
                                      'predictions triggered by new commands (s)', lo=0.0,
                                      hi=1.0)
            self.horizon = declare(self, 'horizon', 3.0, 'Prediction horizon (s)', lo=0.5,
                                   hi=10.0, read_only=True)
            self.step = declare(self, 'dt', 2e-3, 'Rollout step (s)', lo=5e-4, hi=5e-3,
                                read_only=True)
            self.sample_dt = declare(self, 'sample_period', 0.05, 'Sample period of the '
                                     'published arrays (s)', lo=0.005, hi=0.5, read_only=True)
            self.prior = declare(self, 'payload_prior', 3000.0, 'Payload seed of the estimator '
                                 '(kg)', lo=0.0, hi=20000.0, read_only=True)
            self.rebuild = declare(self, 'payload_rebuild_threshold', 100.0, 'Rebuild the model '
                                   'when the payload estimate moves by more than this (kg)',
                                   lo=1.0, hi=5000.0)
            self.friction = declare(self, 'friction', 'nominal', 'Friction set of the model: '
                                    'nominal|high|medium|low', read_only=True)
            self.input_timeout = declare(self, 'input_timeout', 0.2, 'Measurements older than '
                                         'this -> STATUS_STALE_INPUT (s)', lo=0.01, hi=10.0)
            self.cmd_timeout = declare(self, 'command_timeout', 0.25, 'Valve command older '
                                       'than this is taken as zero, as the plant does (s)',
                                       lo=0.01, hi=5.0)
            self.scales = list(declare(self, 'what_if_scales', [0.5, 0.0], 'Command scales of '
                                       'the what-if variants', read_only=True))
            self.what_if_margin = declare(self, 'what_if_margin', 0.35, 'Run what-ifs when the '
                                          'nominal min margin is below this', lo=0.0, hi=1.0)
            self.stop_rollout = declare(self, 'stop_rollout', True, 'Also roll out an '
                                        'immediate stop (zero command) and report the worse')
            self.frame = declare(self, 'base_frame', 'base_link', 'Frame id of predictions')
            if not self.scales or any(not 0.0 <= s < 1.0 for s in self.scales):
                raise ConfigError('what_if_scales: need a non-empty list of values in [0, 1)')
            try:
                self.machine = load_machine(payload=self.prior, friction=self.friction)
            except (MachineFileError, ValueError, KeyError) as exc:
                raise ConfigError(f'machine: {exc}') from exc
            self.model_payload = self.prior
            self.pred = Predictor(self.machine, horizon=self.horizon, dt=self.step,
                                  sample_dt=self.sample_dt)
            self.est = StateEstimator(self.machine, self.prior)
            self.u = np.zeros(2)
            self.u_stamp = None
            self.u_rx = -math.inf
            self.last_run = -math.inf
            self.n_pred = 0
            self.n_fail = 0
            self.max_compute = 0.0
            self.sum_compute = 0.0
            self.pub = self.create_publisher(
                SP, 'tipover/prediction',
                QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE))
            self.pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
            self.create_subscription(JointState, 'joint_states', self.on_js, sensor_qos())
            self.create_subscription(Odometry, 'base_odom', self.on_odom, sensor_qos())
            self.create_subscription(HydraulicState, 'hydraulic_state', self.on_hyd, sensor_qos())
            self.create_subscription(ValveCommand, 'valve_cmd', self.on_cmd, command_qos())
            self.create_timer(1.0 / self.rate, self.on_timer)
            self.create_timer(1.0, self.diag)
            self.get_logger().info(f'predictor: horizon {self.horizon} s at {self.rate} Hz, '
                                   f'payload prior {self.prior:.0f} kg')

        def now(self) -> float:
            return self.get_clock().now().nanoseconds * 1e-9

        def _add(self, stream, msg, parse) -> None:
            try:
                vals = parse(msg)
            except ValueError as exc:
                self.get_logger().warning(f'dropped {stream} measurement: {exc}',
                                          throttle_duration_sec=1.0)
                return
            self.est.add(stream, CV.stamp_to_seconds(msg.header.stamp), self.now(), *vals)

        def on_js(self, msg) -> None:
            self._add('joints', msg, CV.joints_from_msg)

        def on_odom(self, msg) -> None:
            self._add('base', msg, CV.base_from_msg)

        def on_hyd(self, msg) -> None:
            self._add('hydraulics', msg, CV.hydraulics_from_msg)

        def on_cmd(self, msg) -> None:
            err = CV.validate_valve_command(msg.boom, msg.stick, msg.swing,
                                            ValveCommand.SWING_LOCKED_TOLERANCE)
            if err is not None:
                self.get_logger().warning(f'ignored valve command: {err}')
                return
            self.u[:] = (msg.boom, msg.stick)
            self.u_stamp = msg.header.stamp
            self.u_rx = self.now()
            if time.monotonic() - self.last_run >= self.min_period:
                self.run_once()

        def on_timer(self) -> None:
            if time.monotonic() - self.last_run >= 0.5 / self.rate:
                self.run_once()

        def _maybe_rebuild(self) -> None:
            est = self.est.payload_estimate
            if self.est.payload.valid and abs(est - self.model_payload) > self.rebuild:
                self.machine = load_machine(payload=est, friction=self.friction)
                self.pred = Predictor(self.machine, horizon=self.horizon, dt=self.step,
                                      sample_dt=self.sample_dt)
                self.model_payload = est

        def run_once(self) -> None:
            self.last_run = time.monotonic()
            t0 = time.perf_counter()
            now = self.now()
            msg = SP()
            msg.header.stamp = self.get_clock().now().to_msg()
            msg.header.frame_id = self.frame
            msg.horizon = self.horizon
            msg.sample_period = self.pred.every * self.step
            msg.payload_estimate = self.est.payload_estimate
            if self.u_stamp is not None:
                msg.command_stamp = self.u_stamp
            u = self.u.copy() if now - self.u_rx <= self.cmd_timeout else np.zeros(2)
            msg.command_boom, msg.command_stick = float(u[0]), float(u[1])
            msg.time_to_lift_off = math.nan
            msg.margin_now = msg.min_margin = math.nan
            if self.est.x is None:
                msg.status = SP.STATUS_NO_STATE
                msg.status_detail = 'no complete measurement yet (joint_states, base_odom, ' \
                                    'hydraulic_state)'
                self._publish(msg, t0)
                return
            CV.seconds_to_stamp(self.est.stamp, msg.state_stamp)
            stale = self.est.stale_streams(now, self.input_timeout)
            if stale:
                msg.status = SP.STATUS_STALE_INPUT
                msg.status_detail = f'stale inputs (> {self.input_timeout} s): ' \
                                    f'{", ".join(stale)}'
                self._publish(msg, t0)
                return
            self._maybe_rebuild()
            x0 = self.est.x.copy()
            try:
                p = self.pred.predict(x0, u)
                min_margin, t_unload, edge = p.min_margin, p.t_unload, p.unload_edge
                overturn = p.status == 'overturned'
                if self.stop_rollout and np.any(np.abs(u) > 1e-3):
                    # the operator will stop at some point: the stop transient (boom
                    # deceleration) is what often tips; take the worse of hold and stop
                    ps = self.pred.predict(x0, np.zeros(2))
                    min_margin = min(min_margin, ps.min_margin)
                    overturn = overturn or ps.status == 'overturned'
                    if math.isfinite(ps.t_unload) and not ps.t_unload >= t_unload:
                        t_unload, edge = ps.t_unload, ps.unload_edge
                wis = []
                unsafe = math.isfinite(t_unload) or min_margin < self.what_if_margin
                if unsafe:
                    variants = [(a, 1 if u[a] > 0 else -1, s) for a in (0, 1)
                                if abs(u[a]) > 1e-3 for s in self.scales]
                    if variants:
                        wis = self.pred.what_if(x0, u, variants)
            except ModelDivergence as exc:
                self.n_fail += 1
                msg.status = SP.STATUS_FAILED
                msg.status_detail = f'model diverged: {exc}'
                self._publish(msg, t0)
                return
            msg.status = SP.STATUS_OK
            msg.status_detail = p.status
            msg.time = p.t.tolist()
            msg.normal_force_rear = p.fn_rear.tolist()
            msg.normal_force_front = p.fn_front.tolist()
            msg.pitch = [CV.ros_pitch(v) for v in p.x[:, 2].tolist()]
            msg.load_transfer_margin = np.nan_to_num(p.margin, nan=0.0).tolist()
            msg.margin_now = float(p.margin[0]) if math.isfinite(p.margin[0]) else 0.0
            msg.min_margin = float(min_margin)
            msg.lift_off_predicted = bool(math.isfinite(t_unload))
            msg.time_to_lift_off = float(t_unload)
            msg.lift_off_edge = int(edge) if math.isfinite(t_unload) else 0
            if overturn:
                msg.status_detail = 'overturned'
            zmp = p.zmp[np.isfinite(p.zmp)]
            msg.zmp_min = float(zmp.min()) if zmp.size else math.nan
            msg.zmp_max = float(zmp.max()) if zmp.size else math.nan
            kin = self.machine.params.kinematics
            msg.support_rear, msg.support_front = -kin.br, kin.bf
            for w in wis:
                wm = WhatIf()
                wm.actuator, wm.direction, wm.scale = int(w.actuator), int(w.direction), float(
                    w.scale)
                wm.min_margin = float(w.min_margin)
                wm.lift_off_predicted = bool(math.isfinite(w.t_unload))
                wm.time_to_lift_off = float(w.t_unload)
                msg.what_ifs.append(wm)
            self._publish(msg, t0)

        def _publish(self, msg, t0: float) -> None:
            dt = time.perf_counter() - t0
            msg.compute_time = dt
            self.pub.publish(msg)
            self.n_pred += 1
            self.max_compute = max(self.max_compute, dt)
            self.sum_compute += dt

        def diag(self) -> None:
            mean = self.sum_compute / max(1, self.n_pred)
            lvl = 0 if self.max_compute < 1.0 / self.rate and self.n_fail == 0 else 1
            self.pub_diag.publish(diagnostic(self, 'tipover_monitor: predictor', lvl,
                                             'ok' if lvl == 0 else 'slow or failed predictions', {
                'predictions': self.n_pred, 'failed': self.n_fail,
                'mean_compute_ms': f'{mean * 1e3:.2f}',
                'max_compute_ms': f'{self.max_compute * 1e3:.2f}',
                'payload_estimate_kg': f'{self.est.payload_estimate:.0f}',
                'model_payload_kg': f'{self.model_payload:.0f}',
                'fused_states': self.est.n_fused}))
            self.max_compute = 0.0

    _ = IN
    return PredictorNode()


def main(args: list[str] | None = None) -> int:
    return run_node(make_node, args)


if __name__ == '__main__':
    raise SystemExit(main())
