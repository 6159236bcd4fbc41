# SPDX-License-Identifier: Apache-2.0
"""Where the trials run: in this process (``workers=0``), on a ``dask.distributed``
``LocalCluster`` of worker processes bound to loopback (one thread each: the numba kernels
release the GIL, but the cycle around them is Python), or on an existing scheduler
(``tcp://HOST:PORT``). Each worker compiles (or loads from numba's cache) the kernels once, on
a short warm-up trial, before the campaign's trials reach it; the warm-up is not timed.

A trial is a pure function of its :class:`~tipover_monitor.campaign.generate.Trial`, so a
trial's record does not depend on where it ran (tested: in-process vs a 2-worker cluster).
Ctrl-C stops the run: the finished trials are kept and returned with ``interrupted`` set. A
trial that fails (e.g. a plant draw whose friction cannot hold the machine on its slope: the
plant refuses to build it) is listed in ``errors`` by id and the others go on.
"""

from __future__ import annotations

import time

from tipover_monitor.campaign.generate import Trial
from tipover_monitor.campaign.trial import TrialResult, run_trial
from tipover_monitor.distributed_tasks import OnResult, run_info, run_tasks
from tipover_monitor.distributed_tasks import RunInfo as TaskRunInfo


class RunInfo(TaskRunInfo):
    """Where and how fast the trials ran (:mod:`tipover_monitor.distributed_tasks`)."""

    def throughput(self, results: list[TrialResult]) -> dict[str, float | int | str | None]:
        sim = sum(r.row['sim_s'] for r in results)
        rate = sim / self.wall_s if self.wall_s > 0 else None
        return {'mode': self.mode, 'workers': self.workers, 'cores': self.cores,
                'simulated_s': round(sim, 2), 'wall_s': round(self.wall_s, 2),
                'warm_up_s': round(self.warm_up_s, 2),
                'sim_s_per_wall_s': round(rate, 3) if rate else None,
                'sim_s_per_wall_s_per_core': round(rate / self.cores, 3) if rate else None,
                'trials_wall_s': round(sum(r.row['wall_s'] for r in results), 2)}


def warm_up() -> float:
    """Compile (or load) the kernels the trials use: one short closed loop. Returns its s."""
    from tipover_monitor.campaign.generate import Trial

    t0 = time.perf_counter()
    run_trial(Trial(id='warm-up', index=-1, name='warm-up', source='warm-up', q4=0.9, q5=-2.4,
                    payload=5000.0, friction=None, slope=0.0, times=(0.0, 0.2, 0.4),
                    boom=(0.0, -0.2, 0.0), stick=(0.0, 0.2, 0.0), duration=0.5,
                    plant='nominal', sensor_profile='realistic', seed=1, limiter=True))
    return time.perf_counter() - t0


def run_trials(trials: list[Trial], *, workers: int, scheduler: str | None = None,
               on_result: OnResult = lambda r, i: None) -> tuple[list[TrialResult], RunInfo]:
    """Run ``trials`` (see the module docstring); the results come back sorted by index."""
    info = run_info(RunInfo, workers, scheduler)
    out: list[TrialResult] = run_tasks(run_trial, trials, [f'trial {t.id}' for t in trials],
                                       info, workers=workers, scheduler=scheduler,
                                       warm_up=warm_up, on_result=on_result)
    out.sort(key=lambda r: r.trial.index)
    return out, info
