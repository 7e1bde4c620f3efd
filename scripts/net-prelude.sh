# Sourced by the scripts that regenerate bundled networks (envelope-nets.sh,
# onramp-net.sh, point-net.sh): sets `root`, makes sure the pinned SUMO is
# installed, builds the release binary `bin`, and makes a temporary folder
# `tmp` that is removed on exit.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/ensure-sumo.sh"
bin="$root/target/release/densemerge"
cargo build --release --quiet --manifest-path "$root/Cargo.toml"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
