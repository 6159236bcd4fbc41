# SPDX-License-Identifier: Apache-2.0
"""predictor: state estimate from the published measurements only, model rollouts ahead.

Subscribes the streams the machine has (``estimator.streams``: ``joint_states``, ``imu``,
``hydraulic_state``, and ``base_odom`` where a machine has odometry; sensor QoS) and
``valve_cmd``; publishes ``tipover/prediction`` (tipover_msgs/StabilityPrediction) at ``rate``
Hz and, rate permitting (``min_period``), right after a new valve command, and
``tipover/state_estimate`` (tipover_msgs/StateEstimate) with every prediction. Every sample
passes the input gate (stamps: not in the future, not too old, in order; physics: within the
machine's ranges); a rejected or silent stream, or a state older than ``input_timeout``, makes
the prediction STATUS_STALE_INPUT. The estimator fuses each sample at its own stamp and brings
the state forward to the cycle time (``monitor/estimator.py``). Topics are renamed the ROS way
(``-r joint_states:=/arm/joint_states``); every subscription's QoS can be overridden by
parameters (``qos_overrides./valve_cmd.subscription.reliability:=best_effort``). When the
nominal rollout is not clearly safe the limit search (``monitor/limit_search.py``) finds the
largest admissible command per worsening direction, the braking profile and whether the
operator's stop needs shaping, and publishes them as what-if entries. The payload comes from
the pressures; the model is rebuilt when the payload or slope estimate moves beyond its threshold.

The per-cycle logic is :mod:`tipover_monitor.monitor.predictor_cycle` (shared with the offline
analyzer ``bag_analyze``); this node converts messages and keeps the clock.
"""

from __future__ import annotations

from typing import Any

from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Imu, JointState
from tipover_msgs.msg import (
    HydraulicState,
    StabilityPrediction,
    StateEstimate,
    ValveCommand,
    WhatIf,
)

from tipover_monitor.conversions import inputs as CI
from tipover_monitor.conversions.outcomes import fill_prediction, fill_state_estimate
from tipover_monitor.conversions.stamps import stamp_to_ns
from tipover_monitor.monitor.codes import STATUS_FAILED, STATUS_OK
from tipover_monitor.monitor.config import PredictorConfig
from tipover_monitor.monitor.predictor_cycle import PredictorCycle
from tipover_monitor.nodes._common import (
    DIAG_ERROR,
    DIAG_OK,
    DIAG_WARN,
    ConfigError,
    NodeHelp,
    command_qos,
    diagnostic,
    overridable,
    run_node,
    sensor_qos,
)
from tipover_monitor.nodes.parameters import declare_settings

PENDING_POLL = 0.005  # s: how often a command held back by min_period is checked
LOG_THROTTLE = 1.0    # s between two log lines about rejected input of one stream

HELP = NodeHelp('predictor', __doc__ or '', [PredictorConfig], [
    ('sub', 'joint_states', 'sensor_msgs/JointState'),
    ('sub', 'imu', 'sensor_msgs/Imu'),
    ('sub', 'hydraulic_state', 'tipover_msgs/HydraulicState'),
    ('sub', 'base_odom', 'nav_msgs/Odometry (only with odom in estimator.streams)'),
    ('sub', 'valve_cmd', 'tipover_msgs/ValveCommand'),
    ('pub', 'tipover/prediction', 'tipover_msgs/StabilityPrediction'),
    ('pub', 'tipover/state_estimate', 'tipover_msgs/StateEstimate'),
    ('pub', '/diagnostics', 'diagnostic_msgs/DiagnosticArray')])


class PredictorNode(Node):
    def __init__(self) -> None:
        super().__init__('predictor')
        cfg = declare_settings(self, PredictorConfig, apply=self.apply)
        from tipover_monitor.model import MachineFileError
        from tipover_monitor.model.prediction import warm_up

        try:
            self.cycle = PredictorCycle(cfg)
        except (MachineFileError, ValueError, KeyError, OSError) as exc:
            raise ConfigError(f'predictor model: {exc}') from exc
        # compile (or load from numba's cache) every kernel before the first cycle, so the
        # first predictions do not overrun
        from tipover_monitor.monitor.warm_up import warm_up_estimator, warm_up_search

        self.get_logger().info(f'kernels ready in {warm_up(self.cycle.machine):.2f} s (limit '
                               f'search {warm_up_search(self.cycle):.2f} s, estimator '
                               f'{warm_up_estimator(self.cycle):.2f} s)')
        self.n_pred = 0
        self.n_fail = 0
        self.n_cmd_rejected = 0
        self.max_compute = 0.0
        self.sum_compute = 0.0
        self.last_status = ''
        self.pub = self.create_publisher(
            StabilityPrediction, 'tipover/prediction',
            QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE))
        self.pub_est = self.create_publisher(
            StateEstimate, 'tipover/state_estimate',
            QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE))
        self.pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        streams = cfg.estimator.streams
        sub = self.create_subscription
        qo = overridable()
        sub(JointState, 'joint_states', self.on_js, sensor_qos(), qos_overriding_options=qo)
        sub(HydraulicState, 'hydraulic_state', self.on_hyd, sensor_qos(),
            qos_overriding_options=qo)
        if 'imu' in streams:
            sub(Imu, 'imu', self.on_imu, sensor_qos(), qos_overriding_options=qo)
        if 'odom' in streams:
            sub(Odometry, 'base_odom', self.on_odom, sensor_qos(), qos_overriding_options=qo)
        sub(ValveCommand, 'valve_cmd', self.on_cmd, command_qos(), qos_overriding_options=qo)
        self.create_timer(1.0 / cfg.rate, self.on_timer)
        self.create_timer(PENDING_POLL, self.on_pending)
        self.create_timer(1.0, self.diag)
        self.get_logger().info(f'horizon {cfg.horizon} s at {cfg.rate} Hz, payload prior '
                               f'{cfg.payload_prior:.0f} kg')

    def apply(self, cfg: PredictorConfig) -> None:
        self.cycle.apply(cfg)
        self.get_logger().info('parameters changed')

    def now(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _add(self, topic: str, msg: Any, parse: Any) -> None:
        try:
            sample = parse(msg)
        except CI.InputError as exc:
            self.cycle.gate.reject(topic, 'malformed', str(exc))
            self.get_logger().warning(f'dropped: {exc}', throttle_duration_sec=LOG_THROTTLE)
            return
        reason = self.cycle.add_sample(sample, self.now())
        if reason is not None:
            self.get_logger().warning(
                f'{topic}: sample rejected ({self.cycle.gate.last_problem.get(topic, reason)})',
                throttle_duration_sec=LOG_THROTTLE)

    def on_js(self, msg: JointState) -> None:
        self._add('joints', msg, lambda m: CI.joints_from_msg(m, self.cycle.cfg.joints))

    def on_imu(self, msg: Imu) -> None:
        self._add('imu', msg, CI.imu_from_msg)

    def on_odom(self, msg: Odometry) -> None:
        self._add('odom', msg, CI.odom_from_msg)

    def on_hyd(self, msg: HydraulicState) -> None:
        self._add('hydraulics', msg, CI.hydraulics_from_msg)

    def on_cmd(self, msg: ValveCommand) -> None:
        err = CI.validate_valve_command(msg.boom, msg.stick, msg.swing,
                                        ValveCommand.SWING_LOCKED_TOLERANCE)
        if err is not None:
            self.n_cmd_rejected += 1
            self.get_logger().warning(f'ignored valve command: {err}',
                                      throttle_duration_sec=LOG_THROTTLE)
            return
        now = self.now()
        if self.cycle.set_command(msg.boom, msg.stick, stamp_to_ns(msg.header.stamp), now):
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
        frame = self.cycle.cfg.base_frame
        self.pub.publish(fill_prediction(StabilityPrediction(), out, frame, WhatIf))
        self.pub_est.publish(fill_state_estimate(StateEstimate(), self.cycle.estimate(now),
                                                 frame))
        self.n_pred += 1
        self.n_fail += out.status == STATUS_FAILED
        self.max_compute = max(self.max_compute, out.compute_time)
        self.sum_compute += out.compute_time
        self.last_status = out.status_detail if out.status != STATUS_OK else 'ok'

    def diag(self) -> None:
        mean = self.sum_compute / max(1, self.n_pred)
        est = self.cycle.est
        stale = est.x is None or bool(est.stale_streams(self.now(), self.cycle.cfg.input_timeout))
        if stale or self.n_fail:
            lvl, text = DIAG_ERROR, f'no usable state: {self.last_status}' if stale else \
                'failed predictions'
        elif self.max_compute >= 1.0 / self.cycle.cfg.rate:
            lvl, text = DIAG_WARN, 'slow predictions'
        else:
            lvl, text = DIAG_OK, 'ok'
        self.pub_diag.publish(diagnostic(self, 'tipover_monitor: predictor', lvl, text, {
            'predictions': self.n_pred, 'failed': self.n_fail,
            'mean_compute_ms': f'{mean * 1e3:.2f}',
            'max_compute_ms': f'{self.max_compute * 1e3:.2f}',
            'payload_estimate_kg': f'{est.payload_estimate:.0f}',
            'model_payload_kg': f'{self.cycle.model_payload:.0f}',
            'fused_states': est.n_fused, 'state_age_s': f'{est.state_age(self.now()):.3f}',
            'imu_outliers': est.n_outliers, 'states_lost': est.n_lost,
            'skid_resets': est.n_skid_resets,
            'rest_relocks': est.rest.n_relocks,
            'arm_held_samples': est.hold.n_samples,
            'arm_held': ','.join(n for n, h in zip(('boom', 'stick'), est.hold.held,
                                                   strict=True) if h) or 'none',
            'rejected_commands': self.n_cmd_rejected,
            **{f'accepted/{k}': v for k, v in sorted(self.cycle.gate.accepted.items())},
            **{f'rejected/{k}': v for k, v in self.cycle.gate.counts().items()}}))
        self.max_compute = 0.0


def main(args: list[str] | None = None) -> int:
    return run_node(PredictorNode, args, HELP)


if __name__ == '__main__':
    raise SystemExit(main())
