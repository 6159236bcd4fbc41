# SPDX-License-Identifier: Apache-2.0
"""Re-lock of the base filter on a machine at rest whose model still holds an edge up.

The IMU's absolute pitch is the base tilt plus the ground slope (``model/base_observer.py``),
and once an edge is unloaded the filter may not move the slope with it (it could not tell
the slope from the tilt). A landing the model meets a little late can leave the slope a few
mrad off; the model, balanced on one edge on that slope, then matches the IMU's gravity reading
just as well as the truth on both edges, and only its own slow fall tells them apart. Seen in
the closed loop with the realistic sensors: after the pick-and-place lift-off the estimate
stayed on the front edge (margin 0, TIPPING) for up to 7 s while the machine stood on both
edges with a margin of 0.085 (``docs/estimation.md``).

A machine cannot stand still on one edge: a base that is lifted either falls back or tips on.
So when the model holds an edge unloaded, the arm is at rest (its tracked rates average below
``REST_ARM_RATE``; a differentiated angle is noisier than that sample by sample) and the gyro
says the base has not turned by more than ``REST_ANGLE`` over ``REST_WINDOW``, while the
accelerometer's mean over each fifth of the window holds within ``REST_ACCEL`` of the window's
mean (a skid or heave oscillation still ringing after a landing would bias the gravity
reading: seen with perfect sensors as a 3.7 mrad slope error before this check), the base is
settled anew, as at start-up (``estimator_init.rest_base``): statically on its springs on the
slope the mean gravity reading of the window implies. A window of identical accelerometer
readings is a frozen sensor, not rest: no re-lock. Where the measured pose cannot stand on
both edges (the arm beyond the static tipping load) there is no such equilibrium and the
estimate stands.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
import math

REST_WINDOW = 0.5       # s the conditions must hold
REST_ANGLE = 1e-3       # rad: the base turned less than this over the window (gyro integral)
REST_ARM_RATE = 0.02    # rad/s: boom and stick rates of the arm tracker, mean over the window
REST_ACCEL = 0.01       # m/s^2: the specific force's mean over each fifth of the window within
                        # this (~1 mrad of tilt) of the window's: no skid or heave ringing
REST_BINS = 5
REST_SHARE = 0.01       # the model's lighter edge carries less than this share of the load


class RestWatch:
    """Watches IMU samples while the model holds an edge unloaded: a sliding window of
    ``window`` s of (t, gyro angle, f_x, f_z, boom rate, stick rate)."""

    def __init__(self, window: float = REST_WINDOW, angle: float = REST_ANGLE) -> None:
        self.window = window
        self.angle = angle
        self.n_relocks = 0
        self._theta = 0.0
        self._w: deque[tuple[float, float, float, float, float, float]] = deque()
        # the gyro angle's extremes over the window (monotonic deques of (t, theta)) and the
        # arm rates' sums: the checks that fail sample after sample cost O(1), not a pass
        # over the window (18-27 us per IMU sample before, while the model is on an edge)
        self._lo: deque[tuple[float, float]] = deque()
        self._hi: deque[tuple[float, float]] = deque()
        self._arm = [0.0, 0.0]

    def reset(self) -> None:
        self._theta = 0.0
        self._w.clear()
        self._lo.clear()
        self._hi.clear()
        self._arm = [0.0, 0.0]

    def observe(self, t: float, rate: float, fx: float, fz: float, arm: tuple[float, float],
                on_edge: bool) -> tuple[float, float] | None:
        """One IMU sample at ``t``: the bias-corrected pitch rate (rad/s), the specific force
        (m/s^2), the arm tracker's boom and stick rates (rad/s); ``on_edge``: the model holds
        an edge unloaded. Returns the window's mean (f_x, f_z) once the base has been still
        and the arm at rest for the whole window (and starts a new one), else None."""
        if not on_edge or not all(map(math.isfinite, (t, rate, fx, fz, *arm))):
            self.reset()
            return None
        w = self._w
        if w:
            self._theta += rate * (t - w[-1][0])
        self._push(t, fx, fz, arm)
        if t - w[0][0] < 0.98 * self.window:
            return None
        n = len(w)
        if (self._hi[0][1] - self._lo[0][1] > self.angle
                or max(abs(self._arm[0]), abs(self._arm[1])) / n >= REST_ARM_RATE):
            return None                 # not still yet: the window slides on
        rows = list(w)
        mean = [sum(r[k] for r in rows) / n for k in (2, 3)]
        if _ringing(rows, mean) or _latched(rows):
            return None
        self.reset()
        return mean[0], mean[1]

    def _push(self, t: float, fx: float, fz: float, arm: tuple[float, float]) -> None:
        """Append a sample and drop those older than the window, keeping the extremes and
        sums."""
        w, th = self._w, self._theta
        w.append((t, th, fx, fz, arm[0], arm[1]))
        self._arm[0] += arm[0]
        self._arm[1] += arm[1]
        while self._lo and self._lo[-1][1] >= th:
            self._lo.pop()
        self._lo.append((t, th))
        while self._hi and self._hi[-1][1] <= th:
            self._hi.pop()
        self._hi.append((t, th))
        while t - w[0][0] > self.window:
            old = w.popleft()
            self._arm[0] -= old[4]
            self._arm[1] -= old[5]
            for ext in (self._lo, self._hi):
                if ext[0][0] <= old[0]:
                    ext.popleft()


def _latched(rows: Sequence[tuple[float, ...]]) -> bool:
    """Every sample of the window has the same specific force: no sensor at rest reads that
    (its noise moves the last digits), a frozen or latched one does, and a frozen IMU must not
    settle a machine that may be tipping."""
    return all(r[2] == rows[0][2] and r[3] == rows[0][3] for r in rows)


def _ringing(rows: Sequence[tuple[float, ...]], mean: list[float]) -> bool:
    """The specific force's mean over a fifth of the window is off the window's."""
    n = len(rows)
    for b in range(REST_BINS):
        part = rows[b * n // REST_BINS:(b + 1) * n // REST_BINS]
        if not part:
            continue
        for k, m in ((2, mean[0]), (3, mean[1])):
            if abs(sum(r[k] for r in part) / len(part) - m) >= REST_ACCEL:
                return True
    return False


__all__ = ['REST_ACCEL', 'REST_ANGLE', 'REST_ARM_RATE', 'REST_SHARE', 'REST_WINDOW', 'RestWatch']
