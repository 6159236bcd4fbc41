# SPDX-License-Identifier: Apache-2.0
# Format: tipover_monitor/plant/perturbation.py.
schema: tipover_monitor/plant/1
name: ground_eq17
description: >-
  the ground forces in the form of the seed's eq. (17) as printed instead of the virtual-work
  form the monitor uses (docs/model.md, "Generalized ground forces"): friction lever arms
  q2 -/+ b sin q3 and the slip velocities of the edges. Everything else is the monitor's
  machine: a model-form study (docs/campaigns.md) of how much the ground-force form the seed
  leaves open moves the lift-offs and the warnings.
ground_model: eq17
