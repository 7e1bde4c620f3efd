#!/usr/bin/env bash
# Fuzzes the scenario loader for a bounded time: the proptest harness of
# tests/fuzz_scenarios.rs with CASES cases (default 20000; about a minute
# here). Not part of CI (the test suite runs 256 cases). Prints proptest's
# minimal failing input if any edit makes the loader panic.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cases="${1:-20000}"
cd "$root"
echo "fuzz.sh: $cases edited scenarios through parse + validate"
PROPTEST_CASES="$cases" timeout 900 cargo test --release --test fuzz_scenarios -- --nocapture
