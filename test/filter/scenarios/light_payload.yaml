# SPDX-License-Identifier: Apache-2.0
# The aggressive extension with a light load (1000 kg): fast, but never near lifting.
name: light_payload
description: aggressive extension profile with 1000 kg
initial: {q4: 0.9, q5: -2.4}
payload: 1000.0
friction: nominal
ramp: 0.3
duration: 8.0
segments:
  - {t0: 0.5, t1: 4.0, boom: -0.5, stick: 0.8}
