# SPDX-License-Identifier: Apache-2.0
"""Bag tools: record (DDS -> rosbag2 MCAP), replay (bag -> DDS), analyze (offline, no DDS).

``bagio`` is the shared reader/writer (rosbags, MCAP storage, tipover_msgs definitions
embedded); ``errors`` holds the exceptions and the exit codes the three tools share.
"""
