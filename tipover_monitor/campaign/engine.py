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

from collections.abc import Callable
from dataclasses import dataclass, field
import os
import time

from tipover_monitor.campaign.generate import Trial
from tipover_monitor.campaign.trial import TrialResult, run_trial


@dataclass
class RunInfo:
    mode: str                       # in-process | local-cluster | scheduler
    workers: int                    # worker processes (in-process: 1)
    cores: int                      # cores they use (at most the machine's)
    wall_s: float = 0.0             # from the first trial submitted to the last received
    warm_up_s: float = 0.0
    interrupted: bool = False
    address: str = ''
    errors: list[str] = field(default_factory=list)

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


OnResult = Callable[[TrialResult, int], None]


def _in_process(trials: list[Trial], on_result: OnResult, info: RunInfo) -> list[TrialResult]:
    info.warm_up_s = warm_up()
    out: list[TrialResult] = []
    t0 = time.perf_counter()
    try:
        for tr in trials:
            try:
                out.append(run_trial(tr))
            except (ValueError, ArithmeticError) as exc:   # a draw that cannot be set up
                info.errors.append(f'trial {tr.id}: {exc}')
                continue
            on_result(out[-1], len(out))
    except KeyboardInterrupt:
        info.interrupted = True
    info.wall_s = time.perf_counter() - t0
    return out


def _on_dask(trials: list[Trial], on_result: OnResult, info: RunInfo, workers: int,
             scheduler: str | None) -> list[TrialResult]:
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    client = None
    out: list[TrialResult] = []
    futures: list = []
    try:
        if scheduler:
            client = Client(scheduler, timeout='30s')
        else:
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   host='127.0.0.1', dashboard_address=None,
                                   worker_dashboard_address=None, silence_logs=40)
            client = Client(cluster)
        info.address = str(client.scheduler.address)
        n = len(client.scheduler_info()['workers'])
        info.workers = n
        info.cores = min(n, os.cpu_count() or n) if not scheduler else n
        w = client.run(warm_up)
        info.warm_up_s = max(w.values()) if w else 0.0
        t0 = time.perf_counter()
        futures = client.map(run_trial, trials, pure=False)
        ids = {f.key: t.id for f, t in zip(futures, trials, strict=True)}
        try:
            for fut in as_completed(futures):
                if fut.status == 'error':
                    info.errors.append(f'trial {ids[fut.key]}: {fut.exception()}')
                    continue
                out.append(fut.result())
                on_result(out[-1], len(out))
        except KeyboardInterrupt:
            info.interrupted = True
            client.cancel(futures)
        info.wall_s = time.perf_counter() - t0
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    return out


def run_trials(trials: list[Trial], *, workers: int, scheduler: str | None = None,
               on_result: OnResult = lambda r, i: None) -> tuple[list[TrialResult], RunInfo]:
    """Run ``trials`` (see the module docstring); the results come back sorted by index."""
    if scheduler:
        info = RunInfo('scheduler', 0, 0)
        out = _on_dask(trials, on_result, info, 0, scheduler)
    elif workers <= 0:
        info = RunInfo('in-process', 1, 1)
        out = _in_process(trials, on_result, info)
    else:
        info = RunInfo('local-cluster', workers, min(workers, os.cpu_count() or workers))
        out = _on_dask(trials, on_result, info, workers, None)
    out.sort(key=lambda r: r.trial.index)
    return out, info
