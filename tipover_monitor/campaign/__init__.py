# SPDX-License-Identifier: Apache-2.0
"""Closed-loop robustness campaigns of the monitor, ROS-free: a campaign file (``spec.py``),
the trials it stands for (``generate.py``), one trial through the harness on the plant
package's simulation (``trial.py``), the figures over many (``metrics.py``: the summary;
``thresholds.py``: the levels recomputed under other thresholds), the engine that runs them
in-process or on dask.distributed (``engine.py``), the PNG report (``report.py``) and the
``tipover_campaign`` command (``cli.py``)."""
