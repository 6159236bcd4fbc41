# SPDX-License-Identifier: Apache-2.0
"""The estimation report's live stage: the state estimate the predictor node published over DDS
(``tipover/state_estimate`` in a sample bag) against the simulator's truth recorded beside it
(``sim/ground_truth``): what the ROS-free runs cannot show (the node takes its samples when its
rollouts let it, the transport's delays and losses)."""

from __future__ import annotations

from dataclasses import dataclass
import math
from pathlib import Path

import numpy as np

from tipover_monitor.monitor.codes import ESTIMATE_OK

LANDED_FORCE = 1.0e3   # N: an edge carries load again (truth and estimate alike)


@dataclass(frozen=True)
class LiveResult:
    bag: str
    n: int                     # state estimates published
    ok_pct: float              # of them with status OK (the others: NO_STATE, STALE, DEGRADED)
    pitch_rms_mrad: float      # before the first lift-off
    fn_rear_rms_kn: float
    age_ms_mean: float
    age_ms_p99: float
    first_lift: float          # s from the first estimate (NaN: none)
    landed_lag: float          # s the estimate's rear edge bore again after the truth's (NaN:
    #                            no lift-off, or the machine overturned)
    payload_err_pct: float     # last estimate


def live_case(bag: Path) -> LiveResult:
    """Compare every published state estimate of ``bag`` with the truth at its state stamp
    (the instant it represents; the truth interpolated at 100 Hz)."""
    from tipover_monitor.bag import bagio
    from tipover_monitor.conversions.stamps import is_zero, stamp_to_seconds

    est: list[tuple[float, float, float, float, float, int]] = []
    tru: list[tuple[float, ...]] = []
    n_all = 0
    with bagio.BagReader(bag) as r:
        se, gt = r.require('/tipover/state_estimate', 'tipover_msgs/msg/StateEstimate'), \
            r.require('/sim/ground_truth', 'tipover_msgs/msg/GroundTruth')
        for t, _, raw in r.messages([se, gt]):
            m = r.decode(t, raw)
            if t is se:
                n_all += 1
                if is_zero(m.state_stamp):
                    continue                    # no state yet (NO_STATE)
                est.append((stamp_to_seconds(m.state_stamp), m.pitch, m.normal_force_rear,
                            m.state_age, m.payload, m.status))
            else:
                tru.append((stamp_to_seconds(m.header.stamp), m.pitch, m.normal_force_rear,
                            m.lift_rear, m.payload, m.status))
    e = np.array(est, dtype=float)
    g = np.array(tru, dtype=float)
    g = g[np.argsort(g[:, 0])]
    ok = e[:, 5] == ESTIMATE_OK
    at = {k: np.interp(e[:, 0], g[:, 0], g[:, k]) for k in (1, 2, 3)}
    lifted = np.flatnonzero(g[:, 3] > 0.0)
    t_lift = float(g[lifted[0], 0]) if lifted.size else math.inf
    before = ok & (e[:, 0] < t_lift)

    def rms(d: np.ndarray) -> float:
        return float(np.sqrt(np.mean(d * d))) if d.size else math.nan

    lag = math.nan
    if lifted.size and not np.any(g[:, 5] != 0):        # landed again (not overturned)
        down = np.flatnonzero((g[:, 0] > t_lift) & (g[:, 2] > LANDED_FORCE))
        if down.size:
            t_down = float(g[down[0], 0])
            e_down = np.flatnonzero(ok & (e[:, 0] >= t_down) & (e[:, 2] > LANDED_FORCE))
            if e_down.size:
                lag = float(e[e_down[0], 0] - t_down)
    t0 = float(e[0, 0])
    return LiveResult(
        bag=bag.name, n=n_all, ok_pct=100.0 * float(ok.sum()) / max(n_all, 1),
        pitch_rms_mrad=1e3 * rms(e[before, 1] - at[1][before]),
        fn_rear_rms_kn=1e-3 * rms(e[before, 2] - at[2][before]),
        age_ms_mean=1e3 * float(np.mean(e[ok, 3])),
        age_ms_p99=1e3 * float(np.percentile(e[ok, 3], 99)),
        first_lift=t_lift - t0 if lifted.size else math.nan, landed_lag=lag,
        payload_err_pct=100.0 * float(e[ok, 4][-1] - g[-1, 4]) / max(float(g[-1, 4]), 1.0))
