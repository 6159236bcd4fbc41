# SPDX-License-Identifier: Apache-2.0
# A slow creep outwards with 5000 kg, well past the static tipping limit of the pose: no
# dynamics to speak of, the static limit alone.
name: slow_creep
description: slow boom down + stick out with 5000 kg past the static limit
initial: {q4: 0.9, q5: -2.4}
payload: 5000.0
friction: nominal
ramp: 1.0
duration: 16.0
segments:
  - {t0: 0.5, t1: 14.5, boom: -0.12, stick: 0.2}
