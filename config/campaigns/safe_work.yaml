# SPDX-License-Identifier: Apache-2.0
# One hour of safe work (config/scenarios/safe_work.yaml, 60 s each): the false alarms per hour
# of ordinary work (issue 13's target: below 1 per hour), on the realistic sensor profile and a
# random truth machine per trial (config/plants/campaign_spread.yaml), without and with the
# limiter (what the limiter costs on work that never comes near lifting). No generated
# scenarios. Format: tipover_monitor/campaign/spec.py.
schema: tipover_monitor/campaign/1
name: safe_work
description: 30 x safe_work (60 s) x limiter off/on, realistic sensors, random plants (1 h)
seed: 2027
trials: 0
sensor_profile: realistic
plants: [campaign_spread]
limiter: [false, true]
scenarios:
  - {file: safe_work, repeat: 30}
