# SPDX-License-Identifier: Apache-2.0
"""The example limiter's logic, ROS-free: operator command -> the command the machine gets.

* Limits are taken only when they keep their contract (``conversions.outcomes.limits_problem``:
  finite, in [-1, 1], min <= 0 <= max, a known level); invalid, STALE/UNKNOWN or missing limits
  for ``limits_timeout`` -> fail-safe: the cap +/- ``fail_safe_limit`` *intersected* with the
  last valid limits (a direction cut to 0 stays at 0; fail-safe never loosens).
* The braking profile (``monitor/braking.py``, the one every rollout of the limit search
  assumed): a limit that cuts a command that was flowing does not snap the spool shut; the
  applied value falls towards the limit at no more than the limits' ``brake_rate`` per second
  (``cut_rate`` where the limits give none).
* Soft start (``braking.soft_start``): in each direction the limits mark (``soft_start``), a
  rise of the command (from rest, or from zero after a reversal) is taken at no more than the
  limits' ``rise_rate`` per second, as the predictor's rollouts assumed there.
* Outside a soft stop the output never exceeds or reverses the operator's command: per
  actuator it lies between 0 and the operator's value.
* Soft stop: where the predictor found the operator's abrupt stop of the motion now unsafe
  (``soft_stop`` in the limits) and ``soft_stop`` is enabled here, the operator's own falls are
  shaped too (``braking.brake_step``): a release or a reversal falls from what was applied at
  ``soft_stop_rate`` (the fastest stop predicted safe; through zero), rises are taken at once.
  The output may then stay above the operator's falling command for at most |applied| /
  soft_stop_rate s; it never exceeds what was applied nor the limits.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

from tipover_monitor.monitor.braking import brake_step, soft_start, warm_up
from tipover_monitor.monitor.limits import FAIL_SAFE, Limits, intersect_fail_safe
from tipover_monitor.settings.schema import Settings, setting


@dataclass(frozen=True)
class LimiterConfig(Settings):
    limits_timeout: float = setting(0.5, unit='s', lo=0.05, hi=10.0,
                                    description='Limits older than this -> fail-safe cap')
    fail_safe_limit: float = setting(0.2, unit='1', lo=0.0, hi=1.0,
                                     description='|command| cap without fresh valid limits, '
                                     'intersected with the last valid limits')
    cut_rate: float = setting(1.0, unit='1/s', lo=0.1, hi=1000.0,
                              description='Fastest reduction of a limited command where the '
                              'limits give no brake_rate (the fail-safe before any search): a '
                              'soft stop instead of snapping the spool shut, whose deceleration '
                              'transient itself rocks the base',
                              source='closed loop: a 3/s cut of a fast extension lifted the '
                              'rear edge 160 mm')
    soft_stop: bool = setting(True, unit='', description='Shape the operator\'s own stops at the '
                              'braking rate when the limits say an abrupt stop is unsafe')
    base_frame: str = setting('base_link', unit='', description='Frame id of the output '
                              'commands (the operator\'s header is kept)')


def soft_limit(applied: float, target: float, raw: float, max_cut: float,
               shape_stop: bool = False, max_rise: float = math.inf) -> float:
    """The command to send: ``target`` (the operator command clipped to the limits), except
    that when the limit cuts a command that was flowing (same sign as the operator's), it
    falls towards ``target`` by at most ``max_cut`` per call (:func:`braking.brake_step`),
    and a rise beyond what was applied is taken at no more than ``max_rise`` per call (the
    soft start; ``inf``: at once). Never beyond the operator's ``raw`` nor of the other sign,
    unless ``shape_stop``: then every fall (the operator's own too) is taken at ``max_cut``
    per call."""
    clipped = abs(target - raw) > 1e-12
    if shape_stop or (clipped and abs(target) < abs(applied) and raw * applied > 0.0):
        out = brake_step(applied, target, max_cut)
    else:
        out = target
    out = soft_start(applied, out, max_rise)
    if shape_stop:
        return out
    # between 0 and raw: the limiter only ever takes motion away
    return min(max(out, min(0.0, raw)), max(0.0, raw))


class CommandLimiter:
    def __init__(self, cfg: LimiterConfig) -> None:
        warm_up()                             # the compiled steps, before the first command
        self.cfg = cfg
        self.valid: Limits | None = None      # last limits that kept the contract
        self.valid_rx = -math.inf
        self.applied = [0.0, 0.0]
        self.t_last: float | None = None
        self.n_invalid = 0
        self.last_problem = ''

    def on_limits(self, limits: Limits | None, problem: str | None, now: float) -> None:
        """A received CommandLimits: ``limits`` if it kept its contract, else ``problem``."""
        if problem is not None or limits is None:
            self.n_invalid += 1
            self.last_problem = problem or 'no limits'
            return
        self.valid = limits
        self.valid_rx = now
        self.last_problem = ''

    def limits_now(self, now: float) -> tuple[Limits, bool]:
        """The limits in force and whether they are the fail-safe."""
        fresh = self.valid is not None and now - self.valid_rx <= self.cfg.limits_timeout
        if fresh and not self.last_problem:
            assert self.valid is not None
            return self.valid, False
        why = (self.last_problem if self.last_problem else
               'no limits yet' if self.valid is None else
               f'limits {now - self.valid_rx:.2f} s old')
        return intersect_fail_safe(self.valid or Limits(), self.cfg.fail_safe_limit, why), True

    def apply(self, raw: tuple[float, float], now: float) -> tuple[tuple[float, float], Limits]:
        """The command to send for the operator's ``raw`` (boom, stick) at ``now``."""
        lim, _ = self.limits_now(now)
        target = lim.clip(raw)
        dt = 0.0 if self.t_last is None else max(0.0, now - self.t_last)
        self.t_last = now
        rate = lim.brake_rate if lim.brake_rate > 0.0 else self.cfg.cut_rate
        shape = self.cfg.soft_stop and lim.soft_stop
        soft = lim.soft_stop_rate if lim.soft_stop_rate > 0.0 else rate
        out = tuple(soft_limit(self.applied[a], target[a], raw[a],
                               (rate if abs(target[a] - raw[a]) > 1e-12 else soft) * dt, shape,
                               lim.rise_rate * dt if lim.shapes_rise(a, target[a]) else math.inf)
                    for a in (0, 1))
        self.applied = [out[0], out[1]]
        return (out[0], out[1]), lim


__all__ = ['FAIL_SAFE', 'CommandLimiter', 'LimiterConfig', 'soft_limit']
