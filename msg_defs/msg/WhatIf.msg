# SPDX-License-Identifier: Apache-2.0
# One tested future of a stability prediction (a what-if rollout), by kind:
# - KIND_HOLD: the command of one actuator in one direction scaled by `scale`, everything else
#   as in the nominal rollout, held over the horizon;
# - KIND_LIMIT: the result of the limit search for (actuator, direction): `command` is the
#   largest admissible command of that actuator in that direction (+-1: free), i.e. held until
#   the next cycle can act and then braked to rest at `brake_rate`, the rollout keeps the margin
#   with no edge unloading for every model of the ensemble; min_margin / time_to_unload are that
#   rollout's worst case (NaN: a free direction that restores stability, not tested);
# - KIND_STOP: the operator's own abrupt stop from the command now; admissible false: it is
#   predicted to unload an edge, the limiter is to shape stops at the KIND_BRAKE rate;
# - KIND_BRAKE: the limiter's braking profile (`brake_rate`), the stop from now at that rate;
#   admissible false: no braking profile gives a safe stop (the least harmful one is given).

uint8 ACTUATOR_BOOM = 0
uint8 ACTUATOR_STICK = 1

int8 DIRECTION_POSITIVE = 1
int8 DIRECTION_NEGATIVE = -1
int8 DIRECTION_NONE = 0

uint8 KIND_HOLD = 0
uint8 KIND_LIMIT = 1
uint8 KIND_STOP = 2
uint8 KIND_BRAKE = 3

# What was tested (KIND_*).
uint8 kind
# Which actuator was varied (ACTUATOR_*; 0 for KIND_STOP / KIND_BRAKE, which stop both).
uint8 actuator
# Which command direction the scale applies to (DIRECTION_*; NONE for KIND_STOP / KIND_BRAKE).
int8 direction
# Command multiplier applied to that actuator in that direction (dimensionless; KIND_LIMIT:
# the limit over the held command, may exceed 1).
float64 scale
# KIND_LIMIT: the largest admissible command of that actuator (normalized, signed, [-1, 1]).
float64 command
# Spool-closing rate of the braking in this rollout (1/s, normalized command per second; NaN
# for KIND_HOLD).
float64 brake_rate
# The rollout passed the admissibility test (margin kept, no edge unloading).
bool admissible
# KIND_LIMIT: the soft start of this direction (1/s): the rise towards `command` was rolled
# out at no more than this per second, as the limiter is then to take it (a step start was
# predicted to unload an edge); 0 = a rise is taken at once.
float64 rise_rate

# Smallest load-transfer margin over the rollout ([0, 1]).
float64 min_margin
# True if an edge unloads (normal force 0) within the rollout; the rollout ends there.
bool unload_predicted
# Time to that unloading (s, from the rollout start; NaN if none).
float64 time_to_unload
