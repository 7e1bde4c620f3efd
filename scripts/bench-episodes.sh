#!/usr/bin/env bash
# Episode speed with the real SUMO: for each bundled density scenario, the
# median SUMO step, observation and control time over 20 seeded episodes
# (the CSV's wall_* columns), then the wall time of the 900-episode depth
# ablation with --jobs 2. Prints a Markdown table (docs/results/speed.md's).
#   scripts/bench-episodes.sh [path/to/densemerge]   (default: a release build)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/ensure-sumo.sh" >&2
bin="${1:-}"
if [[ -z "$bin" ]]; then
    cargo build --release --quiet --manifest-path "$root/Cargo.toml"
    bin="$root/target/release/densemerge"
fi
export DENSEMERGE_VENV="$root/.venv"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
median() { sort -g | awk '{v[NR]=$1} END {print (NR%2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2)}'; }
column_of() { head -1 "$1" | tr ',' '\n' | grep -n "^$2\$" | cut -d: -f1; }
echo "| scenario | episodes | SUMO step (median of medians) | observe | control | episode wall (median) |"
echo "|---|---|---|---|---|---|"
for sc in gap-2.4 gap-4.8 gap-9.6 stop-and-go routes onramp; do
    rows="$tmp/$sc.csv"
    if ! "$bin" check "$root/scenarios/$sc.toml" >/dev/null 2>&1; then
        echo "| $sc | — (this build does not take it) | | | | |"
        continue
    fi
    for seed in $(seq 1 20); do
        "$bin" run "$root/scenarios/$sc.toml" --seed "$seed" --out "$tmp/one.csv" 2>/dev/null
        if [[ ! -s "$rows" ]]; then head -1 "$tmp/one.csv" > "$rows"; fi
        tail -n +2 "$tmp/one.csv" >> "$rows"
        rm -f "$tmp/one.csv"
    done
    col() { tail -n +2 "$rows" | cut -d, -f"$(column_of "$rows" "$1")" | median; }
    echo "| $sc | 20 | $(col wall_sumo_step_us) µs | $(col wall_observe_us) µs | $(col wall_control_us) µs | $(col wall_episode_s) s |"
done
start=$(date +%s.%N)
"$bin" batch "$root/scenarios/ablation.toml" --jobs 2 --out "$tmp/ablation.csv" >/dev/null 2>&1
end=$(date +%s.%N)
echo
echo "ablation (900 episodes, --jobs 2): $(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.1f", b - a}') s"
