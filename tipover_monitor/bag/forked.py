# SPDX-License-Identifier: Apache-2.0
"""Run one function in a forked child process, concurrently with the caller.

bag_analyze draws its PNG report (matplotlib, pure Python) while it writes the output bag
(serialization, pure Python): two GIL-bound jobs, so they overlap only in two processes. The
child is forked, so it sees the caller's data without pickling; it sends back only the result
or the exception, which :meth:`ForkedCall.result` returns or re-raises in the caller.
"""

from __future__ import annotations

from collections.abc import Callable
import multiprocessing as mp
import os
import traceback
from typing import Any


def fork_available() -> bool:
    return 'fork' in mp.get_all_start_methods()


class ForkedCall:
    """``fn(*args)`` in a forked child; :meth:`result` waits for it (start it after every
    thread of the caller that could hold a lock has ended: fork copies only this thread)."""

    def __init__(self, fn: Callable[..., Any], *args: Any) -> None:
        ctx = mp.get_context('fork')
        self._rx, tx = ctx.Pipe(duplex=False)
        self._proc = ctx.Process(target=_child, args=(tx, fn, args), daemon=True)
        self._proc.start()
        tx.close()

    @property
    def pid(self) -> int:
        assert self._proc.pid is not None
        return self._proc.pid

    def result(self, timeout: float | None = None) -> Any:
        """The child's return value; its exception re-raised here (or a RuntimeError naming
        how it died if it sent nothing)."""
        msg = None
        why = ''
        if self._rx.poll(timeout):
            try:
                msg = self._rx.recv()
            except EOFError:
                msg = None
            except Exception as exc:  # noqa: BLE001 - a result that does not unpickle
                msg = None
                why = f'; its result could not be received: {type(exc).__name__}: {exc}'
        self._proc.join(timeout=5.0 if msg is not None else timeout)
        if msg is None:
            if self._proc.is_alive():
                self._proc.kill()
                self._proc.join()
            raise RuntimeError(f'forked worker (pid {self._proc.pid}) ended without a result, '
                               f'exit code {self._proc.exitcode}{why}')
        ok, value = msg
        if ok:
            return value
        raise value

    def cancel(self) -> None:
        """Stop the child (if still running) and wait for it."""
        if self._proc.is_alive():
            self._proc.kill()
        self._proc.join()


def _child(tx: Any, fn: Callable[..., Any], args: tuple[Any, ...]) -> None:
    try:
        out = (True, fn(*args))
    except BaseException as exc:  # noqa: BLE001 - everything goes back to the parent
        try:
            import pickle
            pickle.loads(pickle.dumps(exc))   # both ways: a custom __init__ may not unpickle
            out = (False, exc)
        except Exception:  # noqa: BLE001 - an exception that does not pickle
            out = (False, RuntimeError(''.join(traceback.format_exception(exc)).strip()))
    try:
        tx.send(out)
    finally:
        tx.close()
        os._exit(0)     # no atexit handlers, no flushing of the parent's buffers twice
