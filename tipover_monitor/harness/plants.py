# SPDX-License-Identifier: Apache-2.0
"""The plant side of the closed loop: what a tick integrates and what it delivers.

Two kinds, one interface (``command``, ``tick``, ``first_tick``):

* :class:`ModelPlant`: the truth model (:class:`tipover_monitor.plant.tick.Plant`) under the
  command received by the end of the tick that just passed, the tick's end state handed to a
  sample source (:mod:`tipover_monitor.harness.sources`; perfect sensors) and delivered
  ``sensor_latency`` s later. The loop's original plant (``benchmarks/limits.py``,
  ``test/filter``).
* :class:`SimulatedPlant`: the plant package's
  :class:`~tipover_monitor.plant.simulation.Simulation` on a virtual clock, as the simulator
  node runs it: its truth machine (plant file: perturbations, slope), its sensor models
  (profile: rates, delays, noise, bias, dropouts), one tick ahead (a tick at ``t`` integrates
  ``[t, t + tick]`` under the command held at ``t``), every sample delivered at its own
  delivery time; the ground truth per tick is the run's record.

A tick returns the rows of the run's record it produced (``Row``), the samples with the times
they reach the predictor, and whether the plant stopped (overturned or diverged).
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

from tipover_monitor.harness.sources import SampleSource
from tipover_monitor.model import ground as GR
from tipover_monitor.model.rhs import AUX_G
from tipover_monitor.monitor.samples import Sample


class Row(NamedTuple):
    """The truth at one plant tick (s, N, m above the undeformed spring line, command)."""

    t: float
    fn_rear: float
    fn_front: float
    lift_rear: float
    lift_front: float
    applied_boom: float
    applied_stick: float
    status: int


Tick = tuple[list[Row], list[tuple[float, Sample]], bool]


class ModelPlant:
    """The truth model with a sample source (perfect sensors); see the module docstring."""

    first_tick = 1   # the tick at k * period ends the k-th period

    def __init__(self, machine: Any, q4: float, q5: float, *, plant_dt: float,
                 sample_rate: float, command_timeout: float, sensor_latency: float,
                 samples: SampleSource) -> None:
        from tipover_monitor.model.equilibrium import rest_state
        from tipover_monitor.plant.tick import Plant

        self.plant = Plant(machine, rest_state(machine, q4, q5), plant_dt, command_timeout)
        self.x0_len = machine.params.kinematics.x0
        self.steps = int(round(1.0 / (sample_rate * plant_dt)))
        self.tick_s = 1.0 / sample_rate
        self.samples = samples
        self.sensor_latency = sensor_latency

    def command(self, boom: float, stick: float, now: float) -> None:
        self.plant.command(boom, stick, now)

    def tick(self, now: float) -> Tick:
        p = self.plant
        p.step(self.steps, now - self.tick_s)
        aux = p.aux
        row = Row(now, float(aux[AUX_G + GR.FN_R]), float(aux[AUX_G + GR.FN_F]),
                  float(aux[AUX_G + GR.H_A] - self.x0_len),
                  float(aux[AUX_G + GR.H_B] - self.x0_len),
                  float(p.applied[0]), float(p.applied[1]), int(p.status))
        if p.status != 0:
            return [row], [], True
        t_rx = now + self.sensor_latency
        return [row], [(t_rx, s) for s in self.samples(p.x, now)], False


class SimulatedPlant:
    """A :class:`~tipover_monitor.plant.simulation.Simulation` built on a virtual clock from
    simulator settings (``build_simulation``); see the module docstring. ``truths`` keeps
    every ground-truth record (:class:`tipover_monitor.plant.truth.Truth`)."""

    first_tick = 0   # the tick at k * period integrates the (k+1)-th period

    def __init__(self, cfg: Any) -> None:
        from tipover_monitor.plant.build import build_simulation

        self.sim, self.setup = build_simulation(cfg, virtual_clock=True)
        self.truths: list[Any] = []

    @property
    def payload(self) -> float:
        """The true payload mass (kg)."""
        return float(self.sim.payload)

    def command(self, boom: float, stick: float, now: float) -> None:
        self.sim.command(boom, stick, now)

    def tick(self, now: float) -> Tick:
        from tipover_monitor.plant.simulation import TRUTH

        self.sim.advance(now, now)
        rows: list[Row] = []
        out: list[tuple[float, Sample]] = []
        stopped = False
        for d in self.sim.due(math.inf):
            if d.stream != TRUTH:
                out.append((d.t, d.sample))
                continue
            tr = d.sample
            self.truths.append(tr)
            rows.append(Row(d.t, tr.normal_force_rear, tr.normal_force_front, tr.lift_rear,
                            tr.lift_front, tr.command_boom, tr.command_stick, tr.status))
            stopped |= tr.status != 0
        return rows, out, stopped
