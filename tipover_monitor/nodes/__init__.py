# SPDX-License-Identifier: Apache-2.0
"""Thin rclpy wrappers (one process each) around the model and the monitor logic."""
