# SPDX-License-Identifier: Apache-2.0
"""``bag_analyze --fleet``: every bag under a folder (short copies of the 3 sample bags, nested,
plus a truncated one and a leftover ``*_analysis`` output that must not be taken for a bag),
one summary. In this process and on a 2-worker loopback LocalCluster the per-bag records are
identical (except their wall time); the damaged bag is listed with its exit code and an error
naming it, the others are analysed; the totals are recomputed here from the per-bag JSON the
single-bag analysis writes."""

from __future__ import annotations

import json
from pathlib import Path

from bagtools import BAGS, derive_bag
import pytest

from tipover_monitor.bag import analyze
from tipover_monitor.bag.errors import EXIT_BAG
from tipover_monitor.bag.fleet import SUMMARY, find_bags

SECONDS = 4.0
GOOD = ('day1/pick_and_place', 'day1/aggressive', 'low_friction')
BAD = 'day2/damaged'


@pytest.fixture(scope='module')
def fleet(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp('fleet')
    for rel in GOOD:
        derive_bag(BAGS / Path(rel).name, root / rel, SECONDS)
    bad = derive_bag(BAGS / 'aggressive', root / BAD, SECONDS)
    f = next(bad.glob('*.mcap'))
    f.write_bytes(f.read_bytes()[:f.stat().st_size // 2])
    # an earlier single-bag output next to its bag: a bag directory, but not one of the fleet
    derive_bag(BAGS / 'low_friction', root / 'low_friction_analysis', 1.0)
    return root


def _run(fleet: Path, out: Path, capsys, *extra: str) -> tuple[int, dict, str]:
    rc = analyze.main(['--fleet', str(fleet), '-o', str(out), '--no-report', *extra])
    printed = capsys.readouterr().out
    return rc, json.loads((out / SUMMARY).read_text()), printed


def _without_wall(records: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in ('wall_s', 'outputs')} for r in records]


def test_find_bags_skips_outputs_and_out_dir(fleet, tmp_path):
    found = [p.relative_to(fleet).as_posix() for p in find_bags(fleet, fleet / 'out')]
    assert found == sorted([*GOOD, BAD])


def test_fleet_in_process_and_on_two_workers_agree(fleet, tmp_path, capsys):
    rc0, s0, text0 = _run(fleet, tmp_path / 'w0', capsys, '--workers', '0')
    rc2, s2, _ = _run(fleet, tmp_path / 'w2', capsys, '--workers', '2')
    assert rc0 == rc2 == 1                       # a bag failed; the others were analysed
    assert _without_wall(s0['per_bag']) == _without_wall(s2['per_bag'])
    assert s0['throughput']['mode'] == 'in-process'
    assert s2['throughput']['mode'] == 'local-cluster' and s2['throughput']['workers'] == 2
    for s in (s0, s2):
        assert s['bags'] == 4 and s['analysed'] == 3 and s['failed'] == 1
        (f,) = s['bags_failed']
        assert f['bag'] == BAD and f['exit_code'] == EXIT_BAG
        assert BAD in f['error'] and ('truncated' in f['error'] or 'cannot open' in f['error'])
        assert s['throughput']['bag_s_per_wall_s'] > 0
    # the per-bag records against each bag's own summary JSON, the totals recomputed from them
    out = tmp_path / 'w0'
    lifts = warned = 0
    hours = 0.0
    for rec in s0['per_bag']:
        if rec['bag'] == BAD:
            assert not (out / (BAD + '_analysis')).exists()
            continue
        own = json.loads((out / (rec['bag'] + '_analysis.json')).read_text())
        assert (out / (rec['bag'] + '_analysis') / 'metadata.yaml').is_file()
        assert rec['duration_s'] == pytest.approx(own['duration'], abs=1e-3)
        assert SECONDS - 0.5 < rec['duration_s'] <= SECONDS + 0.01
        assert rec['predictions'] == own['n_predictions'] > 10 * SECONDS
        assert rec['stale_share'] == pytest.approx(own['n_stale'] / own['n_predictions'], abs=1e-4)
        assert rec['first_warning_s'] == own['first_warning']
        assert rec['max_level'] == own['max_level'] and rec['error'] is None
        hours += own['duration'] / 3600.0
        lifts += own['first_lift_off'] is not None
        warned += own['warning_lead'] is not None and own['warning_lead'] > 0
    assert s0['hours_analysed'] == pytest.approx(hours, abs=1e-4)
    assert (s0['lift_offs'], s0['warned_before_lift_off']) == (lifts, warned)
    assert s0['missed'] == lifts - warned
    assert '3/4 bags analysed' in text0 and f'failed {BAD} (exit {EXIT_BAG})' in text0


def test_fleet_usage_errors(fleet, tmp_path, capsys):
    assert analyze.main(['--fleet', str(fleet)]) == 2                    # no -o
    assert analyze.main([str(fleet), '--fleet', str(fleet), '-o', str(tmp_path)]) == 2
    assert analyze.main(['--fleet', str(fleet), '-o', str(tmp_path), '--report', 'x.png']) == 2
    assert analyze.main(['--fleet', str(fleet), '-o', str(tmp_path),
                         '--scheduler', 'localhost:8786']) == 2
    assert analyze.main(['--fleet', str(tmp_path / 'none'), '-o', str(tmp_path)]) == EXIT_BAG
    err = capsys.readouterr().err
    assert '--fleet needs -o OUT_DIR' in err and 'not both' in err and '--report' in err
    assert 'tcp://HOST:PORT' in err and 'folder of bags' in err


def test_help_documents_the_fleet_mode(capsys):
    with pytest.raises(SystemExit) as e:
        analyze.main(['--help'])
    assert e.value.code == 0
    h = capsys.readouterr().out
    for s in ('--fleet FOLDER', 'fleet_summary.json', '--workers', '--scheduler',
              'tcp://HOST:PORT', 'metadata.yaml'):
        assert s in h, s
