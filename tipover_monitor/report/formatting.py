# SPDX-License-Identifier: Apache-2.0
"""Number formatting of the report: a dash for what is not finite, millimetres from metres."""

from __future__ import annotations

import math


def fmt(v: float | None, nd: int = 1, unit: str = '') -> str:
    """``v`` with ``nd`` decimals and an optional unit; an em dash for None, NaN or inf."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return '—'
    s = f'{v:.{nd}f}'
    return f'{s} {unit}'.rstrip() if unit else s


def num(v: float, nd: int = 1) -> str:
    """``v`` with ``nd`` decimals, without the sign of a value that rounds to zero."""
    s = f'{v:.{nd}f}'
    return s[1:] if s.startswith('-') and float(s) == 0.0 else s


def mm(v: float, nd: int = 1) -> str:
    """A length in m shown in mm."""
    return fmt(1e3 * v, nd, 'mm')


def cell(v: object, spec: str = '.2f') -> str:
    """A table cell: ``v`` formatted with ``spec`` if it is a finite number, else a dash."""
    return format(v, spec) if isinstance(v, (int, float)) and math.isfinite(v) else '-'
