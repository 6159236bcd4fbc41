# SPDX-License-Identifier: Apache-2.0
"""Shared by the report CLI tests: a program that runs a report's ``main`` with the command
line it is given and prints which heavy modules it loaded (``--help`` and bad arguments must
load none of them)."""


def probe(module: str) -> str:
    """Python source for ``python -c`` running ``tipover_monitor.report.<module>.main``."""
    return (f'import sys; from tipover_monitor.report import {module}\n'
            'try:\n'
            f'    {module}.main(sys.argv[1:])\n'
            'except SystemExit as e:\n    code = e.code\n'
            'heavy = [m for m in ("numba", "matplotlib", "scipy") if m in sys.modules]\n'
            'print("LOADED", heavy)\nsys.exit(code)\n')
