#!/usr/bin/env bash
# Mutation testing of the core modules with cargo-mutants (pinned, installed by
# this script into ~/.cargo/bin if missing): frame conversions, geometry and
# contact, the planner's game and tree, the threshold model, the episode judge,
# the batch journal. Each mutant is judged by the library's unit tests only
# (`cargo test --lib`, a second or two), so the whole run stays within minutes
# a core. Not part of CI. Results in mutants.out/ (outcomes.json, caught.txt,
# missed.txt). Extra arguments go to cargo mutants (e.g. -j 2, --file PATH).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
version="27.1.0"
if ! cargo mutants --version 2>/dev/null | grep -q "$version"; then
    echo "mutants.sh: installing cargo-mutants $version"
    cargo install --locked --quiet cargo-mutants --version "$version"
fi
cd "$root"
echo "mutants.sh: cargo mutants over the core modules (unit tests only)"
cargo mutants --no-shuffle --timeout 60 \
    --file src/sumo/frame.rs \
    --file src/geom/contact.rs \
    --file src/geom/obb.rs \
    --file src/planner/game.rs \
    --file src/planner/tree.rs \
    --file src/traffic/threshold.rs \
    --file src/episode/judge.rs \
    --file src/batch/journal.rs \
    "$@" -- --lib
