#!/usr/bin/env bash
# Runs densemerge with the pinned SUMO: installs SUMO into the git-ignored .venv
# if it is missing, builds the release binary, then runs it with the arguments
# given, e.g.  scripts/densemerge.sh run scenarios/gap-4.8.toml
# Idempotent: a second call only checks and runs.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/ensure-sumo.sh" >&2
echo "densemerge.sh: cargo build --release" >&2
cargo build --release --quiet --manifest-path "$root/Cargo.toml"
export DENSEMERGE_VENV="$root/.venv"
echo "densemerge.sh: densemerge $*" >&2
exec "$root/target/release/densemerge" "$@"
