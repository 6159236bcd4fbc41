# SPDX-License-Identifier: Apache-2.0
"""The limit search on the model: largest admissible command, cross-checked by independent
rollouts (``integrator.rollout`` on a fine command table made here); restoring directions
free; the operator's abrupt stop recognised and shaped; no safe stop recognised; the ensemble
never loosens a limit."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tipover_monitor.model import integrator as IN
from tipover_monitor.model import load_machine
from tipover_monitor.model.equilibrium import rest_state
from tipover_monitor.model.prediction import Predictor
from tipover_monitor.model.rhs import N_AUX
from tipover_monitor.model.scenario import load_scenario
from tipover_monitor.model.simulate import simulate
from tipover_monitor.model.state import N_X
from tipover_monitor.monitor import limit_search as LS

from .scenario_set import SCENARIOS

CFG = LS.LimitSearchConfig()
HOLD = 0.04 + CFG.act_latency


def state_of(scenario: str, t: float, payload: float | None = None) -> tuple:
    s = load_scenario(scenario)
    m = load_machine(payload=payload if payload is not None else s.payload)
    r = simulate(m, rest_state(m, s.q4, s.q5), s.profile, t, dt=1e-3, sample_dt=0.01)
    return Predictor(m, horizon=3.0, dt=3e-3, sample_dt=0.05), r.x[-1], s.profile.at(t)


def independent(pred: Predictor, x0: np.ndarray, u0: np.ndarray, cand: np.ndarray,
                rate: float, hold: float, t_end: float) -> tuple[float, float]:
    """(min margin, first unload) of the candidate profile written out at 1 ms from its
    definition (move towards cand at the rate until hold, then to zero), not from braking.py."""
    t = np.arange(0.0, t_end, 1e-3)
    uv = np.zeros((t.size, 2))
    for a in (0, 1):
        v = u0[a]
        for i, ti in enumerate(t):
            target = cand[a] if ti < hold else 0.0
            if ti < hold and (v == 0.0 or (target * v > 0 and abs(target) >= abs(v))):
                v = target
            elif abs(target - v) <= rate * 1e-3:
                v = target
            else:
                v += math.copysign(rate * 1e-3, target - v)
            uv[i, a] = v
    n = int(round(t_end / pred.dt))
    s = np.empty(IN.N_SUMMARY)
    IN.rollout(np.ascontiguousarray(x0), 0.0, t, uv, pred.dt, n, n, pred.machine.P,
               np.empty((2, N_X)), np.empty((2, N_AUX)), s)
    return float(s[IN.S_MIN_MARGIN]), float(s[IN.S_T_UNLOAD])


def test_at_rest_the_limits_are_the_largest_admissible_starts():
    """The arm at rest: each worsening direction is limited to the largest start (of 1, 0.5,
    0.25, 0.1) that, held and braked, keeps the margin, checked by an independent rollout;
    moving back stays open."""
    pred, x, _ = state_of('aggressive', 0.3, payload=6500.0)
    res = LS.search([pred], x, np.zeros(2), True, HOLD, CFG)
    assert not res.soft_stop and not res.no_safe_stop
    back = LS.restoring(x, pred.machine.P, True)
    starts = {d.actuator: d for d in res.limits if d.direction != back[d.actuator]}
    assert set(starts) == {0, 1}
    rate = CFG.brake_rates[len(CFG.brake_rates) // 2]
    for a, d in starts.items():
        assert abs(d.command) in (0.0, *LS.REST_FRACTIONS)
        if d.command != 0.0:
            c = np.zeros(2)
            c[a] = d.command
            m, tu = independent(pred, x, np.zeros(2), c, rate, HOLD, HOLD + 1 / rate + 1.1)
            assert not math.isfinite(tu) and m >= CFG.safe_margin - 0.01
        assert abs(d.command) < 1.0                           # 6500 kg: not a full start
    assert all(abs(d.command) >= CFG.restore_floor for d in res.limits
               if d.direction == back[d.actuator])


def test_limit_is_the_largest_admissible_command_by_independent_rollouts():
    """Early in the aggressive extension (5000 kg), model alone: the limit found is admissible
    and a command 0.05 larger is not, both checked by rollouts written out here."""
    pred, x, u = state_of('aggressive', 0.65)
    res = LS.search([pred], x, u, True, HOLD, CFG)
    lims = {d.actuator: d for d in res.limits if d.direction == np.sign(u[d.actuator])}
    assert set(lims) == {0, 1} and all(d.candidate is not None for d in lims.values())
    cmd = np.array([lims[0].command, lims[1].command])
    assert np.all(np.abs(cmd) < 1.0)                          # a limit, not free
    assert np.all(np.sign(cmd[np.abs(cmd) > 0]) == np.sign(u[np.abs(cmd) > 0]))
    k = abs(cmd[1] / u[1])
    t_end = HOLD + np.abs(u).max() / res.brake_rate + CFG.settle_time + 0.1
    m_ok, tu_ok = independent(pred, x, u, u * k, res.brake_rate, HOLD, t_end)
    assert not math.isfinite(tu_ok) and m_ok >= CFG.safe_margin - 0.01
    m_more, tu_more = independent(pred, x, u, u * (k + 0.05 / abs(u[1])), res.brake_rate, HOLD,
                                  t_end)
    assert math.isfinite(tu_more) or m_more < CFG.safe_margin + 0.01
    assert abs(lims[1].candidate.min_margin - m_ok) < 0.02


def test_restoring_directions_stay_free():
    """Boom up + stick in from far out (the CoM moves back): nothing to cut; the other
    directions (boom down, stick out) are the worsening ones, not commanded: each limited to
    its largest admissible start (a full stick-out; half a boom-down, reversing the boom),
    checked by independent rollouts."""
    pred, x, u = state_of(str(SCENARIOS / 'retract_safe.yaml'), 1.5)
    assert u[0] > 0 and u[1] < 0
    assert LS.worsening(x, u, pred.machine.P, True) == [False, False]
    res = LS.search([pred], x, u, True, HOLD, CFG)
    back = {(d.actuator, d.command) for d in res.limits if d.direction == np.sign(u[d.actuator])}
    assert back == {(0, 1.0), (1, -1.0)}
    starts = [d for d in res.limits if d.direction != np.sign(u[d.actuator])]
    assert sorted(d.actuator for d in starts) == [0, 1]
    assert next(d for d in starts if d.actuator == 1).command == 1.0
    t_end = HOLD + 1.0 / res.brake_rate + CFG.settle_time + 0.1
    for d in starts:
        assert abs(d.command) in LS.REST_FRACTIONS
        c = u.copy()
        c[d.actuator] = d.command
        m, tu = independent(pred, x, u, c, res.brake_rate, HOLD, t_end)
        assert not math.isfinite(tu) and m >= CFG.safe_margin - 0.01


def test_a_reversal_from_a_move_back_towards_the_edge_is_not_free():
    """The aggressive extension's state at 0.9 s (5000 kg, rear edge near lifting) with the
    arm moving back (boom up, stick in): boom down and stick out are not commanded, and are
    limited to their largest admissible start from the move back (REST_FRACTIONS or 0),
    checked by independent rollouts; a full reversal is not admissible. (Stress trial 00187
    overturned with the limiter: a full-speed reversal from a move back passed, free.)"""
    pred, x, u = state_of('aggressive', 0.9)
    back_u = -0.5 * np.sign(u)
    assert LS.worsening(x, back_u, pred.machine.P, True) == [False, False]
    res = LS.search([pred], x, back_u, True, HOLD, CFG)
    starts = {d.actuator: d for d in res.limits if d.direction == np.sign(u[d.actuator])}
    assert set(starts) == {0, 1}
    t_end = HOLD + 1.0 / res.brake_rate + CFG.settle_time + 0.1
    for a, d in starts.items():
        assert abs(d.command) in (0.0, *LS.REST_FRACTIONS) and abs(d.command) < 1.0
        c = back_u.copy()
        c[a] = np.sign(u[a])
        m, tu = independent(pred, x, back_u, c, res.brake_rate, HOLD, t_end)
        assert math.isfinite(tu) or m < CFG.safe_margin + 0.01       # full: not admissible
        if d.command != 0.0:
            c[a] = d.command
            m, tu = independent(pred, x, back_u, c, res.brake_rate, HOLD, t_end)
            assert not math.isfinite(tu) and m >= CFG.safe_margin - 0.01


def test_abrupt_operator_stop_is_recognised_and_a_safe_braking_chosen():
    """A full-speed boom up with 6200 kg: letting go of the joystick lifts the rear edge some
    0.55 s later; a shaped stop does not."""
    pred, x, u = state_of(str(SCENARIOS / 'boom_up_abrupt_stop.yaml'), 1.4)
    res = LS.search([pred], x, u, True, HOLD, CFG)
    assert res.abrupt_stop is not None and not res.abrupt_stop.admissible
    assert res.soft_stop and not res.no_safe_stop
    assert res.brake_rate < LS.BR.ABRUPT_RATE and res.brake_stop.admissible
    t_end = np.abs(u).max() / res.brake_rate + CFG.settle_time
    m, tu = independent(pred, x, u, np.zeros(2), res.brake_rate, 0.0, t_end)
    assert not math.isfinite(tu) and m >= CFG.safe_margin - 0.01


def test_no_safe_stop_is_flagged_and_the_worsening_motions_stopped():
    """The aggressive extension at full speed (1.3 s): every braking profile unloads the rear
    edge; the result says so and stops the worsening motions with the least harmful one."""
    pred, x, u = state_of('aggressive', 1.3)
    res = LS.search([pred], x, u, True, HOLD, CFG)
    assert res.no_safe_stop
    worse = [d for d in res.limits if d.direction == np.sign(u[d.actuator])]
    assert len(worse) == 2
    assert all(d.command == 0.0 and not d.candidate.admissible for d in worse)
    back = [d for d in res.limits if d.direction != np.sign(u[d.actuator])]
    assert all(abs(d.command) >= CFG.restore_floor for d in back)   # moving back stays open
    stops = {r: independent(pred, x, u, np.zeros(2), r, 0.0, 3.0) for r in CFG.brake_rates}
    best = max(stops, key=lambda r: (not math.isfinite(stops[r][1]), stops[r][1]))
    assert res.brake_rate == pytest.approx(best)


def test_the_ensemble_never_loosens_a_limit():
    """Worst case over the model and a heavier plant: never above the model's own limit."""
    light, x, u = state_of('aggressive', 0.62, payload=4000.0)
    heavy = Predictor(load_machine(payload=5000.0), horizon=3.0, dt=3e-3, sample_dt=0.05)
    alone = LS.search([light], x, u, True, HOLD, CFG)
    both = LS.search([light, heavy], x, u, True, HOLD, CFG)
    def key(d):
        return (d.actuator, d.direction)

    for a, b in zip(sorted(alone.limits, key=key), sorted(both.limits, key=key), strict=True):
        assert key(a) == key(b)
        assert abs(b.command) <= abs(a.command) + 1e-9
    assert both.n_rollouts > alone.n_rollouts


def test_heavier_payload_is_the_worse_side_for_the_rear_edge():
    """What lets the ensemble keep only the heavier member when the rear edge is at risk:
    along the aggressive extension, holding then braking any grid candidate keeps no more
    margin with more payload."""
    for t in (0.62, 0.9):
        _, x, u = state_of('aggressive', t)
        preds = [Predictor(load_machine(payload=m), horizon=3.0, dt=3e-3, sample_dt=0.05)
                 for m in (4000.0, 5000.0, 6000.0)]
        for k in (1.0, 0.5, 0.0):
            cands = [LS._Batch([p], x, CFG).run(u, [u * k], HOLD, [2.0])[0] for p in preds]
            for light, heavy in zip(cands[:-1], cands[1:], strict=True):
                if math.isfinite(light.t_unload) and math.isfinite(heavy.t_unload):
                    # both unload: the heavier no later than 10 ms after (its arm accelerates
                    # a little slower; measured 6 ms later at full command)
                    assert heavy.t_unload <= light.t_unload + 0.01, (t, k, cands)
                else:
                    assert heavy.score <= light.score + 1e-3, (t, k, cands)


def test_a_candidate_that_fails_on_the_worse_member_is_not_rolled_out_again():
    """The batch rolls out the worse side first and the model only for what it admitted: the
    verdicts are those of rolling every member out (each alone here), with fewer rollouts."""
    light, x, u = state_of('aggressive', 0.62, payload=4000.0)
    heavy = Predictor(load_machine(payload=5000.0), horizon=3.0, dt=3e-3, sample_dt=0.05)
    cands = [u * k for k in (1.0, 0.75, 0.5, 0.25, 0.0)]
    both = LS._Batch([light, heavy], x, CFG)
    got = both.run(u, cands, HOLD, [2.0] * len(cands))
    alone = [LS._Batch([p], x, CFG).run(u, cands, HOLD, [2.0] * len(cands))
             for p in (light, heavy)]
    for i, c in enumerate(got):
        assert c.admissible == (alone[0][i].admissible and alone[1][i].admissible), i
        if c.admissible:
            assert c.min_margin == pytest.approx(min(a[i].min_margin for a in alone))
    assert any(c.admissible for c in got) and not all(c.admissible for c in got)
    assert both.count == len(cands) + sum(a.admissible for a in alone[1])


def test_the_first_admissible_of_a_list_is_the_largest_admissible_of_all():
    """``_Batch.first`` (rolls out largest first, stops at the first admissible) picks what
    rolling every candidate out would pick, with the same figures for it."""
    for t, scale in ((0.62, 1.0), (0.9, 1.0), (0.9, -0.5)):
        pred, x, u = state_of('aggressive', t)
        u = u * scale
        cands = [u * k for k in (1.0, 0.75, 0.5, 0.25, 0.1, 0.0)]
        full = LS._Batch([pred], x, CFG).run(u, cands, HOLD, [2.0] * len(cands))
        part = LS._Batch([pred], x, CFG).first(u, cands, HOLD, [2.0] * len(cands))
        ok = [i for i, c in enumerate(full) if c.admissible]
        assert len(part) == (ok[0] + 1 if ok else len(full)), t
        for a, b in zip(full, part, strict=False):
            assert (a.admissible, a.min_margin, a.t_unload) == (b.admissible, b.min_margin,
                                                                 b.t_unload)


def test_a_restoring_direction_never_falls_below_the_floor():
    """Even where no move back is admissible (the aggressive extension at full speed), the
    restoring directions keep ``restore_floor``, whatever it is set to."""
    from dataclasses import replace

    pred, x, u = state_of('aggressive', 1.3)
    for floor in (0.25, 0.75):
        res = LS.search([pred], x, u, True, HOLD, replace(CFG, restore_floor=floor))
        back = [d for d in res.limits if d.direction != np.sign(u[d.actuator])]
        assert len(back) == 2 and all(abs(d.command) >= floor for d in back), floor


def test_a_restoring_start_that_lifts_as_a_step_is_made_a_soft_start():
    """7 t held at q4 0.6, q5 -1.85 (standing at a margin of 0.085): a step stick-in to the
    floor (0.25), held and braked, unloads the rear edge (the reaction of accelerating the
    load); the search then tries the same starts as soft starts, marks the direction, and its
    candidate (the rise at ``RISE_RATE`` during the hold, then braked) is admissible by an
    independent rollout of that profile. The boom's restoring direction here (up) passes as a
    step or as a soft start, and the worsening directions are steps as before."""
    from tipover_monitor.monitor import braking as BR

    m = load_machine(payload=7000.0)
    x = rest_state(m, 0.6, -1.85)
    pred = Predictor(m, horizon=3.0, dt=3e-3, sample_dt=0.05)
    u = np.zeros(2)
    back = LS.restoring(x, m.P, True)
    assert back[1] == -1                                   # stick in restores
    step = np.array([0.0, -CFG.restore_floor])
    m_step, tu_step = independent(pred, x, u, step, 1.0, HOLD, HOLD + 1.5)
    assert math.isfinite(tu_step)                          # the step to the floor unloads
    res = LS.search([pred], x, u, True, HOLD, CFG)
    stick_in = next(d for d in res.limits if d.actuator == 1 and d.direction == -1)
    assert stick_in.rise == BR.RISE_RATE and stick_in.candidate.admissible
    assert abs(stick_in.command) >= CFG.restore_floor
    # the candidate written out: rising at RISE_RATE until the hold, then braked
    v_hold = min(abs(stick_in.command), BR.RISE_RATE * HOLD)
    t = np.arange(0.0, HOLD + v_hold / res.brake_rate + CFG.settle_time, 1e-3)
    uv = np.zeros((t.size, 2))
    uv[:, 1] = -np.where(t <= HOLD, np.minimum(BR.RISE_RATE * t, v_hold),
                         np.maximum(v_hold - res.brake_rate * (t - HOLD), 0.0))
    n = int(round(t[-1] / pred.dt))
    s = np.empty(IN.N_SUMMARY)
    IN.rollout(np.ascontiguousarray(x), 0.0, t, uv, pred.dt, n, n, m.P, np.empty((2, N_X)),
               np.empty((2, N_AUX)), s)
    assert not math.isfinite(s[IN.S_T_UNLOAD]) and s[IN.S_MIN_MARGIN] >= CFG.safe_margin - 0.01
    worsening = [d for d in res.limits if d.direction != back[d.actuator]]
    assert worsening and all(math.isinf(d.rise) for d in worsening)
    entries = LS.search_entries(res, u)
    marked = [(w.actuator, w.direction) for w in entries if w.rise_rate > 0]
    assert (1, -1) in marked and all(d == back[a] for a, d in marked)
