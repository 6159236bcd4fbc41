# SPDX-License-Identifier: Apache-2.0
"""Progress of a report run on stdout: a header line per stage, detail lines prefixed with the
elapsed time, counters inside the long loops, and one status line per stage with its own time
and the total so far. The stage times are kept for the markdown."""

from __future__ import annotations

import time
from typing import TextIO


class Progress:
    """``stage(key, title)``, then ``info``/``step`` lines, then ``done(summary)``."""

    def __init__(self, total: int, stream: TextIO | None = None) -> None:
        self.t0 = time.perf_counter()
        self.stage_t = self.t0
        self.n = 0
        self.total = total
        self.key = ''
        self.stage_times: dict[str, float] = {}
        self._stream = stream

    def _print(self, line: str) -> None:
        print(line, file=self._stream, flush=True)

    def stage(self, key: str, title: str) -> None:
        """Start stage ``key`` (the name its time is kept under) with a header line."""
        self.n += 1
        self.key = key
        self.stage_t = time.perf_counter()
        self._print(f'[{self.n}/{self.total}] {title} ... (at {self.elapsed:.1f} s)')

    def info(self, msg: str) -> None:
        self._print(f'  {self.elapsed:6.1f} s  {msg}')

    def step(self, i: int, n: int, msg: str) -> None:
        """Detail line of item ``i`` (1-based) of ``n`` in the current stage's loop."""
        self.info(f'({i}/{n}) {msg}')

    def done(self, msg: str) -> None:
        dt = time.perf_counter() - self.stage_t
        self.stage_times[self.key] = dt
        self._print(f'  ok  [{self.n}/{self.total}] {msg} ({dt:.1f} s; total {self.elapsed:.1f} s)')

    @property
    def elapsed(self) -> float:
        return time.perf_counter() - self.t0


class ProgressBar:
    """A bar with the count, the rate and the ETA of a loop of ``total`` items: redrawn in
    place on a terminal, else one line per ``every`` s (logs, CI)."""

    def __init__(self, total: int, label: str = '', stream: TextIO | None = None,
                 every: float = 10.0) -> None:
        import sys

        self.total, self.label, self.every = total, label, every
        self._stream = stream or sys.stdout
        self._tty = bool(getattr(self._stream, 'isatty', lambda: False)())
        self.t0 = time.perf_counter()
        self._last = -float('inf')

    def line(self, done: int, extra: str = '') -> str:
        el = time.perf_counter() - self.t0
        frac = done / self.total if self.total else 1.0
        eta = el / done * (self.total - done) if done else float('nan')
        w = 30
        bar = '#' * int(round(w * frac)) + '.' * (w - int(round(w * frac)))
        eta_s = f'{eta:6.0f} s' if eta == eta else '     ? s'
        return (f'{self.label}[{bar}] {done}/{self.total} {100 * frac:5.1f} % '
                f'elapsed {el:6.0f} s  ETA {eta_s}  {extra}').rstrip()

    def update(self, done: int, extra: str = '') -> None:
        now = time.perf_counter()
        final = done >= self.total
        if self._tty:
            end = '\n' if final else ''
            print('\r' + self.line(done, extra), end=end, file=self._stream, flush=True)
        elif final or now - self._last >= self.every:
            print(self.line(done, extra), file=self._stream, flush=True)
        else:
            return
        self._last = now
