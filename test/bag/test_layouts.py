# SPDX-License-Identifier: Apache-2.0
"""bag_analyze over both layouts: the sample bags (tipover_monitor 0.1.0: base_odom,
Float64MultiArray ground truth) and bags of this release's layout derived from them (imu,
tipover_msgs/GroundTruth, state estimate; base_odom optional)."""

from __future__ import annotations

from bagtools import OLD_AGGRESSIVE, derive_bag, mcap_messages, new_layout
import numpy as np
import pytest

from tipover_monitor.bag import analyze, bagio
from tipover_monitor.bag.analysis import truth as T
from tipover_monitor.bag.analysis.inputs import read_inputs
from tipover_monitor.bag.analysis.summary import NO_TRUTH, lift_series
from tipover_monitor.monitor import codes as RK
from tipover_monitor.monitor.codes import STATUS_OK

SRC = OLD_AGGRESSIVE
SECONDS = 11.0          # the rear edge lifts at ~8.6 s


def run(bag, out, *extra):
    args = analyze.build_parser().parse_args([str(bag), '-o', str(out), '-q', '-j', '2',
                                              *extra])
    return analyze.analyze(args)


@pytest.fixture(scope='module')
def old(tmp_path_factory):
    """The sample bag's first SECONDS, 0.1.0 layout, analysed."""
    d = tmp_path_factory.mktemp('old')
    bag = derive_bag(SRC, d / 'old', SECONDS)
    return bag, run(bag, d / 'an', '--no-report')


@pytest.fixture(scope='module')
def no_odom(tmp_path_factory):
    """The same seconds in the new layout, no odometry: joints + imu + hydraulics."""
    d = tmp_path_factory.mktemp('new')
    bag = new_layout(SRC, d / 'new', SECONDS)
    return bag, run(bag, d / 'an'), d / 'an'


def start_of(bag) -> float:
    """The bag's start (s): the summaries' times count from it, and a derived bag that leaves
    out the first topic recorded starts later."""
    with bagio.BagReader(bag) as r:
        return r.start_ns * 1e-9


def inputs_of(bag):
    with bagio.BagReader(bag) as r:
        return read_inputs(r, '', False, False, lambda s: None)


def test_old_layout_truth_fields_agree_with_odometry():
    """The 0.1.0 positions of the Float64MultiArray (truth_0_1) checked against base_odom,
    recorded independently by the same simulator: heave, skid, pitch = -q3, and the lifts."""
    inp = inputs_of(SRC)
    truth = inp.truth()
    assert truth is not None and truth.layout.startswith('std_msgs/msg/Float64MultiArray')
    to = np.array([o[0] for o in inp.odom])
    q = np.array([o[1] for o in inp.odom])
    for name, col, sign in (('skid', 0, 1.0), ('heave', 1, 1.0), ('pitch', 2, -1.0)):
        odom_at_truth = np.interp(truth.t, to, q[:, col])
        err = np.abs(truth[name] - sign * odom_at_truth)
        assert np.median(err) < 2e-3, (name, np.median(err))
    from tipover_monitor.model import load_machine
    kin = load_machine().params.kinematics
    lift = lift_series(inp, kin)
    assert lift is not None and lift[3] == 'base_odom'
    hr = np.interp(truth.t - inp.t0, lift[0], lift[1])
    assert np.median(np.abs(hr - truth['lift_rear'])) < 2e-3


def test_both_truth_layouts_decode_to_the_same_arrays(tmp_path):
    old = inputs_of(derive_bag(SRC, tmp_path / 'o', 3.0)).truth()
    new = inputs_of(new_layout(SRC, tmp_path / 'n', 3.0)).truth()
    assert old is not None and new is not None and new.layout == 'tipover_msgs/msg/GroundTruth'
    assert len(old) == len(new) > 100
    for f in T.FIELDS:
        np.testing.assert_array_equal(old[f], new[f], err_msg=f)


def test_new_layout_without_odometry(old, no_odom):
    """No base_odom: every measurement topic present is fed; the lift-off times come from the
    ground truth and match the odometry's on the same run; the predictor's state (or its
    absence: STALE, never SAFE) is the estimator's to decide."""
    bag_old, s_old = old
    bag, s, out = no_odom
    assert s.measured == ['/hydraulic_state', '/imu', '/joint_states']
    assert s.lift_source == 'sim/ground_truth' and s_old.lift_source == 'base_odom'
    assert s.lift_off_edge == s_old.lift_off_edge == 'rear'
    assert abs((s.first_lift_off + start_of(bag))
               - (s_old.first_lift_off + start_of(bag_old))) < 0.02
    assert abs(s.max_lift - s_old.max_lift) < 5e-3
    assert s.n_predictions > 20 * SECONDS
    if s.n_rollouts == 0:            # a predictor configured for odometry: no state, STALE
        assert s.max_level == 'none valid' and s.n_stale == s.n_predictions
    # the output bag: offline outputs, the live state estimate kept under /live
    with bagio.BagReader(out) as r:
        assert {'/imu', '/sim/ground_truth', '/live/tipover/state_estimate',
                '/tipover/risk'} <= set(r.topics)
        levels = [r.decode(t, raw).level for t, _, raw in r.messages([r.topics['/tipover/risk']])]
    assert s.n_rollouts or set(levels) <= {RK.STALE, RK.UNKNOWN}
    assert not s.not_copied and (out.with_name('an.png')).stat().st_size > 20_000
    assert [m.level for _, _, m in mcap_messages(out, ['/tipover/risk'])] == levels
    assert 'from sim/ground_truth' in s.text()


def test_new_layout_with_odometry_analyses_like_the_old(old, tmp_path):
    bag_old, s_old = old
    bag = new_layout(SRC, tmp_path / 'n', SECONDS, odom=True)
    s = run(bag, tmp_path / 'an', '--no-report')
    assert '/base_odom' in s.measured and '/imu' in s.measured
    assert s.lift_source == 'base_odom'
    assert s.first_lift_off + start_of(bag) == pytest.approx(
        s_old.first_lift_off + start_of(bag_old), abs=1e-6)
    if 'imu/unusable' in s.refused:      # an estimator without imu: exactly the old analysis
        assert (s.n_predictions, s.n_rollouts, s.max_level, s.first_warning) == \
            (s_old.n_predictions, s_old.n_rollouts, s_old.max_level, s_old.first_warning)


def test_no_truth_recorded(tmp_path):
    bag = new_layout(SRC, tmp_path / 'n', 3.0, truth=False)
    s = run(bag, tmp_path / 'an')
    assert s.lift_source == NO_TRUTH and s.first_lift_off is None
    assert 'first lift-off - (no truth recorded' in s.text()
    assert (tmp_path / 'an.png').stat().st_size > 20_000


def test_older_definitions_are_not_copied(old, tmp_path):
    """The 0.1.0 bag's live limits, prediction and risk were recorded with older tipover_msgs
    definitions: analysed, compared (risk), but not copied; the output holds today's types."""
    bag, s = old
    older = ['/tipover/command_limits', '/tipover/prediction', '/tipover/risk']
    assert s.not_copied == older
    assert f'not copied     {", ".join(older)}: recorded with an older' in s.text()
    out = bag.with_name('an')
    with bagio.BagReader(out) as r:
        assert not {'/live' + name for name in older} & set(r.topics)
        for name in older:
            assert r.other_definition(r.topics[name]) is None
    assert s.live_vs_offline, 'the live risk of the older definition is still compared'


def test_offline_prediction_never_safe_without_state(no_odom):
    """Whatever the estimator, a prediction without a rollout is never a SAFE risk."""
    bag, s, out = no_odom
    with bagio.BagReader(out) as r:
        preds = [r.decode(t, raw) for t, _, raw in r.messages([r.topics['/tipover/prediction']])]
    assert len(preds) == s.n_predictions
    assert all(p.status == STATUS_OK or p.status_detail for p in preds)
