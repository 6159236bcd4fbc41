# SPDX-License-Identifier: Apache-2.0
"""Validation report: reproduce the seed's results from the model and go past them.

``python -m tipover_monitor.report.validation [--out docs] [--quick]`` (console script
``validation_report``) regenerates ``docs/validation.md`` and ``docs/figures/*.png``.
ROS-free: numpy, scipy, matplotlib and the model core only.
"""
