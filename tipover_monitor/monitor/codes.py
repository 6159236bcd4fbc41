# SPDX-License-Identifier: Apache-2.0
"""The status, level and edge codes of the monitor, once; equal to the ``tipover_msgs``
constants (``test/monitor/test_codes.py`` reads those from the generated message classes)."""

from tipover_monitor.model.codes import EDGE_FRONT, EDGE_NAMES, EDGE_NONE, EDGE_REAR

# StabilityPrediction.STATUS_*
STATUS_OK = 0
STATUS_NO_STATE = 1
STATUS_FAILED = 2
STATUS_STALE_INPUT = 3

# StateEstimate.STATUS_*
ESTIMATE_OK = 0
ESTIMATE_NO_STATE = 1
ESTIMATE_DEGRADED = 2
ESTIMATE_STALE = 3

# TipOverRisk.LEVEL_* (CommandLimits.level carries the same)
SAFE, CAUTION, WARNING, DANGER, TIPPING = 0, 1, 2, 3, 4
STALE, UNKNOWN = 254, 255
LEVEL_NAMES = {SAFE: 'SAFE', CAUTION: 'CAUTION', WARNING: 'WARNING', DANGER: 'DANGER',
               TIPPING: 'TIPPING', STALE: 'STALE', UNKNOWN: 'UNKNOWN'}
NOT_KNOWN = (STALE, UNKNOWN)

# WhatIf.KIND_*
WHATIF_HOLD, WHATIF_LIMIT, WHATIF_STOP, WHATIF_BRAKE = 0, 1, 2, 3

# CommandLimits.SOFT_START_* (bit per actuator and direction: + = boom up / stick out)
SOFT_START_BOOM_UP, SOFT_START_BOOM_DOWN, SOFT_START_STICK_OUT, SOFT_START_STICK_IN = 1, 2, 4, 8
SOFT_START_ALL = 15


def soft_start_bit(actuator: int, direction: float) -> int:
    """The SOFT_START_* bit of ``actuator`` (0 boom, 1 stick) in the sign of ``direction``."""
    return 1 << (2 * actuator + (0 if direction > 0 else 1))


def level_known(level: int) -> bool:
    """A real risk level (SAFE..TIPPING), not STALE/UNKNOWN (nor a code outside the table)."""
    return SAFE <= level <= TIPPING


def level_name(level: int) -> str:
    return LEVEL_NAMES.get(level, f'LEVEL_{level}')


__all__ = ['CAUTION', 'DANGER', 'EDGE_FRONT', 'EDGE_NAMES', 'EDGE_NONE', 'EDGE_REAR',
           'ESTIMATE_DEGRADED', 'ESTIMATE_NO_STATE', 'ESTIMATE_OK', 'ESTIMATE_STALE',
           'LEVEL_NAMES', 'NOT_KNOWN', 'SAFE', 'SOFT_START_ALL', 'SOFT_START_BOOM_DOWN',
           'SOFT_START_BOOM_UP', 'SOFT_START_STICK_IN', 'SOFT_START_STICK_OUT', 'STALE',
           'STATUS_FAILED', 'STATUS_NO_STATE', 'STATUS_OK', 'STATUS_STALE_INPUT', 'TIPPING',
           'UNKNOWN', 'WARNING', 'WHATIF_BRAKE', 'WHATIF_HOLD', 'WHATIF_LIMIT', 'WHATIF_STOP',
           'level_known', 'level_name', 'soft_start_bit']
