# SPDX-License-Identifier: Apache-2.0
"""A :class:`~tipover_monitor.plant.simulation.Simulation` from the simulator's settings,
ROS-free: the scenario's initial pose, payload and friction (else the settings'), the truth
machine (plant file, slope), its rest state, the sensor profile and the seed.

Seeds: the run's ``seed`` spawns independent generators (``numpy.random.SeedSequence``): key 0
for the plant file's random parameters, keys 1-4 for the sensor streams
(:data:`tipover_monitor.plant.sensors.STREAM_KEYS`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tipover_monitor.model.machine import Machine
from tipover_monitor.plant.config import SimulatorConfig
from tipover_monitor.plant.perturbation import PlantSpec, load_plant_spec
from tipover_monitor.plant.profile import SensorProfile, load_profile
from tipover_monitor.plant.sensors import SensorSuite
from tipover_monitor.plant.simulation import Simulation
from tipover_monitor.plant.tick import Plant, PlantClock
from tipover_monitor.plant.truth_machine import machine_slope, truth_machine

PLANT_SEED_KEY = 0


@dataclass(frozen=True)
class PlantSetup:
    """What a simulation was built from (for its log line and diagnostics)."""

    machine: Machine
    spec: PlantSpec
    profile: SensorProfile
    q4: float
    q5: float
    payload: float
    friction: str


def plant_rng(seed: int) -> np.random.Generator:
    ss = np.random.SeedSequence(entropy=int(seed), spawn_key=(PLANT_SEED_KEY,))
    return np.random.Generator(np.random.PCG64(ss))


def build_simulation(cfg: SimulatorConfig, *, virtual_clock: bool = False
                     ) -> tuple[Simulation, PlantSetup]:
    """``virtual_clock``: every ``advance`` runs one tick (a harness's clock); else the plant
    follows the elapsed time it is given, one tick ahead (the node). Raises
    ``ConfigFileError`` (plant file, profile, machine), ``ScenarioError`` or ``ValueError`` (a
    pose with no rest state), each naming what is wrong."""
    from tipover_monitor.model.equilibrium import rest_state

    q4, q5, payload, friction = cfg.initial_boom, cfg.initial_stick, cfg.payload, cfg.friction
    if cfg.scenario:
        from tipover_monitor.model.scenario import load_scenario

        s = load_scenario(cfg.scenario)
        q4, q5 = s.q4, s.q5
        payload = s.payload if s.payload is not None else payload
        friction = s.friction or friction
    spec = load_plant_spec(cfg.plant)
    profile = load_profile(cfg.sensor_profile)
    machine = truth_machine(spec, machine_file=cfg.machine or None, payload=float(payload),
                            friction=friction, slope=cfg.slope, rng=plant_rng(cfg.seed))
    steps = int(round(1.0 / (cfg.rate * cfg.dt)))
    try:
        x0 = rest_state(machine, q4, q5)
    except ValueError as exc:
        where = f'scenario {cfg.scenario}' if cfg.scenario else 'initial_boom / initial_stick'
        raise ValueError(f'start pose of {where}: {exc}') from exc
    plant = Plant(machine, x0, cfg.dt, cfg.command_timeout)
    slope = machine_slope(machine)
    suite = SensorSuite(profile, steps * cfg.dt, machine.params.gravity, slope, cfg.seed,
                        odom=cfg.publish_odom, spool_feedback=cfg.spool_feedback)
    sim = Simulation(plant, suite, PlantClock(cfg.dt, steps, virtual_clock, cfg.plant_lead),
                     payload=float(machine.params.payload.mass), slope=slope)
    setup = PlantSetup(machine, spec, profile, q4, q5, float(payload),
                       machine.params.friction.set_name)
    return sim, setup
