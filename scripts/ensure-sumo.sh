#!/usr/bin/env bash
# Makes sure the pinned SUMO (requirements-sumo.txt), or the pinned packages of
# the requirements file given as the argument, are installed in the git-ignored
# venv at .venv. Idempotent: does nothing when the pinned versions are already
# there. Prints what it does.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"
req="${1:-$root/requirements-sumo.txt}"
what="$(basename "$req")"
python="${PYTHON:-python3}"

pinned_ok() {
    [ -x "$venv/bin/python" ] || return 1
    "$venv/bin/python" - "$req" <<'PY' 2>/dev/null
import sys
from importlib.metadata import version, PackageNotFoundError
for line in open(sys.argv[1]):
    line = line.split("#")[0].strip()
    if not line:
        continue
    name, want = line.split("==")
    try:
        if version(name) != want:
            sys.exit(1)
    except PackageNotFoundError:
        sys.exit(1)
PY
}

if pinned_ok; then
    echo "ensure-sumo: pinned $what already in $venv"
    exit 0
fi
if [ ! -x "$venv/bin/python" ]; then
    echo "ensure-sumo: creating venv $venv with $($python --version 2>&1)"
    "$python" -m venv "$venv"
fi
echo "ensure-sumo: installing $(grep -v '^#' "$req" | tr '\n' ' ')into $venv (once)"
"$venv/bin/python" -m pip install --disable-pip-version-check --quiet -r "$req"
pinned_ok || { echo "ensure-sumo: pinned versions still missing after install" >&2; exit 1; }
echo "ensure-sumo: done"
