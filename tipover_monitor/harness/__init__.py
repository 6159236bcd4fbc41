# SPDX-License-Identifier: Apache-2.0
"""A ROS-free closed loop on a virtual clock: the truth plant, the predictor, the warning and
(optionally) the limiter in one process, scheduled as the nodes schedule themselves
(``loop.py``); the samples the predictor gets (``sources.py``); what a run measured
(``result.py``)."""
