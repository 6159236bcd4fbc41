# SPDX-License-Identifier: Apache-2.0
"""The asynchronous, model-based estimator against the truth of a simulated run: joints,
IMU and pressures at their own rates and phases (no odometry), the base (heave, pitch, normal
forces) and the ground slope recovered; streams in any interleaving; degraded modes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tipover_monitor.model import base_observer as BO
from tipover_monitor.model import packing as K
from tipover_monitor.monitor.estimator import StateEstimator
from tipover_monitor.monitor.estimator_config import EstimatorConfig
from tipover_monitor.monitor.samples import HydraulicSample, ImuSample, JointSample, OdomSample

from .conftest import samples_of

IMU_STREAMS = ('joints', 'imu', 'hydraulics')
AT_PIVOT = EstimatorConfig(streams=IMU_STREAMS, imu_position=(0.0, 0.0))


@pytest.fixture(scope='module')
def machine():
    from tipover_monitor.model import load_machine

    return load_machine(payload=5000.0)


@pytest.fixture(scope='module')
def run(machine):
    """The aggressive scenario (the rear edge unloads at 2.15 s, the machine overturns at
    5.45 s), sampled at 1 ms."""
    from tipover_monitor.model.equilibrium import rest_state
    from tipover_monitor.model.scenario import load_scenario
    from tipover_monitor.model.simulate import simulate

    s = load_scenario('aggressive')
    x0 = rest_state(machine, s.q4, s.q5)
    return simulate(machine, x0, s.profile, 7.5, dt=1e-3, sample_dt=1e-3), s


def _imu(r, i: int, imu_pos=(0.0, 0.0), slope: float = 0.0) -> ImuSample:
    out = np.empty(4)
    x, qdd = r.x[i], r.qdd[i]
    BO.imu_signal(x[2], x[7], qdd[0], qdd[1], qdd[2], slope, 0.0, imu_pos[0], imu_pos[1], 9.81,
                  out)
    p = out[BO.Z_PITCH]
    return ImuSample(float(r.t[i]), (0.0, float(out[BO.Z_GYRO]), 0.0),
                     (float(out[BO.Z_FX]), 0.0, float(out[BO.Z_FZ])),
                     (0.0, math.sin(p / 2), 0.0, math.cos(p / 2)))


def _events(r, rates=(100, 200, 100), phases=(0.003, 0.001, 0.007), latency=(0.01, 0.002,
                                                                              0.005),
            imu_pos=(0.0, 0.0)):
    """(receive time, sample) of joints, IMU and pressures, each at its own rate and phase."""
    ev = []
    n = len(r.t)
    for k, (rate, ph, lat) in enumerate(zip(rates, phases, latency, strict=True)):
        step = int(round(1000 / rate))
        for i in range(int(ph * 1000), n, step):
            x = r.x[i]
            t = float(r.t[i])
            if k == 0:
                s = JointSample(t, (float(x[3]), float(x[4])), (float(x[8]), float(x[9])))
            elif k == 1:
                s = _imu(r, i, imu_pos)
            else:
                s = HydraulicSample(t, tuple(float(v) for v in x[14:18]))  # type: ignore
            ev.append((t + lat, s))
    return sorted(ev, key=lambda e: e[0])


def _feed(est: StateEstimator, r, scen, events, check_every: float = 0.05):
    """Feed events with the commands of the scenario; compare the estimate brought forward to
    each check time with the truth there. Returns rows (heave m, pitch rad, F_rear N errors,
    state age s, time s, slope estimate rad)."""
    t_next = 0.5
    t_cmd = -1.0
    errs = []
    for t_rx, s in events:
        if t_rx - t_cmd >= 0.02:                   # the operator's 50 Hz command stream
            est.add_command(t_rx, *(float(v) for v in scen.profile.at(t_rx)))
            t_cmd = t_rx
        est.add(s, t_rx)
        if t_rx >= t_next and est.x is not None:
            x = est.state_at(t_rx)
            i = int(round(t_rx * 1000))
            if i < len(r.t) and x is not None:
                fn = np.empty(17)
                from tipover_monitor.model.ground import FN_R, ground_forces
                ground_forces(x[0:5], x[5:10], x[10], x[11], est.P, fn)
                errs.append((x[1] - r.x[i, 1], x[2] - r.x[i, 2],
                             fn[FN_R] - r.normal_forces[i, 0], t_rx - est.stamp, t_rx,
                             est.slope))
            t_next += check_every
    return np.array(errs)


def test_imu_joints_pressures_at_own_rates_recover_the_base(machine, run):
    r, scen = run
    est = StateEstimator(machine, 5000.0, AT_PIVOT, 0.25)
    errs = _feed(est, r, scen, _events(r))
    before = errs[errs[:, 4] < r.t_first_unload]           # up to the first unloading
    assert len(before) > 25
    heave, pitch, fn, age = (np.abs(before[:, k]) for k in range(4))
    print(f'before unloading, max |err|: heave {1e3 * heave.max():.2f} mm, pitch '
          f'{1e3 * pitch.max():.3f} mrad, F_rear {fn.max() / 1e3:.2f} kN; state age '
          f'{age.mean() * 1e3:.0f} ms; after: pitch {1e3 * np.abs(errs[:, 1]).max():.1f} mrad')
    # the truth moves the rear normal force by ~120 kN before it unloads
    assert heave.max() < 1e-3 and pitch.max() < 5e-4 and fn.max() < 3e3
    assert age.max() < 0.03                        # the slowest stream's period + latency
    # the ground is level: the slope estimate holds it while all edges bear
    assert np.abs(before[:, 5]).max() < 0.01
    # through lift-off (the rear edge leaves the ground at ~3.8 s: a transient of ~40 mm while
    # the IMU's innovations are beyond the gate) the model holds the base within centimetres
    assert np.abs(errs[:, 0]).max() < 0.065       # 57 mm at 3.95 s
    # on the overturn that follows the estimate holds the rear edge off the ground, as the
    # plant does, and the base within centimetres: the stick's end-stop impact at 2.7 s leaves
    # a skid-rate error of ~0.05 m/s the IMU cannot see (the seed's mu_s = 0.05 lets the
    # machine slide), the plant's skid sticks at 3.2 s and the model's slides on; the base then
    # stands 31 mm and 13 mrad off (1.6 mm while the stick's angle in its stop was clamped to
    # the stop's edge, which the campaigns' state losses at rest paid for: kalman.write_arm)
    late = errs[errs[:, 4] > 4.5]
    assert np.abs(late[:, 2]).max() == 0.0
    assert np.abs(late[:, 0]).max() < 0.04
    # the slope is held while an edge is off the ground (it cannot be told from the tilt then)
    assert np.abs(errs[:, 5]).max() < 0.003


def test_slope_estimated_from_the_imu_at_rest():
    """On a ground inclined 0.1 rad (tyres on the high friction set: the seed's mu_s = 0.05
    holds only 0.05 rad) the IMU sees the base at q3 + slope; the model settles q3 on its
    springs, so the slope is what remains."""
    from tipover_monitor.model import load_machine
    from tipover_monitor.model.equilibrium import rest_state

    machine = load_machine(payload=5000.0, friction='high')
    x = rest_state(machine.with_slope(0.1), 0.9, -2.4)
    est = StateEstimator(machine, 5000.0, AT_PIVOT)
    rng = np.random.default_rng(1)
    for k in range(300):
        t = k * 0.01
        js, _, hy = samples_of(x, t)
        tilt = x[2] + 0.1
        acc = (9.81 * math.sin(tilt) + rng.normal(0, 0.05), 0.0,
               9.81 * math.cos(tilt) + rng.normal(0, 0.05))
        imu = ImuSample(t + 0.001, (0.0, rng.normal(0, 0.005), 0.0), acc)
        for s in (js, imu, hy):
            est.add(s, t + 0.002)
    assert est.slope == pytest.approx(0.1, abs=0.002)
    assert abs(est.x[5]) < 0.01                                 # not sliding
    assert est.std()[BO.S_SLOPE] < 0.01
    # the accelerometer's 0.05 m/s^2 (5 mrad) per sample: the pitch wanders by +-0.6-0.8 mrad
    assert est.x[2] == pytest.approx(x[2], abs=1e-3)
    # the bristles hold it (their split between the wheels is statically indeterminate: only
    # their sum is observed, through the skid acceleration the accelerometer would see)
    assert 0.5 * (est.x[10] + est.x[11]) == pytest.approx(x[10], rel=0.3)


def test_release_waits_for_the_slowest_stream_and_never_skips_a_late_sample(machine):
    from tipover_monitor.model.equilibrium import rest_state

    x = rest_state(machine, 0.9, -2.4)
    est = StateEstimator(machine, 5000.0, AT_PIVOT)
    js, imu, hy = samples_of(x, 0.0)
    est.add(js, 0.0)
    est.add(imu, 0.0)
    assert est.x is None and est.missing_streams() == ['hydraulics']
    est.add(hy, 0.0)
    assert est.x is not None and est.stamp == 0.0
    # the IMU runs ahead; joints and pressures lag: the state waits for them
    for k in range(1, 6):
        est.add(samples_of(x, 0.01 * k)[1], 0.01 * k)
    assert est.stamp == 0.0
    est.add(samples_of(x, 0.02)[0], 0.05)
    assert est.stamp == 0.0                          # pressures still at 0.0
    est.add(samples_of(x, 0.03)[2], 0.05)
    assert est.stamp == pytest.approx(0.02)          # joints at 0.02 now hold it back
    assert len(est.pending['imu']) == 3              # 0.03 .. 0.05 wait


def test_no_imu_is_degraded_model_only_with_the_assumed_slope(machine, run):
    r, scen = run
    cfg = EstimatorConfig(streams=('joints', 'hydraulics'), assumed_slope=0.0)
    est = StateEstimator(machine, 5000.0, cfg)
    ev = [(t, s) for t, s in _events(r) if not isinstance(s, ImuSample)]
    errs = _feed(est, r, scen, ev)
    before = errs[errs[:, 4] < r.t_first_unload]
    # the model alone follows its own plant closely (same machine), only less certain
    assert np.abs(before[:, 1]).max() < 1e-3 and np.abs(before[:, 2]).max() < 5e3
    assert est.std()[BO.S_SLOPE] == 0.0 and est.n_imu == 0


def test_odometry_where_a_machine_has_it(machine):
    from tipover_monitor.model.equilibrium import rest_state

    x = rest_state(machine, 0.9, -2.4)
    cfg = EstimatorConfig(streams=('joints', 'odom', 'hydraulics'))
    est = StateEstimator(machine, 5000.0, cfg)
    for k in range(30):
        t = 0.01 * k
        for s in samples_of(x, t, dt_imu=0.001, odom=True):
            est.add(s, t + 0.002)
    assert isinstance(samples_of(x, 0.0, odom=True)[1], OdomSample)
    np.testing.assert_allclose(est.x[[1, 2]], x[[1, 2]], atol=1e-4)
    assert est.stale_streams(0.29 + 0.1, 0.2) == []
    assert est.stale_streams(0.29 + 0.3, 0.2) == ['joints', 'odom', 'hydraulics']


def test_imu_mounting_offset_is_modelled(machine, run):
    """An IMU 1.2 m ahead of and 0.8 m above the pivot feels the centripetal and tangential
    accelerations; with its position configured the base is recovered as well."""
    r, scen = run
    pos = (1.2, 0.8)
    est = StateEstimator(machine, 5000.0, EstimatorConfig(streams=IMU_STREAMS, imu_position=pos))
    errs = _feed(est, r, scen, _events(r, imu_pos=pos))
    before = errs[errs[:, 4] < r.t_first_unload]
    # the lever arm adds the base's angular acceleration to what the IMU feels: a little
    # less precise than at the pivot, well within what a warning needs (~120 kN swing)
    assert np.abs(before[:, 1]).max() < 5e-4 and np.abs(before[:, 2]).max() < 5e3
    assert float(machine.P[K.GRAV]) == 9.81


def test_a_skid_rate_run_away_is_reset_not_the_state(machine):
    """A modelled skid rate beyond MAX_SKID_RATE (no sensor sees it) goes back to rest with its
    prior uncertainty at the next sample; the state is kept (not STALE), and counted. A heave
    rate beyond the plausible still drops the state."""
    from tipover_monitor.model.equilibrium import rest_state
    from tipover_monitor.monitor.estimator import INITIAL_STD
    from tipover_monitor.monitor.plausibility import MAX_SKID_RATE

    x = rest_state(machine, 0.9, -2.4)
    est = StateEstimator(machine, 5000.0, AT_PIVOT)
    for k in range(20):
        for s in samples_of(x, k * 0.01):
            est.add(s, k * 0.01 + 0.002)
    assert est.x is not None
    est.x[5] = est.s[BO.S_QD1] = 1.2 * MAX_SKID_RATE
    for s in samples_of(x, 0.2):
        est.add(s, 0.202)
    assert est.x is not None and est.n_lost == 0 and est.n_skid_resets == 1
    assert abs(est.x[5]) < 0.05
    assert est.Pc[BO.S_QD1, BO.S_QD1] == pytest.approx(INITIAL_STD[BO.S_QD1] ** 2, rel=0.5)
    est.x[6] = est.s[BO.S_QD2] = 2.5                       # heave rate: impossible
    for s in samples_of(x, 0.21):
        est.add(s, 0.212)
    assert est.x is None and est.n_lost == 1 and 'base rates' in est.lost
