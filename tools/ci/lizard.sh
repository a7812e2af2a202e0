#!/usr/bin/env bash
# Complexity report and gate: installs lizard (pinned) in build/venv-lint, idempotently, then
# runs tools/ci/lizard_check.py. Exit 1 when a gated function is over the limits.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
venv="$root/build/venv-lint"
if [ ! -x "$venv/bin/lizard" ]; then
  python3 -m venv "$venv"
  "$venv/bin/python" -m pip install --disable-pip-version-check -q -r "$root/tools/ci/requirements-lint.txt"
fi
exec "$venv/bin/python" "$root/tools/ci/lizard_check.py" --lizard "$venv/bin/lizard"
