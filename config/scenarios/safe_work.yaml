# SPDX-License-Identifier: Apache-2.0
# Safe work: a 60 s duty cycle that stays well away from the tipping limit, for the false-alarm
# rate of ordinary work (issue 13: below 1 per hour). Four moves out with 3000 kg (boom down,
# stick out, 3 s at a fifth of full command) and back (boom up, stick in), with pauses. On the
# monitor's machine the load-transfer margin stays at or above 0.39 (0.48-0.62 at rest), well
# above the warning margin 0.25; the way back returns the arm to within ~0.06 rad of its start.
# Unlike slow_safe (whose end pose has a true margin of 0.06-0.11: slow work near the limit),
# a warning here is a false alarm whichever way it is counted.
name: safe_work
description: four slow moves out and back with 3000 kg, 60 s, margin >= 0.39 (no warning due)
initial: {q4: 0.9, q5: -2.4}
payload: 3000.0
friction: nominal
ramp: 1.0
duration: 60.0
segments:
  - {t0: 0.5, t1: 3.5, boom: -0.2, stick: 0.2}
  - {t0: 7.0, t1: 10.0, boom: 0.35, stick: -0.155}
  - {t0: 15.5, t1: 18.5, boom: -0.2, stick: 0.2}
  - {t0: 22.0, t1: 25.0, boom: 0.35, stick: -0.155}
  - {t0: 30.5, t1: 33.5, boom: -0.2, stick: 0.2}
  - {t0: 37.0, t1: 40.0, boom: 0.35, stick: -0.155}
  - {t0: 45.5, t1: 48.5, boom: -0.2, stick: 0.2}
  - {t0: 52.0, t1: 55.0, boom: 0.35, stick: -0.155}
