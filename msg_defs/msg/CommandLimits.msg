# SPDX-License-Identifier: Apache-2.0
# Suggested limits on the normalized valve commands (see ValveCommand), per actuator and
# direction: only the motions that make the stability worse are cut.
# Each bound is in [-1, 1] (dimensionless) with min <= 0 <= max; no limit = [-1, 1].

std_msgs/Header header

float64 boom_min
float64 boom_max
float64 stick_min
float64 stick_max

# TipOverRisk level (TipOverRisk.LEVEL_*) the limits were derived from.
uint8 level

# Human-readable reasons for the boom and stick limits (empty if unlimited).
string boom_reason
string stick_reason
