# SPDX-License-Identifier: Apache-2.0
"""The plant's machine: the monitor's machine (or a truth machine file), a plant file's changes
and random draws on top (:mod:`tipover_monitor.plant.perturbation`), on level ground or a slope.

:func:`on_slope` is the one place the plant's ground slope reaches the model
(``Machine.with_slope``: frame 0 on the ground, gravity turned); the IMU's gravity direction
and the ground truth's slope read :func:`machine_slope`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tipover_monitor.model.machine import Machine, load_machine
from tipover_monitor.plant import files as F
from tipover_monitor.plant.perturbation import PlantSpec, perturb


def on_slope(machine: Machine, slope: float) -> Machine:
    """``machine`` on ground inclined by ``slope`` rad (seed sense: + = rising towards the
    front edge B): the model's ``Machine.with_slope`` (frame 0 on the ground, gravity turned);
    a slope the model refuses is a named error."""
    if slope == 0.0:
        return machine
    try:
        return machine.with_slope(float(slope))
    except ValueError as exc:
        raise F.ConfigFileError(f'slope {slope:g} rad: {exc}') from exc


def machine_slope(machine: Machine) -> float:
    """The ground slope the machine stands on (rad, seed sense)."""
    return float(machine.params.slope)


def truth_machine(spec: PlantSpec, *, machine_file: str | Path | None = None,
                  payload: float | None = None, friction: str | None = None,
                  slope: float = 0.0, rng: np.random.Generator | None = None) -> Machine:
    """The plant's machine from a plant spec.

    ``machine_file``/``payload``/``friction``: the monitor-side machine the spec starts from (a
    spec naming its own ``machine`` or ``friction`` set replaces them; both naming a machine
    file is an error); ``slope``: a slope given outside the spec (both nonzero is an error);
    ``rng``: draws the spec's random parameters (required when it has any).
    """
    if spec.machine is not None and machine_file:
        raise F.ConfigFileError(f'{spec.source}: names the truth machine {spec.machine}, and '
                                f'a machine file {machine_file} is given too: one of them')
    if spec.slope != 0.0 and slope != 0.0 and spec.slope != slope:
        raise F.ConfigFileError(f'{spec.source}: slope {spec.slope:g} rad, and a slope '
                                f'{slope:g} rad is given too: one of them')
    if spec.random and rng is None:
        raise ValueError(f'{spec.source}: random parameters need a generator (a seed)')
    from tipover_monitor.model import MachineFileError

    try:
        base = load_machine(spec.machine or machine_file or None, payload=payload,
                            friction=spec.friction or friction, ground_model=spec.ground_model)
    except (MachineFileError, KeyError, ValueError) as exc:
        raise F.ConfigFileError(f'{spec.source}: machine: {exc}') from exc
    params = perturb(base.params, spec, rng if rng is not None else np.random.default_rng(0))
    return on_slope(Machine(params), spec.slope or slope)
