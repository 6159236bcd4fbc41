# SPDX-License-Identifier: Apache-2.0
# Bringing a 3000 kg load in from far out: boom up and stick in at a working speed. Stability
# only improves; a limiter has nothing to cut.
name: retract_safe
description: 3000 kg brought in from reach (boom up, stick in)
initial: {q4: 0.35, q5: -1.2}
payload: 3000.0
friction: nominal
ramp: 0.5
duration: 7.0
segments:
  - {t0: 0.5, t1: 5.0, boom: 0.5, stick: -0.5}
