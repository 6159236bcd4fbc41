# SPDX-License-Identifier: Apache-2.0
"""Offline analysis of the sample bags (recorded live over DDS with the realistic sensors)
reproduces the live risk timeline up to the first lift-off: WARNING-or-worse or not the same
>= 98 % of the time, the exact level equal >= 60 % and within +/- 0.25 s >= 75 %, first
WARNING within 0.25 s of the live one, the same highest level. The exact level counts SAFE vs
CAUTION too: with the payload estimate valid 0.6 s after start (2026-12-16) the model carries
the 5000 kg from the start, and the machine standing before the profile sits at a min margin
of ~0.38-0.43, in the caution band's hysteresis, where the live and the offline predictor
flip between SAFE and CAUTION at instants set by the samples each took (measured on the
bags of 2026-12-16 12:34: 69-95 % equal, 81-96 % within 0.25 s, 99.8-100 % WARNING-or-not;
the bags of the morning, on the 3000 kg prior, stood at SAFE: 91.5-95.6 / 98.4-99.9 %).
After a lift-off the machine rests near its limit (or lies on its side) and the level hovers
at a threshold; over the whole run they agree >= 55 % (measured 76-90 %)."""

from __future__ import annotations

from bagtools import BAGS, mcap_messages
import pytest

from tipover_monitor.bag import analyze, bagio

AGREE_EXACT = 0.60
AGREE_WITHIN_TOL = 0.75
AGREE_WARNED = 0.98        # WARNING-or-worse or not, before the first lift-off
FIRST_WARNING_TOL = 0.25   # s
AGREE_AFTER = 0.55         # the whole run, lift-off and what follows included


@pytest.mark.parametrize('name', ['pick_and_place', 'aggressive', 'low_friction'])
def test_offline_reproduces_live_risk(name, tmp_path):
    out = tmp_path / 'an'
    args = analyze.build_parser().parse_args(
        [str(BAGS / name), '-o', str(out), '-q'] + (['--no-report'] if name != 'aggressive'
                                                    else []))
    s = analyze.analyze(args)
    print(s.text())
    c = s.live_vs_offline
    assert c, 'no live risk timeline compared'
    if 'exact_before_lift' in c:
        assert c['warned_before_lift'] >= AGREE_WARNED, c
        assert c['exact_before_lift'] >= AGREE_EXACT, c
        assert c['within_tol_before_lift'] >= AGREE_WITHIN_TOL, c
        assert c['exact'] >= AGREE_AFTER, c
    else:
        assert c['warned'] >= AGREE_WARNED, c
        assert c['exact'] >= AGREE_EXACT and c['within_tol'] >= AGREE_WITHIN_TOL, c
    assert s.first_warning is not None and s.live_first_warning is not None
    assert abs(s.first_warning - s.live_first_warning) <= FIRST_WARNING_TOL
    assert c['max_level_live'] == c['max_level_offline']
    assert s.n_failed == 0 and s.n_predictions > 10 * s.duration
    # the output bag: offline results + the live ones kept under /live, readable by both
    with bagio.BagReader(out) as r:
        assert {'/tipover/prediction', '/tipover/risk', '/tipover/command_limits',
                '/joint_states'} <= set(r.topics)
        # a bag recorded with an older tipover_msgs release keeps its live outputs only where
        # their definition is today's (the summary names the others)
        for live in ('/tipover/risk', '/tipover/command_limits'):
            assert (live in s.not_copied) != ('/live' + live in r.topics), live
        n_risk = r.topics['/tipover/risk'].count
        levels = [r.decode(t, raw).level for t, _, raw in r.messages([r.topics['/tipover/risk']])]
    mc = [m.level for _, _, m in mcap_messages(out, ['/tipover/risk'])]
    assert len(mc) == n_risk and mc == levels
    if name == 'aggressive':
        assert s.first_lift_off is not None and s.lift_off_edge == 'rear'
        assert s.warning_lead is not None and s.warning_lead >= 1.0
        assert (tmp_path / 'an.png').stat().st_size > 20_000


def test_same_logic_as_the_nodes():
    """The nodes hold no per-cycle logic of their own: the monitor cycles."""
    from pathlib import Path
    src = Path(analyze.__file__).resolve().parents[1] / 'nodes'
    pred = (src / 'predictor.py').read_text()
    warn = (src / 'warning.py').read_text()
    assert 'PredictorCycle' in pred and '.predict(' not in pred and 'what_if(' not in pred
    assert 'WarningCycle' in warn and 'target_limits' not in warn and '.update(' not in warn


def test_streams_follow_the_bag_unless_the_params_file_says(tmp_path):
    """A bag of a machine with odometry and no IMU is analysed with odometry (else the
    estimator would wait for an IMU: STALE throughout); one with an IMU keeps the default; a
    parameters file's estimator.streams is what the analysis uses, whatever the bag holds."""
    from tipover_monitor.monitor.config import PredictorConfig

    said: list[str] = []
    base = PredictorConfig()
    odom_bag = ['/joint_states', '/hydraulic_state', '/base_odom']
    got = analyze.streams_for_bag(base, odom_bag, '', False, said.append)
    assert got.estimator.streams == ('joints', 'hydraulics', 'odom')
    assert said and 'odom' in said[0] and 'estimator.streams' in said[0]
    imu_bag = ['/robot1/joint_states', '/robot1/imu', '/robot1/hydraulic_state']
    assert analyze.streams_for_bag(base, imu_bag, '/robot1', False, said.append) is base
    assert len(said) == 1                       # nothing to say when the default fits
    only = ['/joint_states', '/hydraulic_state']     # no base sensor at all: model only
    assert analyze.streams_for_bag(base, only, '', False,
                                   said.append).estimator.streams == ('joints', 'hydraulics')
    # the parameters file decides
    p = tmp_path / 'p.yaml'
    p.write_text("predictor:\n  ros__parameters:\n    estimator.streams: "
                 "['joints', 'imu', 'hydraulics']\n")
    assert analyze._streams_set(str(p))
    assert analyze.streams_for_bag(base, odom_bag, '', True, said.append) is base
    p.write_text("predictor:\n  ros__parameters:\n    rate: 20.0\n")
    assert not analyze._streams_set(str(p))
