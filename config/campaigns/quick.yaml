# SPDX-License-Identifier: Apache-2.0
# The quick campaign: a handful of short trials (~1 min on one core, ~40 s on a 2-worker
# loopback cluster), run by the tests in-process and on a cluster and compared. Every
# scenario runs without and with the limiter. Format: tipover_monitor/campaign/spec.py.
schema: tipover_monitor/campaign/1
name: quick
description: 7 generated scenarios x limiter off/on on the realistic sensors and random plants
seed: 7
trials: 7
sensor_profile: realistic
plants: [campaign_spread]
limiter: [false, true]
generator:
  initial: {q4: [0.3, 0.9], q5: [-2.4, -1.8]}
  payload: [3000, 6500]
  slope: [-0.03, 0.03]
  segments: [1, 2]
  duration: [1.0, 3.5]
  gap: [0.0, 0.5]
  boom: [-0.6, 0.5]
  stick: [-0.2, 1.0]
  ramp: [0.2, 0.8]
  abrupt_stop: 0.25
  reversal: 0.2
  tail: 2.0
