# SPDX-License-Identifier: Apache-2.0
"""Errors the model core raises instead of returning a result it cannot vouch for."""

from __future__ import annotations


class ModelDivergence(RuntimeError):
    """The integration produced NaN/inf or left the model's domain; no result is returned.

    ``t`` is the time (s, from the rollout start) of the first bad step, ``reason`` what was wrong.
    """

    def __init__(self, t: float, reason: str) -> None:
        super().__init__(f'model diverged at t = {t:.4f} s: {reason}')
        self.t = t
        self.reason = reason
