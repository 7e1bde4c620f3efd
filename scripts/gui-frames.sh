#!/usr/bin/env bash
# Makes the two sumo-gui frames of docs/reference.md of a bundled merge: runs gap-2.4 seed 3
# in sumo-gui under a virtual display with a screenshot every 20 steps, and
# copies two of them (the ego probing, and the ego crossing over) to docs/gui/.
# Needs xvfb-run (apt-get install xvfb) and the pinned SUMO (scripts/ensure-sumo.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/ensure-sumo.sh"
export DENSEMERGE_VENV="$root/.venv"
cd "$root"
cargo build --release --quiet
shots="$(mktemp -d)"
trap 'rm -rf "$shots"' EXIT
echo "gui-frames: gap-2.4 seed 3 in sumo-gui, a screenshot every 20 steps"
xvfb-run -a target/release/densemerge run scenarios/gap-2.4.toml --seed 3 --gui --gui-close \
    --gui-delay 0 --gui-screenshots "$shots" --gui-screenshot-every 20 --out "$shots/row.csv"
mkdir -p docs/gui
cp "$shots/step-00100.png" docs/gui/gap-2.4-seed3-probe.png
cp "$shots/step-00180.png" docs/gui/gap-2.4-seed3-merge.png
echo "gui-frames: docs/gui/gap-2.4-seed3-probe.png, docs/gui/gap-2.4-seed3-merge.png"
