#!/usr/bin/env bash
# Makes sure the Python package `densemerge` is built and installed in the
# git-ignored .venv, with its pinned build and test tools
# (requirements-python.txt) beside the pinned SUMO. Idempotent: the packages
# are installed once; maturin rebuilds the extension module only when the
# crate changed (cargo's incremental build). Prints what it does.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/ensure-sumo.sh"
"$root/scripts/ensure-sumo.sh" "$root/requirements-python.txt"
echo "ensure-python: building the densemerge package into $root/.venv (maturin develop --release)"
cd "$root"
VIRTUAL_ENV="$root/.venv" PATH="$root/.venv/bin:$PATH" "$root/.venv/bin/maturin" develop --release --quiet
echo "ensure-python: done"
