# SPDX-License-Identifier: Apache-2.0
# Normalized spool commands of the boom, stick and swing valves.
# Each command is in [-1, 1] (dimensionless, fraction of full spool stroke); values outside
# that range are rejected by the receivers.

std_msgs/Header header

# Largest |swing| accepted: swing is locked in the planar model (dimensionless).
float64 SWING_LOCKED_TOLERANCE = 0.000001

# Boom spool [-1, 1]; + = boom up (boom cylinder extends).
float64 boom
# Stick spool [-1, 1]; + = stick out, away from the machine (stick cylinder retracts).
float64 stick
# Swing spool [-1, 1]; locked in the planar model: must be 0 within SWING_LOCKED_TOLERANCE,
# otherwise the command is rejected.
float64 swing
