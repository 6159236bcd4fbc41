# SPDX-License-Identifier: Apache-2.0
"""ROS-free monitoring logic: risk levels, directional limits, state estimation."""
