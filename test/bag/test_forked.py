# SPDX-License-Identifier: Apache-2.0
"""ForkedCall: the child's result or exception comes back; a child that dies is reported."""

from __future__ import annotations

import os

import pytest

from tipover_monitor.bag.errors import BagOutputError
from tipover_monitor.bag.forked import ForkedCall, fork_available

pytestmark = pytest.mark.skipif(not fork_available(), reason='needs fork')


def _ok(a: int, b: int) -> int:
    return a * b


def _fails(path: str) -> None:
    raise BagOutputError(f'{path}: cannot write report: disk full')


def _dies() -> None:
    os._exit(3)


def test_result_comes_back() -> None:
    assert ForkedCall(_ok, 6, 7).result(timeout=30) == 42


def test_exception_is_reraised_with_its_type() -> None:
    with pytest.raises(BagOutputError, match='x.png: cannot write report: disk full'):
        ForkedCall(_fails, 'x.png').result(timeout=30)


def test_dead_child_is_an_error_not_a_result() -> None:
    with pytest.raises(RuntimeError, match='ended without a result, exit code 3'):
        ForkedCall(_dies).result(timeout=30)


def test_cancel_stops_a_running_child() -> None:
    import time

    f = ForkedCall(time.sleep, 60)
    t0 = time.monotonic()
    f.cancel()
    assert time.monotonic() - t0 < 10


class _Odd(Exception):
    """Pickles but does not unpickle (a custom __init__, like ModelDivergence(t, reason))."""

    def __init__(self, t: float, reason: str) -> None:
        super().__init__(f'{reason} at {t} s')


def _raises_odd() -> None:
    raise _Odd(1.5, 'diverged')


def test_exception_that_does_not_unpickle_still_names_the_problem(monkeypatch) -> None:
    import copyreg

    # importing dask.distributed (bag_analyze --fleet, the campaign engine) installs tblib's
    # reducer of every exception class, which would make _Odd unpickle: not the case tested
    monkeypatch.delitem(copyreg.dispatch_table, _Odd, raising=False)
    with pytest.raises(RuntimeError, match='diverged at 1.5 s'):
        ForkedCall(_raises_odd).result(timeout=30)
