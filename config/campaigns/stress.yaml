# SPDX-License-Identifier: Apache-2.0
# The stress campaign: the nasty corners. Full-speed commands of both signs, abrupt stops
# (0.05 s) and full-speed reversals in most profiles, long holds that run the cylinders into
# their end stops, overloads up to 8 t, low friction (config/plants/low_friction.yaml), soft
# springs, the 5 deg slope plant file (with its own friction) and generated slopes up to
# +-0.015 rad (the seed's ground friction, mu_s = 0.05, holds the machine only to 2.9 deg, the
# low set's 0.02 to 1.1 deg: a steeper draw would slide, and the plant refuses to build it),
# the stick reversal against its end stop; each without and with the limiter, on the
# realistic sensors.
# Format: tipover_monitor/campaign/spec.py.
schema: tipover_monitor/campaign/1
name: stress
description: abrupt stops, full-speed reversals, end stops, overloads, low friction, slopes
seed: 13
trials: 200
sensor_profile: realistic
plants: [campaign_spread, low_friction, soft_springs, slope_5deg]
limiter: [false, true]
scenarios:
  - {file: stick_reversal_endstop, repeat: 4}
  - {file: aggressive, repeat: 4}
generator:
  initial: {q4: [-0.1, 0.93], q5: [-2.6, -1.4]}   # rad; the boom cylinder reaches its end stop at q4 = 0.94
  payload: [4000, 8000]
  slope: [-0.015, 0.015]
  segments: [1, 3]
  duration: [0.8, 5.0]
  gap: [0.0, 0.5]
  boom: [-1.0, 1.0]
  stick: [-1.0, 1.0]
  ramp: [0.05, 0.4]
  abrupt_stop: 0.6
  reversal: 0.5
  tail: 2.5
