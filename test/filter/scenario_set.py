# SPDX-License-Identifier: Apache-2.0
"""Shared by the filter tests: the scenario set written for them."""

from pathlib import Path

SCENARIOS = Path(__file__).resolve().parent / 'scenarios'
