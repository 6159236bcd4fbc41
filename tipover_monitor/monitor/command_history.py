# SPDX-License-Identifier: Apache-2.0
"""The valve commands the monitor received, as the plant applies them: held between changes,
zero once older than the command timeout (a spring-centred spool). The estimator runs the
model under them between samples and brings the state forward to the cycle time."""

from __future__ import annotations

from collections import deque
import math

import numpy as np

HISTORY_S = 2.0          # s of commands kept


class CommandHistory:
    def __init__(self, timeout: float) -> None:
        self.timeout = timeout
        self.changes: deque[tuple[float, float, float]] = deque()   # (t, boom, stick)
        self.t_last = -math.inf
        self._one_t = np.zeros(1)        # the table of one held command (reused)
        self._one_v = np.zeros((1, 2))

    def add(self, t: float, boom: float, stick: float) -> None:
        """A valve command received at ``t``. Only changes are kept (an operator stream
        repeats its command at tens of Hz); a gap longer than the timeout is kept as the zero
        the plant applies from the timeout on."""
        last = self.changes[-1] if self.changes else None
        if last is not None and t - self.t_last > self.timeout:
            self.changes.append((self.t_last + self.timeout, 0.0, 0.0))
            last = self.changes[-1]
        if last is None or (boom, stick) != (last[1], last[2]):
            self.changes.append((t, boom, stick))
        self.t_last = t
        while len(self.changes) > 2 and self.changes[1][0] < t - HISTORY_S:
            self.changes.popleft()

    def at(self, t: float) -> tuple[float, float]:
        if not self.changes or t > self.t_last + self.timeout:
            return (0.0, 0.0)
        for tc, b, s in reversed(self.changes):
            if tc <= t:
                return (b, s)
        return (0.0, 0.0)

    def table(self, t0: float, t1: float) -> tuple[np.ndarray, np.ndarray]:
        """(ut, uv) over [t0, t1] for the integrator (``integrator.command_at`` interpolates:
        a change is two points 1 ns apart). The one-row table of a command held throughout
        is the same two arrays each call: use it before the next call."""
        t_off = self.t_last + self.timeout
        if (not self.changes or self.changes[-1][0] <= t0) and not t0 < t_off < t1:
            u = self.at(t0)                 # the common case: one command held throughout
            self._one_t[0] = t0
            self._one_v[0, 0], self._one_v[0, 1] = u
            return self._one_t, self._one_v
        times = [t0]
        vals = [self.at(t0)]
        changes = [c[0] for c in self.changes if t0 < c[0] < t1]
        if t0 < t_off < t1:
            changes.append(t_off)
        for tc in sorted(changes):
            times += [tc - 1e-9, tc]
            vals += [vals[-1], self.at(tc)]
        return np.array(times), np.array(vals, dtype=float)
