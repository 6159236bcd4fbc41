# SPDX-License-Identifier: Apache-2.0
# Fast extension with 4000 kg: full stick out and boom down snapped in (0.2 s ramps), held to
# full reach. Without a limiter the rear edge lifts and the machine goes over the front edge.
name: fast_extension
description: full-speed stick out + boom down with 4000 kg, to full reach
initial: {q4: 0.9, q5: -2.4}
payload: 4000.0
friction: nominal
ramp: 0.2
duration: 8.0
segments:
  - {t0: 0.5, t1: 4.0, boom: -0.6, stick: 1.0}
