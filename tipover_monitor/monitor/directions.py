# SPDX-License-Identifier: Apache-2.0
"""Which command direction of each actuator restores stability and which makes it worse: the
static margin of the pose (``integrator.horizontal_margins``) about the edge that stays on the
ground when the edge at risk lifts. The limit search (``monitor/limit_search.py``) cuts only the
worsening directions and never cuts a restoring one below its floor."""

from __future__ import annotations

import numpy as np

from tipover_monitor.model import integrator as IN

MOVING = 1e-3          # |u| above this counts as a commanded motion
VALVE_SIGN = (1.0, 1.0)  # a positive valve command raises q4 (boom up) / q5 (stick out)
STATIC_STEP = 0.01     # rad: finite difference of the static margin


def restoring(x0: np.ndarray, P: np.ndarray, rear_at_risk: bool) -> tuple[int, int]:
    """Per actuator, the command direction (+1 / -1) that moves the CoM away from the tipping
    edge (the static margin about the edge that stays on the ground rises)."""
    pts = np.empty((7, 2))
    side = 1 if rear_at_risk else 0     # rear lifts -> tips about the front edge
    base = IN.horizontal_margins(x0, P, pts)[side]
    out = []
    for a in (0, 1):
        x = x0.copy()
        x[3 + a] += STATIC_STEP
        up = IN.horizontal_margins(x, P, pts)[side] >= base
        out.append(int(VALVE_SIGN[a]) if up else -int(VALVE_SIGN[a]))
    return out[0], out[1]


def worsening(x0: np.ndarray, u: np.ndarray, P: np.ndarray, rear_at_risk: bool) -> list[bool]:
    """Per actuator: it is moving, in the direction that is not the restoring one."""
    back = restoring(x0, P, rear_at_risk)
    return [abs(u[a]) > MOVING and (1 if u[a] > 0 else -1) != back[a] for a in (0, 1)]
