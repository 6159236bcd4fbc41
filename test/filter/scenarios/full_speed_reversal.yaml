# SPDX-License-Identifier: Apache-2.0
# Full-speed stick out, then reversed in 0.1 s to full stick in, with 4000 kg and the boom
# lowered: the reversal is the largest deceleration an operator can command.
name: full_speed_reversal
description: full stick out reversed to full stick in, 4000 kg
initial: {q4: 0.5, q5: -2.2}
payload: 4000.0
friction: nominal
ramp: 0.1
duration: 5.0
segments:
  - {t0: 0.5, t1: 1.8, boom: 0.0, stick: 1.0}
  - {t0: 1.8, t1: 3.3, boom: 0.0, stick: -1.0}
