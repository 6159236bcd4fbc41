# SPDX-License-Identifier: Apache-2.0
"""Independent reference models of the seed paper's rigid-body dynamics.

Everything in this package is rebuilt from the seed paper (Abo-Shanab & Sepehri, Robotica
2004: Table I, Table II, section 3 lengths) and the conventions fixed in DESIGN.md. None of it
imports ``tipover_monitor``: it exists only to cross-check the core in ``tipover_monitor.model``.

- ``params``: the paper's numbers, transcribed once.
- ``dh_numpy``: plain numpy Denavit-Hartenberg kinematics (frames, edges, CoMs, Jacobians).
- ``lagrange_sympy``: a symbolic Lagrangian (T, V -> M, Christoffel N, C, G), lambdified.
- ``pinocchio_model``: the same chain built as a Pinocchio model (crba, rnea, ...).
"""
