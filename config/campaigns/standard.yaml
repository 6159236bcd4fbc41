# SPDX-License-Identifier: Apache-2.0
# The standard campaign (~1000 trials): the realistic sensor profile, a random truth machine per
# trial (config/plants/campaign_spread.yaml: stiffness, damping, friction, masses, CoM offsets,
# hydraulics, x0 0.6-1.5 m), every scenario without and with the limiter. The scenario files
# come first: the slow safe work (its false alarms per hour: the target is below 1) and the
# seed's work cycle; then 480 generated operator profiles over the machine's working range:
# from a folded or half-extended arm with 3-6.5 t, boom and stick commands of both signs (an
# extension with boom down + stick out is what tips it forward), holds long enough for the arm
# to run out (lift-offs more than 1 s after the command that causes them: those the monitor
# must not miss), some abrupt stops and reversals, slopes up to +-3 deg.
# Format: tipover_monitor/campaign/spec.py.
schema: tipover_monitor/campaign/1
name: standard
description: 495 scenarios (generated + slow_safe + work_cycle) x limiter off/on, realistic sensors
seed: 2026
trials: 480
sensor_profile: realistic
plants: [campaign_spread]
limiter: [false, true]
scenarios:
  - {file: slow_safe, repeat: 10}
  - {file: work_cycle, repeat: 2}
  - {file: pick_and_place, repeat: 3}
generator:
  initial: {q4: [0.3, 0.9], q5: [-2.4, -1.8]}
  payload: [3000, 6500]
  slope: [-0.05, 0.05]
  segments: [1, 3]
  duration: [1.0, 4.0]
  gap: [0.0, 1.0]
  boom: [-0.6, 0.6]
  stick: [-0.3, 1.0]
  ramp: [0.2, 1.0]
  abrupt_stop: 0.2
  reversal: 0.15
  tail: 2.5
