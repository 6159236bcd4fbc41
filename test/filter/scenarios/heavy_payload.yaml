# SPDX-License-Identifier: Apache-2.0
# A moderate extension with a heavy load (6500 kg) from the folded pose.
name: heavy_payload
description: moderate boom down + stick out with 6500 kg
initial: {q4: 0.9, q5: -2.4}
payload: 6500.0
friction: nominal
ramp: 0.5
duration: 8.0
segments:
  - {t0: 0.5, t1: 4.5, boom: -0.2, stick: 0.3}
