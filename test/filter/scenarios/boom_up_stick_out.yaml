# SPDX-License-Identifier: Apache-2.0
# Fast boom up and stick out together with 5000 kg (the issue's case where cutting both
# commands within ~0.3 s lifted the rear edge earlier than not limiting at all).
name: boom_up_stick_out
description: fast boom up + stick out with 5000 kg
initial: {q4: 0.4, q5: -2.4}
payload: 5000.0
friction: nominal
ramp: 0.2
duration: 6.0
segments:
  - {t0: 0.5, t1: 3.0, boom: 0.8, stick: 0.9}
