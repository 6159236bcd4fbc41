# SPDX-License-Identifier: Apache-2.0
"""The delivery references (``harness/delivery_bound.py``): the cap never exceeds or reverses
the operator, the shares it reports are re-checked by simulating them and their neighbours."""

from __future__ import annotations

from pathlib import Path

from hypothesis import example, given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

from tipover_monitor.harness import delivery_bound as DB
from tipover_monitor.model.scenario import load_scenario
from tipover_monitor.model.valve_profile import ValveProfile

SCEN = Path(__file__).resolve().parent / 'scenarios'


@example([(0.0, 0.0), (1.0, 0.0), (-0.5, 0.0)], 0.5, 2.0)   # a reversal after the cut
@settings(max_examples=40, deadline=None, derandomize=True)
@given(st.lists(st.tuples(st.floats(-1, 1), st.floats(-1, 1)), min_size=2, max_size=6),
       st.floats(0.0, 3.0), st.floats(0.1, 20.0))
def test_the_cut_caps_the_operator_and_never_reverses(vals: list[tuple[float, float]],
                                                     t_cut: float, rate: float) -> None:
    prof = ValveProfile(np.arange(len(vals)) * 0.5, np.array(vals))
    cut = DB.cut_profile(prof, t_cut, rate)
    for t in np.linspace(0.0, float(prof.times[-1]) + 1.0, 97):
        u, c = prof.at(t), cut.at(t)
        assert np.all(np.abs(c) <= np.abs(u) + 1e-9)
        assert np.all(c * u >= -1e-12)
        cap = np.maximum(np.abs(prof.at(t_cut)) - rate * max(t - t_cut, 0.0), 0.0)
        if t < t_cut:            # untouched before the cut
            assert np.allclose(c, u, atol=1e-9)
        else:                    # exactly the lesser of the operator and the cap
            assert np.allclose(np.abs(c), np.minimum(np.abs(u), cap), atol=1e-9)


def test_the_uniform_share_is_the_largest_that_keeps_the_lift_within_5_mm() -> None:
    """Re-simulated: the share passes, a share 0.02 larger does not."""
    sc = load_scenario('aggressive')
    crit = DB.Criterion()
    s = DB.uniform_share(sc, crit, tol=0.01)
    assert 0.1 < s < 0.6
    assert crit.excess(DB._run(sc, DB.scaled(sc.profile, s), sc.duration)) <= 0.0
    assert crit.excess(DB._run(sc, DB.scaled(sc.profile, s + 0.02), sc.duration)) > 0.0
    # the limiter's own criterion is stricter than the lift bound
    assert DB.uniform_share(sc, DB.Criterion(min_margin=0.05), tol=0.01) < s


def test_the_oracle_cut_passes_when_re_simulated_and_nothing_is_cut_where_none_is_needed(
) -> None:
    sc = load_scenario('aggressive')
    crit = DB.Criterion()
    share, t_cut, rate = DB.oracle_cut(sc, crit, (0.5,), cut_step=0.25)
    assert 0.0 < share < 1.0 and np.isfinite(t_cut) and rate == 0.5
    prof = DB.cut_profile(sc.profile, t_cut, rate)
    assert crit.excess(DB._run(sc, prof, sc.duration)) <= 0.0
    # the operator's own profile lifts the edge: that is why it needed a cut
    assert crit.excess(DB._run(sc, sc.profile, sc.duration)) > 0.0
    light = load_scenario(str(SCEN / 'light_payload.yaml'))
    b = DB.delivery_bound(light)
    assert (b.s_uniform, b.s_cut) == (1.0, 1.0)


def test_an_overturn_never_passes() -> None:
    sc = load_scenario('aggressive')
    r = DB._run(sc, sc.profile, sc.duration)
    assert r.status == 'overturned'
    assert DB.max_lift(r) == np.inf
    assert DB.Criterion(min_margin=0.0).excess(r) == np.inf
    with pytest.raises(ValueError, match='rate must be > 0'):
        DB.cut_profile(sc.profile, 1.0, -1.0)
