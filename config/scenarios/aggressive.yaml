# SPDX-License-Identifier: Apache-2.0
# Aggressive variant of the pick-and-place: the same start and load, but faster boom-down and
# stick-out commands, snapped in (0.3 s ramps) and held until the arm runs out to its reach.
# Without help (no limiter) the machine tips over forward onto its front edge: the rear edge
# lifts and the CoM passes beyond the front edge.
name: aggressive
description: fast full-reach extension with 5000 kg; tips the machine over without help
initial: {q4: 0.9, q5: -2.4}
payload: 5000.0
friction: nominal
ramp: 0.3
duration: 10.0
segments:
  - {t0: 0.5, t1: 4.0, boom: -0.5, stick: 0.8}
