# SPDX-License-Identifier: Apache-2.0
"""The estimation report's figures: estimate vs truth over one run, errors over the plants."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..estimation_runs import CaseResult
from .style import pyplot, save


def plot_case(r: CaseResult, figdir: Path) -> str:
    """Pitch, rear normal force and payload: estimate (what the rollouts start from) against the
    truth, with the estimate's status; the time an edge is off the ground shaded."""
    plt = pyplot()
    s = r.series
    fig, axs = plt.subplots(4, 1, figsize=(9.0, 8.6), sharex=True,
                            gridspec_kw={'height_ratios': [3, 3, 3, 1]})
    rows = ((axs[0], s.pitch, 1e3, 'base pitch (mrad, REP 103)'),
            (axs[1], s.fn_rear, 1e-3, 'rear normal force (kN)'),
            (axs[2], s.payload, 1.0, 'payload (kg)'))
    for ax, a, k, label in rows:
        ax.plot(s.t, k * a[:, 1], color='0.2', lw=1.6, label='truth (plant)')
        ax.plot(s.t, k * a[:, 0], color='tab:blue', lw=1.1, label='estimate')
        ax.set_ylabel(label)
        if math.isfinite(r.first_lift):
            ax.axvline(r.first_lift, color='tab:red', lw=0.8, ls='--')
    axs[0].legend(loc='upper left')
    if math.isfinite(r.first_lift):
        axs[0].text(r.first_lift, axs[0].get_ylim()[1], ' first lift-off', color='tab:red',
                    va='top', fontsize=8)
    ok = ~s.stale
    axs[3].fill_between(s.t, 0, ok.astype(float), step='mid', color='tab:green', alpha=0.5,
                        lw=0, label='estimate given')
    axs[3].fill_between(s.t, 0, (~ok).astype(float), step='mid', color='tab:gray', alpha=0.6,
                        lw=0, label='NO_STATE / STALE')
    axs[3].set_yticks([])
    axs[3].set_xlabel('time (s)')
    axs[3].legend(loc='upper left', ncol=2, fontsize=8)
    fig.suptitle(f'{r.case.label}: estimate vs truth')
    return save(plt, fig, figdir, f'estimation_{r.case.scenario}_{r.case.profile}.png')


def plot_plants(results: list[CaseResult], figdir: Path) -> str:
    """Errors of the estimate on each plant (bars): pitch and rear normal force rms before the
    first lift-off, payload error at the end of the run."""
    plt = pyplot()
    names = [r.case.plant for r in results]
    y = np.arange(len(names))
    fig, axs = plt.subplots(1, 3, figsize=(11.0, 0.45 * len(names) + 1.6), sharey=True)
    vals = ((axs[0], [r.errors.pitch_rms_mrad for r in results], 'pitch rms (mrad)'),
            (axs[1], [r.errors.fn_rear_rms_kn for r in results], 'rear normal force rms (kN)'),
            (axs[2], [r.errors.payload_err_pct for r in results], 'payload error at end (%)'))
    for ax, v, label in vals:
        ax.barh(y, v, color='tab:blue')
        ax.set_xlabel(label)
    axs[2].axvline(0.0, color='0.3', lw=0.8)
    axs[0].set_yticks(y, names)
    axs[0].invert_yaxis()
    fig.suptitle('pick-and-place, realistic sensors: plants that are not the model')
    return save(plt, fig, figdir, 'estimation_plants.png')
