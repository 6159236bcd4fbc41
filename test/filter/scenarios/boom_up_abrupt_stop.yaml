# SPDX-License-Identifier: Apache-2.0
# A fast boom-up with a heavy load (6200 kg) from a low boom, released in 50 ms: the arm's
# momentum carries on after the stop and lifts the rear edge some 0.55 s later (dynamic
# overshoot of the operator's own abrupt stop; without the stop nothing lifts).
name: boom_up_abrupt_stop
description: full-speed boom up with 6200 kg, stopped in 50 ms
initial: {q4: -0.1, q5: -2.4}
payload: 6200.0
friction: nominal
ramp: 0.05
duration: 5.0
segments:
  - {t0: 0.5, t1: 1.6, boom: 1.0, stick: 0.0}
