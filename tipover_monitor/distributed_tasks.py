# SPDX-License-Identifier: Apache-2.0
"""Where a list of independent tasks runs (shared by ``tipover_campaign`` and ``bag_analyze
--fleet``): in this process (``workers=0``), on a ``dask.distributed`` ``LocalCluster`` of
worker processes bound to loopback (one thread each, dashboards off), or on an existing
scheduler (``tcp://HOST:PORT``). An optional warm-up runs once on every worker (not timed).

A task is a pure function of its item, so its result does not depend on where it ran. A task
that raises (in-process: one of ``expected``; on dask: anything) is listed in
:attr:`RunInfo.errors` by its name and the others go on. Ctrl-C stops the run: the finished
results are kept and returned with ``interrupted`` set.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
import logging
import os
import time
from typing import Any, TypeVar
import warnings

OnResult = Callable[[Any, int], None]
Info = TypeVar('Info', bound='RunInfo')


@dataclass
class RunInfo:
    mode: str                       # in-process | local-cluster | scheduler
    workers: int                    # worker processes (in-process: 1)
    cores: int                      # cores they use (at most the machine's)
    wall_s: float = 0.0             # from the first task submitted to the last received
    warm_up_s: float = 0.0
    interrupted: bool = False
    address: str = ''
    errors: list[str] = field(default_factory=list)


def _in_process(fn: Callable[[Any], Any], items: Sequence[Any], names: Sequence[str],
                on_result: OnResult, info: RunInfo, warm_up: Callable[[], float] | None,
                expected: tuple[type[BaseException], ...]) -> list[Any]:
    info.warm_up_s = warm_up() if warm_up is not None else 0.0
    out: list[Any] = []
    t0 = time.perf_counter()
    try:
        for item, name in zip(items, names, strict=True):
            try:
                out.append(fn(item))
            except expected as exc:
                info.errors.append(f'{name}: {exc}')
                continue
            on_result(out[-1], len(out))
    except KeyboardInterrupt:
        info.interrupted = True
    info.wall_s = time.perf_counter() - t0
    return out


def quiet_worker_shutdown() -> None:
    """On a worker of our own LocalCluster once the run is over: a heartbeat that meets the
    scheduler already closed is logged as an ERROR with its traceback (dask/distributed#7192,
    seen on 2 of 3 campaign runs of 2026-12-17); after the last result it is no error."""
    logging.getLogger('distributed.worker').setLevel(logging.CRITICAL)


def _on_dask(fn: Callable[[Any], Any], items: Sequence[Any], names: Sequence[str],
             on_result: OnResult, info: RunInfo, warm_up: Callable[[], float] | None,
             workers: int, scheduler: str | None) -> list[Any]:
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    client = None
    out: list[Any] = []
    futures: list = []
    try:
        if scheduler:
            client = Client(scheduler, timeout='30s')
        else:
            with warnings.catch_warnings():
                # its HTTP server (on 127.0.0.1 too) moves to a free port when 8787 is taken
                warnings.filterwarnings('ignore', 'Port .* is already in use', UserWarning)
                cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                       host='127.0.0.1', dashboard_address=None,
                                       worker_dashboard_address=None, silence_logs=40)
            client = Client(cluster)
        info.address = str(client.scheduler.address)
        n = len(client.scheduler_info()['workers'])
        info.workers = n
        info.cores = min(n, os.cpu_count() or n) if not scheduler else n
        if warm_up is not None:
            w = client.run(warm_up)
            info.warm_up_s = max(w.values()) if w else 0.0
        t0 = time.perf_counter()
        futures = client.map(fn, list(items), pure=False)
        by_key = {f.key: name for f, name in zip(futures, names, strict=True)}
        try:
            for fut in as_completed(futures):
                if fut.status == 'error':
                    info.errors.append(f'{by_key[fut.key]}: {fut.exception()}')
                    continue
                out.append(fut.result())
                on_result(out[-1], len(out))
        except KeyboardInterrupt:
            info.interrupted = True
            client.cancel(futures)
        info.wall_s = time.perf_counter() - t0
    finally:
        if client is not None:
            if cluster is not None:          # our own workers only, never a user's cluster
                try:
                    client.run(quiet_worker_shutdown)
                except Exception:            # noqa: BLE001 (closing anyway)
                    pass
            client.close()
        if cluster is not None:
            cluster.close()
    return out


def run_tasks(fn: Callable[[Any], Any], items: Sequence[Any], names: Sequence[str], info: RunInfo,
              *, workers: int, scheduler: str | None = None,
              warm_up: Callable[[], float] | None = None, on_result: OnResult = lambda r, i: None,
              expected: tuple[type[BaseException], ...] = (ValueError, ArithmeticError)
              ) -> list[Any]:
    """``fn`` of every item (see the module docstring), in the order they finished; ``info``
    (made by :func:`run_info`) gets the mode, workers, times and errors."""
    if scheduler:
        return _on_dask(fn, items, names, on_result, info, warm_up, 0, scheduler)
    if workers <= 0:
        return _in_process(fn, items, names, on_result, info, warm_up, expected)
    return _on_dask(fn, items, names, on_result, info, warm_up, workers, None)


def run_info(cls: type[Info], workers: int, scheduler: str | None) -> Info:
    """A fresh :class:`RunInfo` (or subclass) for :func:`run_tasks` with these settings."""
    if scheduler:
        return cls('scheduler', 0, 0)
    if workers <= 0:
        return cls('in-process', 1, 1)
    return cls('local-cluster', workers, min(workers, os.cpu_count() or workers))
