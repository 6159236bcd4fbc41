# SPDX-License-Identifier: Apache-2.0
"""predictor: state estimate from the published measurements only, model rollouts ahead.

Subscribes ``joint_states``, ``base_odom``, ``hydraulic_state`` (sensor QoS) and ``valve_cmd``;
publishes ``tipover/prediction`` (tipover_msgs/StabilityPrediction) at ``rate`` Hz and, rate
permitting (``min_period``), right after a new valve command. What-if variants (the commanded
direction of each moving actuator scaled by ``what_if_scales``) only run when the nominal
rollout is not clearly safe. The payload is estimated from the pressures; the model is rebuilt
when the estimate moves by more than ``payload_rebuild_threshold``.

The per-cycle logic lives in :mod:`tipover_monitor.monitor.cycle` (shared with the offline
analyzer ``bag_analyze``); this node converts messages and keeps the clock (the node clock: wall
time, or /clock with ``use_sim_time``).
"""

from __future__ import annotations

from tipover_monitor import conversions as CV
from tipover_monitor.nodes._common import (
    ConfigError,
    command_qos,
    declare,
    diagnostic,
    run_node,
    sensor_qos,
)

PENDING_POLL = 0.005  # s: how often a command held back by min_period is checked


def make_node():
    from diagnostic_msgs.msg import DiagnosticArray
    from nav_msgs.msg import Odometry
    from rclpy.node import Node
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState
    from tipover_msgs.msg import HydraulicState, StabilityPrediction, ValveCommand, WhatIf

    from tipover_monitor.model import MachineFileError
    from tipover_monitor.monitor.cycle import STATUS_FAILED, PredictorConfig, PredictorCycle

    SP = StabilityPrediction

    class PredictorNode(Node):
        def __init__(self) -> None:
            super().__init__('predictor')
            d = PredictorConfig()
            self.rate = declare(self, 'rate', d.rate, 'Prediction rate (Hz)', lo=1.0, hi=100.0,
                                read_only=True)
            cfg = PredictorConfig(
                rate=self.rate,
                min_period=declare(self, 'min_period', d.min_period, 'Shortest interval '
                                   'between predictions triggered by new commands (s)', lo=0.0,
                                   hi=1.0),
                horizon=declare(self, 'horizon', d.horizon, 'Prediction horizon (s)', lo=0.5,
                                hi=10.0, read_only=True),
                dt=declare(self, 'dt', d.dt, 'Rollout step (s)', lo=5e-4, hi=5e-3,
                           read_only=True),
                sample_period=declare(self, 'sample_period', d.sample_period, 'Sample period '
                                      'of the published arrays (s)', lo=0.005, hi=0.5,
                                      read_only=True),
                payload_prior=declare(self, 'payload_prior', d.payload_prior, 'Payload seed of '
                                      'the estimator (kg)', lo=0.0, hi=20000.0, read_only=True),
                payload_rebuild_threshold=declare(
                    self, 'payload_rebuild_threshold', d.payload_rebuild_threshold, 'Rebuild '
                    'the model when the payload estimate moves by more than this (kg)',
                    lo=1.0, hi=5000.0),
                friction=declare(self, 'friction', d.friction, 'Friction set of the model: '
                                 'nominal|high|medium|low', read_only=True),
                input_timeout=declare(self, 'input_timeout', d.input_timeout, 'Measurements '
                                      'older than this -> STATUS_STALE_INPUT (s)', lo=0.01,
                                      hi=10.0),
                command_timeout=declare(self, 'command_timeout', d.command_timeout, 'Valve '
                                        'command older than this is taken as zero, as the '
                                        'plant does (s)', lo=0.01, hi=5.0),
                what_if_scales=tuple(declare(self, 'what_if_scales', list(d.what_if_scales),
                                             'Command scales of the what-if variants',
                                             read_only=True)),
                what_if_margin=declare(self, 'what_if_margin', d.what_if_margin, 'Run what-ifs '
                                       'when the nominal min margin is below this', lo=0.0,
                                       hi=1.0),
                stop_rollout=declare(self, 'stop_rollout', d.stop_rollout, 'Also roll out an '
                                     'immediate stop (zero command) and report the worse'))
            self.frame = declare(self, 'base_frame', 'base_link', 'Frame id of predictions')
            try:
                self.cycle = PredictorCycle(cfg)
            except (MachineFileError, ValueError, KeyError) as exc:
                raise ConfigError(f'{exc}') from exc
            from tipover_monitor.model.prediction import warm_up

            # compile (or load from numba's cache) every kernel before the first cycle, so
            # the first predictions do not overrun
            self.get_logger().info(f'predictor: kernels ready in '
                                   f'{warm_up(self.cycle.machine):.2f} s')
            self.cfg = cfg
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
            self.create_timer(PENDING_POLL, self.on_pending)
            self.create_timer(1.0, self.diag)
            self.get_logger().info(f'predictor: horizon {cfg.horizon} s at {self.rate} Hz, '
                                   f'payload prior {cfg.payload_prior:.0f} kg')

        def now(self) -> float:
            return self.get_clock().now().nanoseconds * 1e-9

        def _add(self, stream, msg, parse) -> None:
            try:
                vals = parse(msg)
            except ValueError as exc:
                self.get_logger().warning(f'dropped {stream} measurement: {exc}',
                                          throttle_duration_sec=1.0)
                return
            self.cycle.add_measurement(stream, CV.stamp_to_seconds(msg.header.stamp),
                                       self.now(), *vals)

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
            now = self.now()
            if self.cycle.set_command(msg.boom, msg.stick, CV.stamp_to_ns(msg.header.stamp),
                                      now):
                self.run_once(now)

        def on_timer(self) -> None:
            now = self.now()
            if self.cycle.timer_due(now):
                self.run_once(now)

        def on_pending(self) -> None:
            now = self.now()
            if self.cycle.pending_due(now):
                self.run_once(now)

        def run_once(self, now: float) -> None:
            out = self.cycle.run_once(now)
            self.pub.publish(CV.fill_prediction(SP(), out, self.frame, WhatIf))
            self.n_pred += 1
            self.n_fail += out.status == STATUS_FAILED
            self.max_compute = max(self.max_compute, out.compute_time)
            self.sum_compute += out.compute_time

        def diag(self) -> None:
            mean = self.sum_compute / max(1, self.n_pred)
            lvl = 0 if self.max_compute < 1.0 / self.rate and self.n_fail == 0 else 1
            est = self.cycle.est
            self.pub_diag.publish(diagnostic(self, 'tipover_monitor: predictor', lvl,
                                             'ok' if lvl == 0 else 'slow or failed predictions', {
                'predictions': self.n_pred, 'failed': self.n_fail,
                'mean_compute_ms': f'{mean * 1e3:.2f}',
                'max_compute_ms': f'{self.max_compute * 1e3:.2f}',
                'payload_estimate_kg': f'{est.payload_estimate:.0f}',
                'model_payload_kg': f'{self.cycle.model_payload:.0f}',
                'fused_states': est.n_fused}))
            self.max_compute = 0.0

    return PredictorNode()


def main(args: list[str] | None = None) -> int:
    return run_node(make_node, args)


if __name__ == '__main__':
    raise SystemExit(main())
