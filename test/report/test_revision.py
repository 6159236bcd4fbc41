# SPDX-License-Identifier: Apache-2.0
"""``revision.git_rev``: the commit a report or campaign ran from, 'unknown' outside git."""

from __future__ import annotations

import re
import subprocess

from tipover_monitor import revision


def test_the_commit_of_this_checkout_and_unknown_outside_one(tmp_path, monkeypatch):
    head = subprocess.run(['git', 'rev-parse', '--short', 'HEAD'], cwd=revision.REPO,
                          capture_output=True, text=True, timeout=10).stdout.strip()
    rev = revision.git_rev(('tipover_monitor',))
    assert re.fullmatch(r'[0-9a-f]{7,}( \+ uncommitted changes)?', rev) and rev.startswith(head)
    monkeypatch.setattr(revision, 'REPO', tmp_path)       # not a checkout
    assert revision.git_rev() == 'unknown'
