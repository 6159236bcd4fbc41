#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Regenerate requirements/constraints.txt (the full resolved set) from the three top-level
# requirement files. Needs a bootstrapped venv (for uv). Re-run scripts/bootstrap.sh after.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
UV="$ROOT/.venv/bin/uv"
[[ -x "$UV" ]] || { echo 'run scripts/bootstrap.sh first (needs .venv/bin/uv)' >&2; exit 1; }
cd "$ROOT"
tmp="$(mktemp)"
trap 'rm -f "$tmp"' EXIT
"$UV" pip compile --python-version 3.11 --python-platform x86_64-manylinux_2_28 \
  --no-header --annotation-style line \
  requirements/runtime.txt requirements/build.txt requirements/dev.txt -o "$tmp"
{
  echo '# SPDX-License-Identifier: Apache-2.0'
  echo '# Full resolved set of runtime.txt + build.txt + dev.txt (uv pip compile, CPython 3.11,'
  echo '# manylinux x86_64). Used as constraints: pins every transitive dependency.'
  echo '# Regenerate: scripts/lock-requirements.sh'
  grep -v '^#' "$tmp"
} >requirements/constraints.txt
echo 'wrote requirements/constraints.txt'
