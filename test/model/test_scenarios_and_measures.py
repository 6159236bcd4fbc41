# SPDX-License-Identifier: Apache-2.0
"""The built-in scenarios do what their files claim, the ground-model variants, the stability
measures at rest (where they have closed forms), the rated load, and the estimators."""

from pathlib import Path

import numpy as np
import pytest

from tipover_monitor.model import GROUND_MODELS, load_machine
from tipover_monitor.model.equilibrium import rest_state
from tipover_monitor.model.estimation import (
    BristleObserver,
    PayloadEstimator,
    joint_torques_from_pressures,
)
from tipover_monitor.model.load_chart import rated_load
from tipover_monitor.model.prediction import Predictor
from tipover_monitor.model.scenario import ScenarioError, load_scenario
from tipover_monitor.model.simulate import simulate
from tipover_monitor.model.valve_profile import ValveProfile


def _run(name: str, **overrides):
    s = load_scenario(name)
    m = load_machine(payload=s.payload, friction=s.friction, **overrides)
    return m, simulate(m, rest_state(m, s.q4, s.q5), s.profile, s.duration)


def test_pick_and_place_rear_lifts_for_a_while_and_returns() -> None:
    """Seed §3 / Fig. 8: the rear edge lifts for a while and returns, no overturn; the front
    edge does not lift; the base skids (seed ~75 mm). The values docs/model.md gives for this
    model (30.5 mm for 1.08 s, skid 77.8 mm), within 5 %."""
    m, r = _run('pick_and_place')
    assert r.status == 'ok'
    lift = r.measure('lift_rear')
    assert r.lift_edge == 'rear'
    assert lift.max() == pytest.approx(0.0305, rel=0.05)
    lifted_for = np.count_nonzero(lift > 0.0) * (r.t[1] - r.t[0])
    assert lifted_for == pytest.approx(1.08, rel=0.05)
    assert lift[-1] < 0.0  # down again at the end
    assert np.max(r.measure('lift_front')) < 0.0
    skid = r.q[-1, 0] - r.q[0, 0]
    assert skid == pytest.approx(-0.0778, rel=0.05)


def test_aggressive_overturns_and_slow_safe_keeps_both_edges_down() -> None:
    _, r = _run('aggressive')
    assert r.status == 'overturned' and r.lift_edge == 'rear'
    _, r = _run('slow_safe')
    assert r.status == 'ok' and np.isnan(r.t_first_lift)
    assert r.min_margin > 0.03


def test_safe_work_stays_well_above_the_warning_margin_and_returns() -> None:
    """config/scenarios/safe_work.yaml's claims: on the monitor's machine the margin stays at or
    above 0.38 (the warning margin is 0.25) and the arm ends within 0.1 rad of its start."""
    s, r = load_scenario('safe_work'), _run('safe_work')[1]
    assert r.status == 'ok' and r.min_margin >= 0.38
    assert abs(r.q[-1, 3] - s.q4) < 0.1 and abs(r.q[-1, 4] - s.q5) < 0.1


def test_ground_model_variants_differ_as_documented() -> None:
    """docs/model.md's pick-and-place table: eq. 17 (friction levers at the edge heights) stays
    within 1.5 mrad of the default's pitch and lifts as much; friction at the spring tops
    (virtual_work_edge) and the no-skid model (q1 held) about halve the rear lift."""
    runs = {gm: _run('pick_and_place', ground_model=gm)[1] for gm in GROUND_MODELS}
    vw, e17 = runs['virtual_work'], runs['eq17']
    assert np.all(runs['no_skid'].q[:, 0] == runs['no_skid'].q[0, 0])
    d_pitch = np.max(np.abs(e17.q[:, 2] - vw.q[:, 2]))
    assert 1e-5 < d_pitch < 1.5e-3
    lift = {gm: r.measure('lift_rear').max() for gm, r in runs.items()}
    assert lift['eq17'] == pytest.approx(lift['virtual_work'], rel=0.05)
    for gm in ('virtual_work_edge', 'no_skid'):
        assert 0.35 < lift[gm] / lift['virtual_work'] < 0.65, gm


def test_measures_at_rest() -> None:
    """At rest the ZMP is under the CoM, the force angles are the geometric angles between
    gravity and the CoM-to-edge lines, and the static margin is the CoM's distance to B."""
    m = load_machine()
    x = rest_state(m, 0.6, -1.8)
    r = simulate(m, x, ValveProfile.constant(0, 0), 0.02)
    meas = {k: r.measure(k)[0] for k in ('zmp', 'com_x', 'static_margin', 'fa_angle_front',
                                         'fa_angle_rear', 'force_angle', 'margin')}
    assert meas['zmp'] == pytest.approx(meas['com_x'], abs=1e-6)
    com = m.com(x[:5])
    a, b = m.edge_points(x[:5])
    th_front = np.arctan2(abs(b[2] - com[2]), abs(com[0] - b[0]))
    th_rear = np.arctan2(abs(com[2] - a[2]), abs(com[0] - a[0]))
    assert meas['fa_angle_front'] == pytest.approx(th_front, abs=1e-6)
    assert meas['fa_angle_rear'] == pytest.approx(th_rear, abs=1e-6)
    assert meas['force_angle'] == pytest.approx(min(th_front, th_rear), abs=1e-5)
    assert meas['static_margin'] == pytest.approx(min(b[2] - com[2], com[2] - a[2]), abs=1e-9)
    assert 0.0 < meas['margin'] < 1.0


def test_rated_load_is_75_percent_of_the_tipping_load() -> None:
    m = load_machine()
    rl = rated_load(m, 0.31, -1.06)
    # tipping load by hand: restoring moment of the bare machine about B / grapple lever
    bare = load_machine(payload=0.0)
    q = np.array([0.0, m.params.kinematics.x0, 0.0, 0.31, -1.06])
    bf = m.params.kinematics.bf
    tip = bare.total_mass * (bf - bare.com(q)[2]) / (bare.grapple_point(q)[2] - bf)
    assert rl.tipping == pytest.approx(tip, rel=1e-12)
    assert rl.rated == pytest.approx(min(0.75 * rl.tipping, 0.87 * rl.hydraulic))
    # the seed's 5000 kg is inside the rigid-base tipping load at the dumping pose; on the
    # compliant suspension the base pitches forward under load, so the compliant machine
    # stands at 90 % of the rigid tipping load but not at 103 % (compliance costs stability,
    # as the seed's ref. 2 found)
    assert 5000.0 < rl.tipping
    rest_state(load_machine(payload=0.9 * rl.tipping), 0.31, -1.06)
    with pytest.raises(ValueError, match='tips'):
        rest_state(load_machine(payload=1.03 * rl.tipping), 0.31, -1.06)


@pytest.mark.parametrize('true_payload', [0.0, 2000.0, 5000.0])
def test_payload_estimate_from_pressures(true_payload: float) -> None:
    """Payload from the simulated pressures and joint states only (prior 3000 kg)."""
    plant = load_machine(payload=true_payload)
    r = simulate(plant, rest_state(plant, 0.9, -2.4),
                 ValveProfile.from_segments([(0.5, 4.0, -0.4, 0.5)]), 6.0, sample_dt=0.01)
    est = PayloadEstimator(load_machine(), prior=3000.0)
    qdd = np.gradient(r.qd, r.t, axis=0)  # measured rates differentiated, as a node would
    for i in range(len(r.t)):
        tau = joint_torques_from_pressures(plant, r.q[i], r.qd[i], r.pressures[i])
        est.update(r.q[i], r.qd[i], qdd[i], tau, 0.01)
    assert est.valid
    assert abs(est.estimate - true_payload) < 300.0


def test_bristle_observer_tracks_the_model_bristles() -> None:
    m, r = _run('pick_and_place')
    obs = BristleObserver(m)
    z = np.array([obs.update(r.q[i], r.qd[i], 0.01) for i in range(len(r.t))])
    scale = m.params.friction.mu_s / m.params.friction.sigma0
    assert np.max(np.abs(z - r.z)) < 0.25 * scale


def test_predictor_and_what_ifs() -> None:
    s = load_scenario('aggressive')
    m = load_machine(payload=s.payload)
    x0 = rest_state(m, s.q4, s.q5)
    pr = Predictor(m, horizon=3.0)
    u = s.profile.at(1.0)
    p = pr.predict(x0, u)
    assert p.min_margin == 0.0 and p.unload_edge == 1 and p.t_unload > 0.5
    # the prediction's samples are the model's: margin and forces agree with each other
    np.testing.assert_allclose(p.margin, p.measures[:, 4], equal_nan=True)
    stop = pr.predict(x0, np.zeros(2))
    assert stop.min_margin > 0.1 and np.isnan(stop.t_unload)
    assert u[0] < 0.0 < u[1]  # boom down, stick out
    w = pr.what_if(x0, u, [(0, 1, 0.0), (1, 1, 0.0), (1, 1, 0.25)])
    assert len(w) == 3
    # boom up is not commanded: that variant is the nominal command, unloading as predicted
    assert w[0].t_unload == pytest.approx(p.t_unload, abs=pr.dt)
    # cutting the stick-out (the worsening direction) delays or prevents the unloading
    assert np.isnan(w[1].t_unload) or w[1].t_unload > p.t_unload


def test_bad_scenario_files(tmp_path: Path) -> None:
    cases = {
        'missing initial': 'duration: 5\nsegments: [{t0: 0, t1: 2, boom: 0, stick: 0}]\n',
        'out of range': ('initial: {q4: 0.5, q5: -1}\nduration: 5\n'
                         'segments: [{t0: 0.5, t1: 2, boom: 1.5, stick: 0}]\n'),
        'overlap': ('initial: {q4: 0.5, q5: -1}\nduration: 9\nsegments:\n'
                    '  - {t0: 0.5, t1: 3, boom: 0.1, stick: 0}\n'
                    '  - {t0: 2, t1: 4, boom: 0.1, stick: 0}\n'),
        'unknown key': 'initial: {q4: 0.5, q5: -1}\nduration: 5\nspeed: 3\nsegments: []\n',
    }
    words = {'missing initial': 'initial', 'out of range': 'segments[0].boom',
             'overlap': 'overlap', 'unknown key': 'speed'}
    for case, text in cases.items():
        p = tmp_path / f'{case.replace(" ", "_")}.yaml'
        p.write_text(text)
        with pytest.raises(ScenarioError) as err:
            load_scenario(p)
        assert str(p) in str(err.value) and words[case] in str(err.value), case


@pytest.mark.parametrize(('slope', 'friction'), [(0.0, None), (-0.15, 'high')])
def test_zmp_from_the_motion_is_where_the_ground_reaction_acts(slope, friction):
    """Newton-Euler for the whole machine: the ZMP computed from every body's motion (measures)
    is the point on the ground about which the ground forces (normal forces along x0 through
    the edges, friction at the tyre patches) have no moment, at every sample of a run that
    rocks the base and lifts the rear edge (default ground model: forces at those points)."""
    s = load_scenario('aggressive')
    m = load_machine(payload=s.payload, friction=friction, slope=slope)
    r = simulate(m, rest_state(m, s.q4, s.q5), s.profile, 4.0, sample_dt=0.01)
    k = m.params.kinematics
    q = r.q
    c3, s3 = np.cos(q[:, 2]), np.sin(q[:, 2])
    fn = r.normal_forces
    ff = r.friction_forces
    x_edge = np.column_stack([q[:, 0] - k.br * c3, q[:, 0] + k.bf * c3])
    y_patch = np.column_stack([q[:, 1] - k.br * s3, q[:, 1] + k.bf * s3]) - k.x0 * c3[:, None]
    zmp = ((x_edge * fn).sum(1) + (y_patch * ff).sum(1)) / fn.sum(1) - q[:, 0]
    assert np.max(r.measure('lift_rear')) > 0.0 and np.ptp(q[:, 2]) > 0.01
    np.testing.assert_allclose(r.measure('zmp'), zmp, rtol=0, atol=1e-6)


@pytest.mark.parametrize('true_payload', [1000.0, 5000.0])
def test_payload_estimate_is_valid_within_a_second_at_rest(true_payload: float) -> None:
    """At rest at the seed's start pose (q4 0.9, q5 -2.4: the load hangs close in, the least
    information per second of the working poses), prior 3000 kg: valid within 1 s, within 10 %
    of the truth (the prior's share then: 80 kg for 1000 kg). (Before: valid only after ~7.5 s
    at rest; until then the model kept the prior, and the limiter cut a 1000 kg extension to
    77 % for a 3000 kg machine.)"""
    plant = load_machine(payload=true_payload)
    r = simulate(plant, rest_state(plant, 0.9, -2.4), ValveProfile.constant(0.0, 0.0), 1.0,
                 sample_dt=0.01)
    est = PayloadEstimator(load_machine(), prior=3000.0)
    for i in range(len(r.t)):
        tau = joint_torques_from_pressures(plant, r.q[i], r.qd[i], r.pressures[i])
        est.update(r.q[i], r.qd[i], np.zeros(5), tau, 0.01)
    assert est.valid
    assert abs(est.estimate - true_payload) < 0.1 * true_payload
