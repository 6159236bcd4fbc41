# SPDX-License-Identifier: Apache-2.0
"""Point numba's on-disk cache at a directory keyed on the model sources.

numba's ``cache=True`` invalidates a function's cache only when *its own* file changes, not
when a kernel it calls from another module does: an edited ``ground.py`` would silently run
stale inside a cached ``rhs``. Keying the cache directory on a hash of all model sources
rules that out. Must run before numba is imported (``model/__init__.py`` does it first);
an explicit ``NUMBA_CACHE_DIR`` in the environment wins.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path


def configure() -> None:
    if 'NUMBA_CACHE_DIR' in os.environ:
        return
    here = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for f in sorted(here.glob('*.py')):
        h.update(f.name.encode())
        h.update(f.read_bytes())
    base = Path(os.environ.get('XDG_CACHE_HOME', Path.home() / '.cache'))
    cache = base / 'tipover_monitor' / 'numba' / h.hexdigest()[:16]
    try:
        cache.mkdir(parents=True, exist_ok=True)
    except OSError:  # read-only home: numba falls back to its default (__pycache__)
        return
    os.environ['NUMBA_CACHE_DIR'] = str(cache)
