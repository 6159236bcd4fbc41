# SPDX-License-Identifier: Apache-2.0
# Slow, safe variant: gentle commands that stop well inside the static tipping limit; both
# edges stay loaded throughout (min load-transfer margin ~0.09).
name: slow_safe
description: gentle partial extension with 5000 kg; both edges stay on the ground
initial: {q4: 0.9, q5: -2.4}
payload: 5000.0
friction: nominal
ramp: 1.0
duration: 10.0
segments:
  - {t0: 0.5, t1: 3.5, boom: -0.2, stick: 0.3}
