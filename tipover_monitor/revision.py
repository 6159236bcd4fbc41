# SPDX-License-Identifier: Apache-2.0
"""The commit of the checkout a run came from, for the records of reports and campaigns."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
import subprocess

REPO = Path(__file__).resolve().parents[1]


def git_rev(paths: Sequence[str] = ()) -> str:
    """Short commit of the checkout, with ' + uncommitted changes' if tracked files differ
    from it (only those under ``paths``, relative to the repository, when given: a campaign's
    code is the package and its config, not the docs being written beside it); 'unknown'
    outside a git checkout (an installed package)."""
    try:
        rev = subprocess.run(['git', 'rev-parse', '--short', 'HEAD'], cwd=REPO,
                             capture_output=True, text=True, timeout=10).stdout.strip()
        dirty = subprocess.run(['git', 'status', '--porcelain', '--untracked-files=no', '--',
                                *paths], cwd=REPO, capture_output=True, text=True,
                               timeout=10).stdout
        return f'{rev}{" + uncommitted changes" if dirty.strip() else ""}' if rev else 'unknown'
    except (OSError, subprocess.SubprocessError):
        return 'unknown'


__all__ = ['git_rev']
