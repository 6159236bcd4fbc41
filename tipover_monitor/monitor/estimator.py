# SPDX-License-Identifier: Apache-2.0
"""State estimate from published measurements only (joint states, base odometry, hydraulics).

The three streams are buffered separately; once all three carry the same stamp (the plant
samples them together) they are fused: bristle deflections from the measured base motion
(:class:`BristleObserver`), payload from the pressures (:class:`PayloadEstimator`, with qdd from
a low-passed difference of the measured qd). Staleness is tracked per stream on the receiver's
clock.
"""

from __future__ import annotations

import math

import numpy as np

from tipover_monitor.conversions import Measurement
from tipover_monitor.model.estimation import (
    BristleObserver,
    PayloadEstimator,
    joint_torques_from_pressures,
    state_from_measurements,
)
from tipover_monitor.model.machine import Machine

STREAMS = ('joints', 'base', 'hydraulics')


class StateEstimator:
    def __init__(self, machine: Machine, payload_prior: float, qdd_time_constant: float = 0.05,
                 payload_time_constant: float = 3.0, min_speed: float = 0.02) -> None:
        self.machine = machine
        self.bristles = BristleObserver(machine)
        self.payload = PayloadEstimator(machine, prior=payload_prior,
                                        time_constant=payload_time_constant)
        self.qdd_tc = qdd_time_constant
        self.min_speed = min_speed
        self._parts: dict[str, tuple[float, tuple[np.ndarray, ...]]] = {}
        self._rx: dict[str, float] = {}
        self._last_fused = -math.inf
        self._qd_prev: np.ndarray | None = None
        self._qdd = np.zeros(5)
        self.x: np.ndarray | None = None
        self.stamp = math.nan
        self.received_at = math.nan
        self.n_fused = 0

    def add(self, stream: str, stamp: float, now: float, *values: np.ndarray) -> bool:
        """Buffer one measurement; returns True if a new state was fused."""
        if stream not in STREAMS:
            raise ValueError(f'unknown stream {stream!r}')
        self._parts[stream] = (stamp, values)
        self._rx[stream] = now
        return self._try_fuse(now)

    def _try_fuse(self, now: float) -> bool:
        if len(self._parts) < len(STREAMS):
            return False
        stamps = {self._parts[s][0] for s in STREAMS}
        if len(stamps) != 1:
            return False
        stamp = stamps.pop()
        if stamp <= self._last_fused:
            return False
        (qj, qdj) = self._parts['joints'][1]
        (qb, qdb) = self._parts['base'][1]
        (spool, pr) = self._parts['hydraulics'][1]
        q = np.concatenate([qb, qj])
        qd = np.concatenate([qdb, qdj])
        dt = stamp - self._last_fused if math.isfinite(self._last_fused) else 0.0
        z = self.bristles.update(q, qd, dt)
        if self._qd_prev is not None and 0.0 < dt < 0.5:
            raw = (qd - self._qd_prev) / dt
            a = dt / (self.qdd_tc + dt)
            self._qdd += a * (raw - self._qdd)
            # Payload only observable with motion or a held load; all samples are informative
            # through gravity, so update every fused sample.
            tau = joint_torques_from_pressures(self.machine, q, qd, pr)
            self.payload.update(q, qd, self._qdd, tau, dt)
        self._qd_prev = qd
        self.x = state_from_measurements(q, qd, z, spool, pr)
        self.stamp = stamp
        self.received_at = now
        self._last_fused = stamp
        self.n_fused += 1
        return True

    def measurement(self) -> Measurement | None:
        if self.x is None:
            return None
        return Measurement(self.stamp, self.x[0:5].copy(), self.x[5:10].copy(),
                           self.x[12:14].copy(), self.x[14:18].copy())

    def age(self, now: float) -> float:
        """Age (s) of the oldest of the three streams' last arrival; inf if one never came."""
        if len(self._rx) < len(STREAMS):
            return math.inf
        return now - min(self._rx.values())

    def stale_streams(self, now: float, timeout: float) -> list[str]:
        return [s for s in STREAMS if now - self._rx.get(s, -math.inf) > timeout]

    @property
    def payload_estimate(self) -> float:
        return self.payload.estimate
