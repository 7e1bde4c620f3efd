#!/usr/bin/env bash
# Runs the whole test suite with the real SUMO: installs the pinned SUMO into
# the git-ignored .venv if missing, then `cargo test` (unit tests, and
# integration tests that start SUMO through libsumo). Extra arguments go to
# cargo test. Idempotent.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/ensure-sumo.sh"
export DENSEMERGE_VENV="$root/.venv"
cd "$root"
echo "test.sh: cargo test $*"
cargo test "$@"
