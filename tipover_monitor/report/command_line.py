# SPDX-License-Identifier: Apache-2.0
"""The command line shared by the report generators (``validation_report``,
``estimation_report``): an output directory and a quick mode for the tests."""

from __future__ import annotations

import argparse


def report_parser(prog: str, doc: str | None, page: str,
                  quick_help: str) -> argparse.ArgumentParser:
    """``prog [--out DIR] [--quick]``: writes ``page`` and ``figures/`` into DIR (docs)."""
    ap = argparse.ArgumentParser(prog=prog, description=doc,
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=f'Also: python -m tipover_monitor.report.'
                                        f'{prog.removesuffix("_report")}. '
                                        'Exit 0 when the report is written.')
    ap.add_argument('--out', default='docs', metavar='DIR',
                    help=f'output directory for {page} and figures/ (default: docs)')
    ap.add_argument('--quick', action='store_true', help=quick_help)
    return ap
