#!/usr/bin/env bash
# Mutation testing of the core modules with cargo-mutants (pinned, installed by
# this script into ~/.cargo/bin if missing): frame conversions, geometry and
# contact, the planner's game, tree, intentions, belief, rollout and limits,
# the threshold model and the safety guard, the episode loop, its judge and
# safety filters, the batch journal. Each mutant is built and judged by the
# library's unit tests only (`--lib` for the build and the test run, about 10 s
# a mutant here). Not part of CI. Results in mutants.out/ (outcomes.json,
# caught.txt, missed.txt). Extra arguments go to cargo mutants (e.g. -j 2,
# --file PATH, --iterate to test only what the last run did not catch).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
version="27.1.0"
if ! cargo mutants --version 2>/dev/null | grep -q "$version"; then
    echo "mutants.sh: installing cargo-mutants $version"
    cargo install --locked --quiet cargo-mutants --version "$version"
fi
cd "$root"
# The copies cargo-mutants builds in leave the git-ignored venv behind; the
# build script finds the pinned SUMO here instead.
export DENSEMERGE_VENV="${DENSEMERGE_VENV:-$root/.venv}"
echo "mutants.sh: cargo mutants over the core modules (unit tests only)"
cargo mutants --no-shuffle --timeout 30 --gitignore true --cargo-arg=--lib \
    --file src/sumo/frame.rs \
    --file src/geom/contact.rs \
    --file src/geom/obb.rs \
    --file src/planner/game.rs \
    --file src/planner/tree.rs \
    --file src/planner/intentions.rs \
    --file src/planner/belief.rs \
    --file src/planner/rollout.rs \
    --file src/planner/limits.rs \
    --file src/traffic/threshold.rs \
    --file src/traffic/guard.rs \
    --file src/episode/mod.rs \
    --file src/episode/judge.rs \
    --file src/episode/safety.rs \
    --file src/batch/journal.rs \
    "$@"
