# SPDX-License-Identifier: Apache-2.0
"""Predictive tip-over monitor for hydraulic mobile manipulators (ROS 2 Jazzy)."""

__version__ = '0.1.0'
