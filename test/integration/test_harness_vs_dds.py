# SPDX-License-Identifier: Apache-2.0
"""The campaign's closed loop (ROS-free, virtual clock: ``harness.ClosedLoop`` on the plant
package's ``SimulatedPlant``) against the live system over DDS (simulator, predictor and
warning nodes) on the same scenario, the same plant and the same sensor seed (the realistic
profile, seed 0: the simulator node's defaults): the same lift-off, the same first warning and
the same levels, within the timing jitter of DDS (a command acts 0-1 plant tick after it
arrives live; samples, predictions and risk outputs are scheduled by the OS, not by a queue).

Both timelines are aligned on the plant's own record: the first instant the plant holds half
its largest command (``sim/ground_truth`` live, the harness's applied command)."""

from __future__ import annotations

import numpy as np
import pytest
from test_system import play, probe, start_monitor  # noqa: F401  (probe: a fixture)
from tipover_msgs.msg import TipOverRisk

from tipover_monitor.conversions.stamps import stamp_to_seconds
from tipover_monitor.monitor.codes import NOT_KNOWN, WARNING, level_known

SHIFT = 0.25      # s: a live level counts as agreeing if the harness had it within this
LIFT_TOL = 0.1    # s: first lift-off, live vs harness
WARN_TOL = 0.3    # s: first WARNING-or-worse
# s the monitor runs before the profile, on both sides: its payload estimate converges from the
# prior meanwhile (live, a profile started within ~1 s of the first output once gave a WARNING
# before the first command that the harness, 1 s in, did not have)
LEAD_IN = 3.0


def _onset(t: np.ndarray, u: np.ndarray) -> float:
    """The first instant the plant holds half its largest command: a level crossing, not the
    first non-zero command (live, the first commands of the ramp can be lost while the player
    and the simulator are still matching: seen once, the lift-off then 0.29 s "early")."""
    a = np.abs(u).max(axis=1)
    return float(t[a >= 0.5 * a.max()][0])


def _harness(name: str):
    from tipover_monitor.harness.loop import ClosedLoop, LoopTiming
    from tipover_monitor.harness.plants import SimulatedPlant
    from tipover_monitor.model.scenario import load_scenario
    from tipover_monitor.plant.config import SimulatorConfig

    s = load_scenario(name)
    plant = SimulatedPlant(SimulatorConfig(scenario=name, seed=0))
    r = ClosedLoop(s, limiter=False, plant=plant, timing=LoopTiming(lead_in=LEAD_IN)).run()
    t_cmd = _onset(r.t, r.u_applied)
    lifted = r.lift_rear > 0.0
    t_lift = float(r.t[lifted][0]) - t_cmd if lifted.any() else np.nan
    return r.risk_t - t_cmd, r.risk_level.astype(int), t_lift


def _profile_held(name: str, t: np.ndarray, u: np.ndarray, t_cmd: float,
                  t_end: float) -> float:
    """Longest stretch (s) up to ``t_end`` in which the command the live plant held (``u`` at
    ``t``, from ``sim/ground_truth``) was more than 0.1 away from the scenario's profile at the
    same time after the onset: a plant that lost its commands for a while (a starved player:
    the simulator's command timeout then zeroes them, an abrupt stop) did not play the
    harness's scenario."""
    from tipover_monitor.model.scenario import load_scenario

    prof = load_scenario(name).profile
    tt = np.linspace(0.0, prof.times[-1], 20001)
    pu = np.array([prof.at(x) for x in tt])
    p_onset = _onset(tt, pu)
    off = np.array([np.abs(np.asarray(prof.at(min(max(x - t_cmd + p_onset, 0.0),
                                                      prof.times[-1]))) - ui).max() > 0.1
                    for x, ui in zip(t, u, strict=True)]) & (t <= t_end)
    longest, start = 0.0, None
    for x, o in zip(t, off, strict=True):
        if o and start is None:
            start = x
        elif not o and start is not None:
            longest, start = max(longest, x - start), None
    return max(longest, (t[-1] - start) if start is not None else 0.0)


def _live_once(launch_process, probe, name: str):  # noqa: F811
    start_monitor(launch_process, probe, name)
    probe.spin_for(LEAD_IN)
    play(launch_process, probe, name)
    gts = [(stamp_to_seconds(m.header.stamp), m) for _, m in probe.msgs['sim/ground_truth']]
    tg = np.array([t for t, _ in gts])
    ug = np.array([(m.command_boom, m.command_stick) for _, m in gts])
    t_cmd = _onset(tg, ug)
    lifts = [t for t, m in gts if m.lift_rear > 0.0 and t >= t_cmd]
    t_lift = lifts[0] - t_cmd if lifts else np.nan
    risk = [(stamp_to_seconds(m.header.stamp) - t_cmd, int(m.level))
            for _, m in probe.msgs['tipover/risk']]
    t = np.array([a for a, _ in risk])
    lv = np.array([b for _, b in risk])
    t_stop = t_cmd + (t_lift if np.isfinite(t_lift) else np.inf)
    return t, lv, t_lift, _profile_held(name, tg, ug, t_cmd, t_stop)


def _live(launch_process, probe, name: str):  # noqa: F811
    """The live run; once more if its plant did not hold the scenario's commands up to the
    lift-off (seen once in CI with the whole suite on 2 cores: the live rear edge lifted
    0.58 s before the harness's, every warning agreeing): that run compares another input,
    not another loop. A second such run fails the test."""
    t, lv, t_lift, lost = _live_once(launch_process, probe, name)
    if lost > 0.06:
        print(f'{name}: the live plant left the profile for {lost:.3f} s before the lift-off '
              '(commands starved); running the live side once more')
        launch_process.stop_all()
        for topic in probe.msgs:
            probe.msgs[topic] = []
        t, lv, t_lift, lost = _live_once(launch_process, probe, name)
    print(f'{name}: the live plant off the profile for at most {lost:.3f} s before the lift-off')
    assert lost <= 0.06, f'the live plant left the profile for {lost:.3f} s before the lift-off'
    return t, lv, t_lift


def _warned(lv: np.ndarray) -> np.ndarray:
    """WARNING, DANGER or TIPPING (not STALE/UNKNOWN)."""
    return (lv >= WARNING) & np.array([level_known(int(v)) for v in lv], dtype=bool)


def _first_warning(t: np.ndarray, lv: np.ndarray) -> float:
    w = _warned(lv) & (t >= -0.5)
    return float(t[w][0]) if w.any() else np.nan


@pytest.mark.parametrize('name', ['aggressive', 'pick_and_place'])
def test_the_campaign_loop_and_the_live_system_agree(launch_process, probe, name):  # noqa: F811
    ht, hl, h_lift = _harness(name)
    lt, ll, l_lift = _live(launch_process, probe, name)
    end = min(ht[-1], lt[-1])
    rise_end = min(h_lift, l_lift) + 0.5
    exact = _agreement(ht, hl, lt, ll, -0.5, end)
    rise = _agreement(ht, hl, lt, ll, -0.5, rise_end)
    warned = _agreement(ht, _warned(hl), lt, _warned(ll), -0.5, end, ll)
    h_warn, l_warn = _first_warning(ht, hl), _first_warning(lt, ll)
    print(f'{name}: first lift-off {l_lift:.3f} s live, {h_lift:.3f} s harness; first warning '
          f'{l_warn:.3f} / {h_warn:.3f} s (from the onset); of the live outputs within {SHIFT} s '
          f'of the harness: WARNING-or-not {100 * warned:.1f} %, the level {100 * rise:.1f} % up '
          f'to 0.5 s after the lift-off and {100 * exact:.1f} % over the run')
    assert np.isfinite(l_lift) and np.isfinite(h_lift)
    assert abs(l_lift - h_lift) <= LIFT_TOL
    assert abs(l_warn - h_warn) <= WARN_TOL
    assert warned >= 0.95
    # the levels themselves differ where the estimate is least sure or a quantity hovers at a
    # threshold, and the differences seen are on the safe side live: after the aggressive
    # run's abrupt full-speed start the live estimate (3 of 4 runs) reports the rear edge
    # unloaded (TIPPING) for ~0.5 s a second before it lifts, where the harness says DANGER
    # (the live abrupt-start error of docs/estimation.md); on the pick-and-place the predicted
    # unload time hovers at danger_time (WARNING/DANGER) during the approach, and after the
    # landing, the load held near the limit (true margin 0.085), the rest re-lock falls at
    # other instants. Seen over ~25 live runs: 56-100 % up to the lift-off, 72-99 % over the
    # run; the floors catch a loop that is no longer the nodes' (a harness all SAFE, levels
    # off by seconds), not that flicker
    assert rise >= 0.4 and exact >= 0.6
    assert TipOverRisk.LEVEL_TIPPING in ll and TipOverRisk.LEVEL_TIPPING in hl


def _agreement(ht: np.ndarray, hl: np.ndarray, lt: np.ndarray, ll: np.ndarray, t0: float,
               t1: float, levels: np.ndarray | None = None) -> float:
    """Share of the live outputs (known ``levels``, default ``ll``; t0..t1) whose value ``ll``
    the harness's ``hl`` took within ``SHIFT`` s."""
    lv = ll if levels is None else levels
    sel = (lt >= t0) & (lt <= t1) & ~np.isin(lv, NOT_KNOWN)
    agree = [bool(np.any(hl[(ht >= t - SHIFT) & (ht <= t + SHIFT)] == v))
             for t, v in zip(lt[sel], ll[sel], strict=True)]
    return float(np.mean(agree)) if agree else 0.0
