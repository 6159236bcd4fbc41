# SPDX-License-Identifier: Apache-2.0
# Limits on the normalized valve commands (see ValveCommand), per actuator and direction: the
# largest admissible command, and the braking profile the limiter uses to get there. Only the
# motions that make the stability worse are cut; the others stay free (the operator can always
# move back). Each bound is in [-1, 1] (dimensionless) with min <= 0 <= max; no limit = [-1, 1].

std_msgs/Header header

float64 boom_min
float64 boom_max
float64 stick_min
float64 stick_max

# Braking profile: where the limiter cuts a command to these limits, the magnitude of the
# command falls by at most this per second (1/s). The predictor's rollouts assumed exactly
# this; 0 = not given (the limiter's own cut_rate).
float64 brake_rate
# The operator's abrupt stop of the motion now is predicted to unload an edge: the limiter
# shapes the operator's own stops (a fall or reversal of the command) at soft_stop_rate.
bool soft_stop
# Rate of that shaped stop (1/s): the fastest stop predicted safe; 0 = not given (brake_rate).
float64 soft_stop_rate
# Soft start: in each direction whose SOFT_START_* bit is set, a rise of the command (from
# rest, to a larger command of the same sign, or from zero after a reversal) is taken at no
# more than rise_rate per second (1/s), as the predictor's rollouts assumed where a step
# start was predicted to unload an edge; the other directions rise at once.
uint8 SOFT_START_BOOM_UP = 1
uint8 SOFT_START_BOOM_DOWN = 2
uint8 SOFT_START_STICK_OUT = 4
uint8 SOFT_START_STICK_IN = 8
uint8 soft_start
float64 rise_rate
# Even the gentlest braking is predicted to unload an edge: no safe stop exists; the limits
# and brake_rate are the least harmful ones found.
bool no_safe_stop

# TipOverRisk level (TipOverRisk.LEVEL_*) the limits were derived from.
uint8 level

# Human-readable reasons for the boom and stick limits (empty if unlimited).
string boom_reason
string stick_reason
