# SPDX-License-Identifier: Apache-2.0
# A 60 s duty cycle: the pick-and-place move (config/scenarios/pick_and_place.yaml) out to the
# dumping position and back, four times, with pauses as an operator releases the grapple.
# Each move out lifts the rear edge briefly. The way back needs a larger boom-up command (the
# boom lifts 5000 kg against gravity) and a smaller stick-in one (the load helps it in): with
# these the arm returns to within ~0.02 rad of its start each cycle. Used for long-run
# benchmarks (bag recording, bag analysis speed).
name: work_cycle
description: four pick-and-place cycles out and back with 5000 kg, 60 s
initial: {q4: 0.9, q5: -2.4}
payload: 5000.0
friction: nominal
ramp: 1.0
duration: 60.0
segments:
  - {t0: 0.5, t1: 4.5, boom: -0.3, stick: 0.3}
  - {t0: 8.0, t1: 12.0, boom: 0.68, stick: -0.18}
  - {t0: 15.5, t1: 19.5, boom: -0.3, stick: 0.3}
  - {t0: 23.0, t1: 27.0, boom: 0.68, stick: -0.18}
  - {t0: 30.5, t1: 34.5, boom: -0.3, stick: 0.3}
  - {t0: 38.0, t1: 42.0, boom: 0.68, stick: -0.18}
  - {t0: 45.5, t1: 49.5, boom: -0.3, stick: 0.3}
  - {t0: 53.0, t1: 57.0, boom: 0.68, stick: -0.18}
