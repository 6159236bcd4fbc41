# SPDX-License-Identifier: Apache-2.0
"""Valve-command profiles: piecewise-linear tables of (t, u_boom, u_stick)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ValveProfile:
    """Command table: ``times`` (n,) s strictly increasing, ``values`` (n, 2) in [-1, 1]."""

    times: np.ndarray
    values: np.ndarray

    def __post_init__(self) -> None:
        t = np.ascontiguousarray(self.times, dtype=float).reshape(-1)
        v = np.ascontiguousarray(self.values, dtype=float).reshape(-1, 2)
        if t.shape[0] != v.shape[0] or t.shape[0] == 0:
            raise ValueError('valve profile: times and values must have the same, non-zero length')
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(v))):
            raise ValueError('valve profile: times and values must be finite')
        if np.any(np.diff(t) <= 0.0):
            raise ValueError('valve profile: times must be strictly increasing')
        if np.any(np.abs(v) > 1.0):
            raise ValueError('valve profile: commands must lie in [-1, 1]')
        object.__setattr__(self, 'times', t)
        object.__setattr__(self, 'values', v)

    @classmethod
    def constant(cls, u_boom: float, u_stick: float) -> ValveProfile:
        return cls(np.array([0.0]), np.array([[u_boom, u_stick]]))

    @classmethod
    def from_segments(cls, segments: list[tuple[float, float, float, float]],
                      ramp: float = 0.2) -> ValveProfile:
        """Segments (t_start, t_end, u_boom, u_stick), zero between them, linear ramps of
        ``ramp`` s at each start and end (the operator's hand on the pilot joystick)."""
        pts: dict[float, np.ndarray] = {0.0: np.zeros(2)}
        for t0, t1, ub, us in segments:
            if t1 - t0 < 2 * ramp:
                raise ValueError(f'valve profile: segment {t0}-{t1} s shorter than its ramps')
            u = np.array([ub, us])
            pts.setdefault(t0, np.zeros(2))
            pts[t0 + ramp] = u
            pts[t1 - ramp] = u
            pts[t1] = np.zeros(2)
        t = np.array(sorted(pts))
        return cls(t, np.array([pts[k] for k in t]))

    def at(self, t: float) -> np.ndarray:
        """Command at time t (held at the ends)."""
        return np.array([np.interp(t, self.times, self.values[:, k]) for k in range(2)])

    def scaled(self, boom: float = 1.0, stick: float = 1.0) -> ValveProfile:
        """The same profile with each actuator's command multiplied (clipped to [-1, 1])."""
        v = np.clip(self.values * np.array([boom, stick]), -1.0, 1.0)
        return ValveProfile(self.times, v)

    @property
    def duration(self) -> float:
        return float(self.times[-1])
