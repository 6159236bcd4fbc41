# SPDX-License-Identifier: Apache-2.0
"""The simulated machine ROS-free: the perfect profile reproduces the model state, the
realistic profile's statistics on a long run, determinism by seed, delivery order, the
controller-style joint rates, transducer saturation, the clock's lead and the freeze after an
overturn."""

from __future__ import annotations

from collections import defaultdict
import math

import numpy as np
import pytest

from tipover_monitor.model import integrator as IN
from tipover_monitor.model.scenario import load_scenario
from tipover_monitor.monitor.samples import HYDRAULICS, IMU, JOINTS, ODOM
from tipover_monitor.plant.imu import pitch_quaternion
from tipover_monitor.plant.profile import (
    HydraulicProfile,
    JointProfile,
    SensorProfile,
    load_profile,
    white_std,
)
from tipover_monitor.plant.sensors import HydraulicSensor, JointSensor, Stream
from tipover_monitor.plant.simulation import TRUTH, Simulation
from tipover_monitor.plant.streams import StreamClock, stream_rng
from tipover_monitor.plant.tick import PlantClock

from .conftest import DT, TICK, const_traj

Z = 5.0


def play(sim: Simulation, scenario: str, t_end: float) -> list:
    """Run the scenario's commands (virtual clock) and collect every delivery."""
    s = load_scenario(scenario)
    out = []
    while sim.t < t_end - 1e-9:
        now = sim.t
        out += sim.due(now)
        u = s.profile.at(now)
        sim.command(float(u[0]), float(u[1]), now)
        sim.advance(now, now)
    return out + sim.due(math.inf)


def by_stream(ds) -> dict[str, list]:
    out = defaultdict(list)
    for d in ds:
        out[d.stream].append(d)
    return out


def test_perfect_profile_reproduces_the_model_state(make_sim):
    sim = make_sim(load_profile('perfect'))
    ds = by_stream(play(sim, 'aggressive', 3.0))
    truth = {round(d.sample.stamp / TICK): d.sample for d in ds[TRUTH]}
    assert len(truth) == round(3.0 / TICK) + 1                 # one record per tick, t = 0 on
    for name in (JOINTS, IMU, HYDRAULICS, ODOM):
        assert len(ds[name]) == len(truth), name
        for d in ds[name]:
            s = d.sample
            k = round(s.stamp / TICK)
            assert abs(s.stamp - k * TICK) < 1e-12
            assert d.t == s.stamp                               # no latency
            g = truth[k]
            if name == JOINTS:
                assert s.q == (g.boom, g.stick) and s.qd == (g.boom_rate, g.stick_rate)
            elif name == HYDRAULICS:
                assert s.pressures == (g.boom_p_head, g.boom_p_rod, g.stick_p_head,
                                       g.stick_p_rod)
                assert s.spool == (g.spool_boom, g.spool_stick)
            elif name == ODOM:
                assert s.q == (g.skid, g.heave, -g.pitch)
                assert s.qd == (g.skid_velocity, g.heave_velocity, -g.pitch_rate)
            else:
                assert s.angular_velocity == (0.0, g.pitch_rate, 0.0)
                assert s.orientation == pitch_quaternion(g.pitch)
    moved = [g.boom for g in truth.values()]
    assert max(moved) - min(moved) > 0.1                        # the arm moved


def test_realistic_profile_statistics_at_rest(make_sim, rest):
    """100 s of the realistic profile on a constant state: per-sample error std, the drawn
    biases, rates, delays and losses against the profile."""
    prof = load_profile('realistic')
    sim = make_sim(prof, seed=3)
    x, aux = rest
    T = 100.0
    ds = sim.suite.sample(const_traj(x, aux, T))
    for name, timing in ((JOINTS, prof.joints), (IMU, prof.imu), (HYDRAULICS, prof.hydraulics),
                         (ODOM, prof.odom)):
        n_sampled, n_lost = sim.suite.counts()[name]
        assert n_sampled == math.floor((T - timing.phase) * timing.rate) + 1
        lost_p = timing.dropout + timing.burst_rate * timing.burst_duration
        assert n_lost / n_sampled < lost_p + Z * math.sqrt(lost_p / n_sampled) + 0.01
        delay = np.array([d.t - d.sample.stamp for d in ds[name]])
        assert delay.min() >= 0.0
        assert abs(delay.mean() - timing.latency) < Z * timing.jitter / math.sqrt(len(delay)) \
            + 1e-4
    j = prof.joints
    q = np.array([d.sample.q for d in ds[JOINTS]])
    err = q - x[3:5]
    bias = [ch.bias for ch in sim.suite.streams[JOINTS].sensor.ch]
    n = len(err)
    sd = math.sqrt(j.angle_noise ** 2 + j.angle_lsb ** 2 / 12)
    assert np.allclose(err.mean(axis=0), bias, atol=Z * sd / math.sqrt(n) + j.angle_lsb / 2)
    assert np.allclose(err.std(axis=0) / sd, 1.0, atol=Z / math.sqrt(2 * n))
    assert np.allclose(q / j.angle_lsb, np.round(q / j.angle_lsb), atol=1e-6)
    imu = np.array([d.sample.angular_velocity for d in ds[IMU]])
    sd = white_std(prof.imu.gyro_noise_density, prof.imu.rate)
    assert np.allclose(imu.std(axis=0) / sd, 1.0, atol=Z / math.sqrt(2 * len(imu)))
    p = np.array([d.sample.pressures for d in ds[HYDRAULICS]]) - x[14:18]
    h = prof.hydraulics
    sd = math.sqrt(h.pressure_noise ** 2 + h.pressure_lsb ** 2 / 12)
    assert np.allclose(p.std(axis=0) / sd, 1.0, atol=Z / math.sqrt(2 * len(p)))
    assert all(d.sample.spool is not None for d in ds[HYDRAULICS])


def test_same_seed_same_run_other_seed_other_run(make_sim):
    prof = load_profile('realistic')
    a = play(make_sim(prof, seed=5), 'pick_and_place', 1.5)
    b = play(make_sim(prof, seed=5), 'pick_and_place', 1.5)
    c = play(make_sim(prof, seed=6), 'pick_and_place', 1.5)
    assert a == b
    assert [d.sample for d in a if d.stream == JOINTS] != \
        [d.sample for d in c if d.stream == JOINTS]


def test_deliveries_in_order_never_before_their_stamp(make_sim):
    sim = make_sim(load_profile('degraded'), seed=2)
    ds = play(sim, 'pick_and_place', 4.0)
    assert [d.t for d in ds] == sorted(d.t for d in ds)
    for name, items in by_stream(ds).items():
        t = [d.t for d in items]
        assert t == sorted(t), name
        assert all(d.t >= d.sample.stamp for d in items), name
        stamps = [d.sample.stamp for d in items]
        assert stamps == sorted(stamps), name


def test_due_returns_only_what_is_due_in_delivery_order(make_sim, rest):
    sim = make_sim(load_profile('realistic'))
    sim.advance(0.0, 0.0)
    sim.advance(0.0, 0.0)
    got = sim.due(0.015)
    assert got and all(d.t <= 0.015 + 1e-9 for d in got)
    assert [d.t for d in got] == sorted(d.t for d in got)
    assert all(d.t > 0.015 for q in sim.queues.values() for d in q)
    assert sim.next_due() is not None and sim.next_due() > 0.015


def test_joint_rates_as_a_controller_differentiates_them(machine, rest, make_sim):
    """'difference': the backward difference of the measured angle, low-passed: it follows the
    true rate with the filter's lag (5 Hz: 32 ms), is not the true rate, and reads 0 at rest."""
    p = JointProfile(rate=100.0, angle_lsb=3.49e-5, velocity='difference', velocity_cutoff=5.0)
    sim = make_sim(SensorProfile(joints=p))
    ds = [d for d in play(sim, 'aggressive', 3.0) if d.stream in (JOINTS, TRUTH)]
    meas = {round(d.sample.stamp / TICK): d.sample for d in ds if d.stream == JOINTS}
    truth = {round(d.sample.stamp / TICK): d.sample for d in ds if d.stream == TRUTH}
    ks = sorted(k for k in meas if k > 50)
    est = np.array([meas[k].qd[0] for k in ks])
    true = np.array([truth[k].boom_rate for k in ks])
    lag = round(1.0 / (2 * math.pi * 5.0) / TICK)               # ~3 ticks
    late = np.array([truth[k - lag].boom_rate for k in ks])
    assert np.abs(est - true).max() > 1e-3                      # not the true rate
    assert np.sqrt(np.mean((est - late) ** 2)) < 0.25 * np.sqrt(np.mean(true ** 2))
    sensor = JointSensor(p, stream_rng(0, 1))
    still = const_traj(*rest, 0.5)
    vals = [sensor.measure(k * 0.01, still).qd for k in range(50)]
    assert vals[-1] == (0.0, 0.0)
    none = JointSensor(JointProfile(velocity='none'), stream_rng(0, 1))
    assert none.measure(0.0, still).qd is None


def test_pressure_transducer_range_and_no_spool_feedback(rest):
    x, aux = rest
    p = HydraulicProfile(pressure_min=0.0, pressure_max=4.0e7, pressure_lsb=1.0e4)
    sensor = HydraulicSensor(p, stream_rng(0, 3), spool_feedback=False)
    y = x.copy()
    y[14:18] = (5.0e7, -5.0e4, 1.234567e7, 4.0e7)
    s = sensor.measure(0.0, const_traj(y, aux, 0.0))
    assert s.pressures == (4.0e7, 0.0, 1.235e7, 4.0e7)
    assert s.spool is None


def test_rate_zero_samples_at_every_tick_and_phase_offsets(rest):
    x, aux = rest
    from tipover_monitor.plant.profile import Timing

    st = Stream('s', JointSensor(JointProfile(), stream_rng(0, 1)),
                StreamClock(Timing(), TICK, stream_rng(0, 1)))
    ds = st.sample(const_traj(x, aux, 1.0))
    assert [round(d.sample.stamp, 9) for d in ds] == [round(k * TICK, 9) for k in range(101)]
    st = Stream('s', JointSensor(JointProfile(), stream_rng(0, 1)),
                StreamClock(Timing(rate=30.0, phase=0.02), 1 / 30, stream_rng(0, 1)))
    ds = st.sample(const_traj(x, aux, 1.0))
    assert ds[0].sample.stamp == pytest.approx(0.02) and len(ds) == 30


def test_real_time_clock_leads_by_one_tick_and_drops_a_long_gap():
    clk = PlantClock(DT, 10)
    assert clk.steps_due(0.0) == (0, 10)        # the coming tick is computed at its start
    clk.advance(10)
    assert clk.steps_due(0.0103) == (0, 10)
    clk.advance(10)
    skip, n = clk.steps_due(1.0)               # a 1 s stall: at most 5 ticks caught up
    assert n == 50 and skip == 1010 - 20 - 50 and clk.overruns == 1
    assert clk.dropped_s == pytest.approx(skip * DT)
    sim_clk = PlantClock(DT, 10, virtual=True)
    assert sim_clk.steps_due(123.0) == (0, 10)
    no_lead = PlantClock(DT, 10, lead_ticks=0)      # plant_lead 0: the tick that just passed
    assert no_lead.steps_due(0.0103) == (0, 10)
    no_lead.advance(10)
    assert no_lead.steps_due(0.0148) == (0, 5)


def test_overturn_freezes_the_plant_and_the_truth_says_so(make_sim):
    sim = make_sim(SensorProfile())
    ds = by_stream(play(sim, 'aggressive', 10.0))
    st = [d.sample.status for d in ds[TRUTH]]
    assert st[0] == IN.STATUS_OK and st[-1] == IN.STATUS_OVERTURNED
    k = st.index(IN.STATUS_OVERTURNED)
    assert all(s == IN.STATUS_OVERTURNED for s in st[k:])
    frozen = ds[JOINTS][k + 1:]
    assert len({d.sample.q for d in frozen}) == 1               # the streams freeze with it
    assert len(ds[JOINTS]) == len(ds[TRUTH])                    # and keep publishing


def test_trajectory_interpolates_between_steps_and_holds_its_ends(rest):
    x, aux = rest
    xs = np.stack([x, x + 1.0, x + 3.0])
    auxs = np.stack([aux, aux + 2.0, aux + 2.0])
    from tipover_monitor.model.rhs import AUX_QDD
    from tipover_monitor.plant.tick import Trajectory

    tr = Trajectory(DT, 7, xs, auxs)
    assert tr.x(7 * DT) == x.tolist() and tr.x(9 * DT) == (x + 3.0).tolist()
    assert tr.x(8.25 * DT) == pytest.approx((x + 1.5).tolist())
    assert tr.qdd(7.5 * DT) == pytest.approx((aux[AUX_QDD:AUX_QDD + 5] + 1.0).tolist())
    assert tr.x(0.0) == x.tolist() and tr.x(1.0) == (x + 3.0).tolist()


def test_a_start_pose_beyond_an_end_stop_is_refused_with_its_source(tmp_path):
    """The simulator's start pose (parameters or a scenario file) with a cylinder past its
    stroke: a clear error naming where the pose came from and the joint, not a plant that
    starts by bouncing off its stop."""
    from tipover_monitor.plant.build import build_simulation
    from tipover_monitor.plant.config import SimulatorConfig

    with pytest.raises(ValueError, match='initial_boom / initial_stick: boom q4 = 0.9900'):
        build_simulation(SimulatorConfig(initial_boom=0.99, initial_stick=-2.0))
    f = tmp_path / 'past_the_stop.yaml'
    f.write_text('name: past_the_stop\ninitial: {q4: 0.5, q5: -2.75}\npayload: 3000.0\n'
                 'duration: 2.0\nsegments:\n  - {t0: 0.5, t1: 1.8, boom: 0.2, stick: 0.0}\n')
    with pytest.raises(ValueError, match=f'scenario {f}: stick q5 = -2.7500'):
        build_simulation(SimulatorConfig(scenario=str(f)))
