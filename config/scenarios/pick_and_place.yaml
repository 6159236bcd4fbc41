# SPDX-License-Identifier: Apache-2.0
# The seed's pick-and-place task (Abo-Shanab & Sepehri 2004, §3, Figs. 6-12). The seed does not
# give its command profile; this one is designed to its description: the grapple starts close
# to the base carrying 5000 kg (boom up q4 = 0.9 rad, stick folded q5 = -2.4 rad), the base at
# rest, and the arm extends to a dumping position far from the base (boom lowered, stick out:
# q4 ~ 0.31, q5 ~ -1.06 rad) with moderate, simultaneous boom-down and stick-out commands eased
# in and out over 1 s, as an operator would. Chosen from a sweep of command levels and
# durations (docs/validation.md) as the profile whose rear edge lifts briefly (~30 mm for ~1 s)
# and sets down again without overturning, as in the seed's Fig. 8.
name: pick_and_place
description: seed pick-and-place, 5000 kg from close to the base to a far dumping position
initial: {q4: 0.9, q5: -2.4}
payload: 5000.0
friction: nominal
ramp: 1.0
duration: 12.0
segments:
  - {t0: 0.5, t1: 4.5, boom: -0.3, stick: 0.3}
