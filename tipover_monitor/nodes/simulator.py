# SPDX-License-Identifier: Apache-2.0
"""simulator: the plant. Integrates the full model (1 ms internal step) and publishes what a
real machine measures (joint_states, base_odom, hydraulic_state) at ``rate`` Hz, plus
``sim/ground_truth`` (tests/demo only) and /diagnostics (overruns, rejected commands).

Subscribes ``valve_cmd`` (tipover_msgs/ValveCommand). Rejects NaN, |u| > 1 and nonzero swing
with a logged error (state and last valid command untouched). A command older than
``command_timeout`` is treated as zero (spool centred). With ``publish_clock`` the node
publishes /clock and stamps with simulated time, ``real_time_factor`` times wall speed.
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


def make_node():  # noqa: C901 - one constructor, long but flat
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from nav_msgs.msg import Odometry
    from rclpy.node import Node
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64MultiArray
    from tipover_msgs.msg import HydraulicState, ValveCommand

    from tipover_monitor.model import MachineFileError, load_machine
    from tipover_monitor.model import ground as GR
    from tipover_monitor.model import hydraulics as HY
    from tipover_monitor.model import integrator as IN
    from tipover_monitor.model.equilibrium import rest_state
    from tipover_monitor.model.rhs import AUX_G, AUX_HB, AUX_HS, N_AUX

    class Simulator(Node):
        def __init__(self) -> None:
            super().__init__('simulator')
            self.rate = declare(self, 'rate', 100.0, 'Publish rate (Hz)', lo=10.0, hi=1000.0,
                                read_only=True)
            self.dt = declare(self, 'dt', 1e-3, 'Internal model step (s)', lo=1e-4, hi=5e-3,
                              read_only=True)
            scen = declare(self, 'scenario', '', 'Scenario name/path to take the initial pose, '
                           'payload and friction from (empty: use the parameters below)',
                           read_only=True)
            q4 = declare(self, 'initial_boom', 0.9, 'Initial boom angle q4 (rad)', lo=-1.0,
                         hi=1.5, read_only=True)
            q5 = declare(self, 'initial_stick', -2.4, 'Initial stick angle q5 (rad)', lo=-3.0,
                         hi=0.0, read_only=True)
            payload = declare(self, 'payload', 5000.0, 'True payload mass (kg)', lo=0.0,
                              hi=20000.0, read_only=True)
            friction = declare(self, 'friction', 'nominal',
                               'Friction set: nominal|high|medium|low', read_only=True)
            self.timeout = declare(self, 'command_timeout', 0.25,
                                   'Valve command older than this is zero (s)', lo=0.01, hi=5.0)
            self.publish_clock = declare(self, 'publish_clock', False,
                                         'Publish /clock and stamp with simulated time',
                                         read_only=True)
            self.rtf = declare(self, 'real_time_factor', 1.0,
                               'Simulated s per wall s (only with publish_clock)', lo=0.1,
                               hi=20.0, read_only=True)
            self.odom_frame = declare(self, 'odom_frame', 'odom', 'Odometry frame id')
            self.base_frame = declare(self, 'base_frame', 'base_link', 'Base frame id')
            self.swing_tol = ValveCommand.SWING_LOCKED_TOLERANCE
            if scen:
                from tipover_monitor.model.scenario import ScenarioError, load_scenario
                try:
                    s = load_scenario(scen)
                except ScenarioError as exc:
                    raise ConfigError(f'scenario: {exc}') from exc
                q4, q5 = s.q4, s.q5
                payload = s.payload if s.payload is not None else payload
                friction = s.friction or friction
            n_sub = self.dt * self.rate
            self.n_steps = int(round(1.0 / (self.rate * self.dt)))
            if abs(self.n_steps * self.dt * self.rate - 1.0) > 1e-9 or n_sub > 1.0:
                raise ConfigError(f'1/rate ({1 / self.rate} s) must be a multiple of dt '
                                  f'({self.dt} s)')
            try:
                self.m = load_machine(payload=float(payload), friction=friction)
            except (MachineFileError, ValueError, KeyError) as exc:
                raise ConfigError(f'machine: {exc}') from exc
            self.payload = float(payload)
            self.x = rest_state(self.m, q4, q5)
            self.x0_len = self.m.params.kinematics.x0
            self.IN, self.GR, self.HY = IN, GR, HY
            self.AUX_G, self.AUX_HB, self.AUX_HS = AUX_G, AUX_HB, AUX_HS
            self.xs = np.empty((2, 18))
            self.auxs = np.zeros((2, N_AUX))
            self.summary = np.zeros(IN.N_SUMMARY)
            self.ut = np.zeros(1)
            self.aux_last = np.zeros(N_AUX)
            self.uv = np.zeros((1, 2))
            self.u = np.zeros(2)
            self.u_rx_t = -math.inf
            self.t_sim = 0.0
            self.status = IN.STATUS_OK
            self.overruns = 0
            self.rejected = 0
            self.ticks = 0
            self.max_step_s = 0.0
            self.dropped_s = 0.0

            self.pub_js = self.create_publisher(JointState, 'joint_states', sensor_qos())
            self.pub_odom = self.create_publisher(Odometry, 'base_odom', sensor_qos())
            self.pub_hyd = self.create_publisher(HydraulicState, 'hydraulic_state', sensor_qos())
            self.pub_gt = self.create_publisher(Float64MultiArray, 'sim/ground_truth',
                                                sensor_qos())
            self.pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
            self.pub_clock = (self.create_publisher(Clock, '/clock', 10)
                              if self.publish_clock else None)
            self.create_subscription(ValveCommand, 'valve_cmd', self.on_cmd, command_qos())
            self.msgs = (JointState, Odometry, HydraulicState, Float64MultiArray, Clock)
            self.DS = DiagnosticStatus
            period = 1.0 / self.rate / (self.rtf if self.publish_clock else 1.0)
            self.period = period
            self.wall_start = time.monotonic()
            self.ros_t0 = self.get_clock().now().nanoseconds * 1e-9
            self.create_timer(period, self.tick)
            self.create_timer(1.0, self.diag)
            self.get_logger().info(
                f'simulator: payload {self.payload:.0f} kg, friction {friction}, '
                f'q4 {q4:.3f} q5 {q5:.3f}, {self.rate:.0f} Hz, dt {self.dt * 1e3:.1f} ms')

        def now_s(self) -> float:
            if self.publish_clock:
                return self.t_sim
            return self.get_clock().now().nanoseconds * 1e-9

        def on_cmd(self, msg) -> None:
            err = CV.validate_valve_command(msg.boom, msg.stick, msg.swing, self.swing_tol)
            if err is not None:
                self.rejected += 1
                self.get_logger().error(f'rejected valve command: {err}')
                return
            self.u[:] = (msg.boom, msg.stick)
            self.u_rx_t = self.now_s()

        def tick(self) -> None:
            t_wall = time.perf_counter()
            # steps to run: in real time, as many as keep the model on the clock (a late
            # timer callback is caught up, up to 5 ticks; beyond that time is dropped and
            # counted as an overrun); with publish_clock, one tick of simulated time
            if self.publish_clock:
                n = self.n_steps
            else:
                lag = (self.get_clock().now().nanoseconds * 1e-9 - self.ros_t0) - self.t_sim
                n = int(round(lag / self.dt))
                if n > 5 * self.n_steps:
                    self.dropped_s += (n - 5 * self.n_steps) * self.dt
                    self.t_sim += (n - 5 * self.n_steps) * self.dt
                    self.overruns += 1
                    n = 5 * self.n_steps
                if n <= 0:
                    return
            if self.status == self.IN.STATUS_OK:
                if self.now_s() - self.u_rx_t > self.timeout:
                    self.uv[0] = 0.0
                else:
                    self.uv[0] = self.u
                self.IN.rollout(self.x, 0.0, self.ut, self.uv, self.dt, n, n, self.m.P,
                                self.xs, self.auxs, self.summary)
                st = int(self.summary[self.IN.S_STATUS])
                if st == self.IN.STATUS_DIVERGED:
                    self.status = st
                    self.get_logger().error(f'model diverged at t = {self.t_sim:.3f} s; '
                                            'holding the last state')
                elif st == self.IN.STATUS_OVERTURNED:
                    # the rollout stopped inside the tick: keep the last complete state
                    self.status = st
                    self.get_logger().error(f'machine overturned at t = {self.t_sim:.3f} s; '
                                            'simulation frozen')
                else:
                    self.x = self.xs[-1].copy()
            self.t_sim += n * self.dt
            if self.status == self.IN.STATUS_OK:
                self.aux_last = self.auxs[-1].copy()
            self.publish(self.aux_last)
            self.ticks += 1
            el = time.perf_counter() - t_wall
            self.max_step_s = max(self.max_step_s, el)
            if el > self.period:
                self.overruns += 1

        def publish(self, aux) -> None:
            JointState, Odometry, HydraulicState, F64, Clock = self.msgs
            now = self.now_s()
            if self.pub_clock is not None:
                c = Clock()
                CV.seconds_to_stamp(now, c.clock)
                self.pub_clock.publish(c)
            HB, HS = self.AUX_HB, self.AUX_HS
            HY, GR, AG = self.HY, self.GR, self.AUX_G
            js = JointState()
            CV.seconds_to_stamp(now, js.header.stamp)
            js.header.frame_id = self.base_frame
            CV.fill_joint_state(js, self.x, (aux[HB + HY.TAU], aux[HS + HY.TAU]))
            od = Odometry()
            od.header.stamp = js.header.stamp
            od.header.frame_id = self.odom_frame
            od.child_frame_id = self.base_frame
            CV.fill_odometry(od, self.x)
            hy = HydraulicState()
            hy.header.stamp = js.header.stamp
            hy.header.frame_id = self.base_frame
            CV.fill_hydraulic_state(hy, self.x, (aux[HB + HY.LEN], aux[HS + HY.LEN]),
                                    (aux[HB + HY.LEN_D], aux[HS + HY.LEN_D]))
            gt = F64()
            gt.data = [0.0] * len(CV.GT_FIELDS)
            g = CV.GT
            gt.data[g['t']] = now
            gt.data[g['fn_rear']] = float(aux[AG + GR.FN_R])
            gt.data[g['fn_front']] = float(aux[AG + GR.FN_F])
            gt.data[g['lift_rear']] = float(aux[AG + GR.H_A] - self.x0_len)
            gt.data[g['lift_front']] = float(aux[AG + GR.H_B] - self.x0_len)
            gt.data[g['payload']] = self.payload
            gt.data[g['pitch_ros']] = CV.ros_pitch(float(self.x[2]))
            gt.data[g['status']] = float(self.status)
            gt.data[g['u_boom']], gt.data[g['u_stick']] = float(self.uv[0, 0]), float(
                self.uv[0, 1])
            gt.data[g['spool_boom']], gt.data[g['spool_stick']] = float(self.x[12]), float(
                self.x[13])
            gt.data[g['skid']] = float(self.x[0])
            gt.data[g['heave']] = float(self.x[1])
            gt.data[g['ff_rear']] = float(aux[AG + GR.FF_R])
            gt.data[g['ff_front']] = float(aux[AG + GR.FF_F])
            self.pub_js.publish(js)
            self.pub_odom.publish(od)
            self.pub_hyd.publish(hy)
            self.pub_gt.publish(gt)

        def diag(self) -> None:
            lvl = 0 if self.status == self.IN.STATUS_OK and self.overruns == 0 else 1
            if self.status == self.IN.STATUS_DIVERGED:
                lvl = 2
            msg = {0: 'ok', 1: 'overruns or overturned', 2: 'model diverged'}[lvl]
            self.pub_diag.publish(diagnostic(self, 'tipover_monitor: simulator', lvl, msg, {
                'sim_time': f'{self.t_sim:.3f}', 'ticks': self.ticks,
                'overruns': self.overruns, 'max_step_ms': f'{self.max_step_s * 1e3:.2f}',
                'rejected_commands': self.rejected, 'status': self.status,
                'dropped_time_s': f'{self.dropped_s:.3f}'}))

    return Simulator()


def main(args: list[str] | None = None) -> int:
    return run_node(make_node, args)


if __name__ == '__main__':
    raise SystemExit(main())
