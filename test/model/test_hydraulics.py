# SPDX-License-Identifier: Apache-2.0
"""Hydraulic sign and size checks: what each valve command does to the chambers and the arm,
the piston speed the pump flow gives, the spool lag, and the relief capping a stalled
cylinder. Expectations from the circuit, not from the code: the meter-in chamber fills, the
grapple goes where the operator asked, speed = flow / area."""

import math

import numpy as np
import pytest

from tipover_monitor.model import load_machine
from tipover_monitor.model.equilibrium import rest_state
from tipover_monitor.model.simulate import simulate
from tipover_monitor.model.state import I_P_BH, I_P_BR, I_P_SH, I_P_SR, I_S_BOOM
from tipover_monitor.model.valve_profile import ValveProfile

Q4, Q5 = 0.5, -1.6
UP, FWD = 0, 2  # frame-0 axes


@pytest.fixture(scope='module')
def at_rest():
    m = load_machine()
    return m, rest_state(m, Q4, Q5)


# command, chamber that must rise, chamber that must fall (meter-out to tank), grapple axis and
# direction it must move
CASES = {
    'boom up': ((0.6, 0.0), I_P_BH, I_P_BR, UP, +1),
    'boom down': ((-0.6, 0.0), I_P_BR, I_P_BH, UP, -1),
    'stick out': ((0.0, 0.6), I_P_SR, I_P_SH, FWD, +1),
    'stick in': ((0.0, -0.6), I_P_SH, I_P_SR, FWD, -1),
}


@pytest.mark.parametrize('case', list(CASES))
def test_command_fills_the_meter_in_chamber_and_moves_the_grapple(at_rest, case):
    """u_boom > 0 is boom up (extends the boom cylinders: pump to the head side), u_stick > 0
    stick out (retracts the stick cylinder: pump to the rod side); the grapple follows."""
    m, x0 = at_rest
    u, rises, falls, axis, sign = CASES[case]
    r = simulate(m, x0, ValveProfile.constant(*u), 1.0, sample_dt=0.01)
    i = int(np.searchsorted(r.t, 0.05))  # 50 ms: the spool has opened, the arm barely moved
    assert r.pressures[i, rises - I_P_BH] > x0[rises] + 0.5e6, case
    assert r.pressures[i, falls - I_P_BH] < x0[falls], case
    move = m.grapple_point(r.q[-1]) - m.grapple_point(x0[:5])
    assert sign * move[axis] > 0.2, (case, move)


def test_boom_speed_is_pump_flow_over_piston_area(at_rest):
    """Boom up at u = 0.6 alone (no flow sharing: demand < pump): the head side takes
    Q_max e at the LS margin, e = (u - db) / (1 - db), so the rod moves at Q_max e / A_head
    (less what compressing the oil takes)."""
    m, x0 = at_rest
    h = m.params.hydraulics
    u = 0.6
    e = (u - h.spool_deadband) / (1.0 - h.spool_deadband)
    assert h.boom.max_flow * e < h.q_pump
    r = simulate(m, x0, ValveProfile.constant(u, 0.0), 1.5, sample_dt=0.01)
    # over 0.5-1.5 s: the pumped volume fills the swept volume plus what the oil column's
    # compression takes (V_h / beta dp_h, ~2 % here: the column swings at ~1.3 Hz); leakage
    # (1e-13 m^3/(s Pa)) is 0.03 % of the flow
    i, j = np.searchsorted(r.t, [0.5, 1.5])
    y = r.cylinder_lengths[:, 0] - h.boom.closed_length
    v_h = h.boom.dead_volume + h.boom.area_head * 0.5 * (y[i] + y[j])
    compressed = v_h / h.bulk_modulus * (r.pressures[j, 0] - r.pressures[i, 0])
    pumped = h.boom.max_flow * e * (r.t[j] - r.t[i])
    assert h.boom.area_head * (y[j] - y[i]) == pytest.approx(pumped - compressed, rel=2e-3)


def test_spool_is_a_first_order_lag(at_rest):
    m, x0 = at_rest
    tau = m.params.hydraulics.spool_time_constant
    r = simulate(m, x0, ValveProfile.constant(0.8, -0.4), 4 * tau, dt=1e-4, sample_dt=tau)
    want = np.outer(1.0 - np.exp(-r.t / tau), [0.8, -0.4])
    np.testing.assert_allclose(r.x[:, I_S_BOOM:I_S_BOOM + 2], want, atol=2e-4)


def test_relief_caps_a_stalled_cylinder(at_rest):
    """Boom up held into the end stop: the pump keeps pushing, the head pressure stops at the
    relief setting (not above, not far below)."""
    m, x0 = at_rest
    h = m.params.hydraulics
    r = simulate(m, x0, ValveProfile.constant(1.0, 0.0), 6.0, sample_dt=0.01)
    assert r.status == 'ok'
    stalled = r.cylinder_lengths[-50:, 0] - h.boom.closed_length
    assert np.all(stalled > h.boom.stroke - 0.01)     # at the end of its stroke
    p_head = r.pressures[-50:, 0]
    assert np.all(p_head < 1.02 * h.p_relief)
    assert np.all(p_head > 0.95 * h.p_relief)


def test_rest_state_refuses_a_pose_beyond_an_end_stop():
    """A pose with a cylinder past its stroke is no rest (the stop's spring throws the arm
    back: 14 stress trials started at q4 0.97-1.0 rad and lifted an edge in the first tenths
    of a second); the error names the joint. The boom's stop at ~0.94 rad, the stick's at
    ~-2.68 rad, from the pin geometry written out here."""
    m = load_machine()
    hyd = m.params.hydraulics
    for cyl, inside, outside in ((hyd.boom, 0.93, 0.96), (hyd.stick, -2.66, -2.70)):
        def extension(theta, cyl=cyl):
            c, s = math.cos(theta), math.sin(theta)
            bx, by = cyl.pin_child
            return math.hypot(c * bx - s * by - cyl.pin_parent[0],
                              s * bx + c * by - cyl.pin_parent[1]) - cyl.closed_length
        assert 0.0 <= extension(inside) <= cyl.stroke < extension(outside)
    rest_state(m, 0.93, -2.66)
    with pytest.raises(ValueError, match='boom q4 = 0.9600 rad .* beyond its end stop'):
        rest_state(m, 0.96, -2.4)
    with pytest.raises(ValueError, match='stick q5 = -2.7000 rad'):
        rest_state(m, 0.5, -2.70)
