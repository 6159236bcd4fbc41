# SPDX-License-Identifier: Apache-2.0
"""The demo's run plan and its outputs beside the DDS session: which (scenario, limiter) runs,
the ``summary.json`` row of a run, and the display's URL read from its node's log."""

from __future__ import annotations

import math
from pathlib import Path
import re
import subprocess
import time

BUILT_IN_RUNS = [('pick_and_place', False), ('aggressive', False), ('aggressive', True)]


def plan_runs(scenarios: list[str] | None, limiter: str | None) -> list[tuple[str, bool]]:
    """(scenario, limiter) pairs in run order; a scenario file that does not load -> ValueError
    naming it (before anything starts)."""
    from tipover_monitor.model.scenario import ScenarioError, load_scenario

    modes = {'on': [True], 'off': [False], 'both': [False, True], None: [False, True]}[limiter]
    if not scenarios:
        if limiter is None:
            return list(BUILT_IN_RUNS)
        return [(s, m) for s in ('pick_and_place', 'aggressive') for m in modes]
    out = []
    for name in scenarios:
        p = Path(name)
        ref = str(p.resolve()) if p.suffix else name
        try:
            load_scenario(ref)
        except ScenarioError as exc:
            raise ValueError(str(exc)) from exc
        out += [(ref, m) for m in modes]
    return out


def display_url(log: Path, proc: subprocess.Popen[bytes], timeout: float = 20.0) -> str:
    """The URL the display node prints (``display: serving URL``); '' if it does not come."""
    end = time.monotonic() + timeout
    while time.monotonic() < end and proc.poll() is None:
        m = re.search(r'display: serving (\S+)', log.read_text(errors='replace')
                      if log.exists() else '')
        if m:
            return m.group(1)
        time.sleep(0.1)
    return ''


def summary_row(r: dict) -> dict:
    """One run of ``summary.json`` (NaN -> null)."""
    def num(v: float, scale: float = 1.0) -> float | None:
        return float(v) * scale if isinstance(v, float) and math.isfinite(v) else None
    return {'scenario': r['scenario_file'], 'limiter': r['limiter'],
            'max_rear_lift_mm': num(r['max_lift'], 1e3),
            'max_front_lift_mm': num(r['max_front_lift'], 1e3),
            'upright': bool(r['upright']), 'motion_delivered': num(r['delivered']),
            'first_lift_s': num(r['first_lift']), 'first_warning_s': num(r['first_warning']),
            'warning_lead_s': num(r['lead'])}
