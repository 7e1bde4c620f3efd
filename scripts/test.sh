#!/usr/bin/env bash
# Runs the whole test suite with the real SUMO: installs the pinned SUMO into
# the git-ignored .venv if missing, then `cargo test` (unit tests, and
# integration tests that start SUMO through libsumo), then the sumo-gui test
# under a virtual display (installing Debian's xvfb first when run as root;
# without xvfb-run it fails, unless DENSEMERGE_SKIP_GUI_TEST=1 says to skip them),
# then the Python package's pytest suite (scripts/ensure-python.sh builds the
# package into .venv first). Extra arguments go to cargo test. Idempotent.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/ensure-sumo.sh"
export DENSEMERGE_VENV="$root/.venv"
cd "$root"
echo "test.sh: cargo test $*"
cargo test "$@"
if ! command -v xvfb-run >/dev/null 2>&1 && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "test.sh: installing xvfb (a virtual display for the sumo-gui test)"
    (apt-get install -y -qq xvfb >/dev/null 2>&1 || { apt-get update -qq >/dev/null && apt-get install -y -qq xvfb >/dev/null; })
fi
if command -v xvfb-run >/dev/null 2>&1; then
    echo "test.sh: the sumo-gui tests under xvfb-run"
    # One at a time: two sumo-gui windows on one virtual display can overlap, and
    # a screenshot of a covered window shows the other one.
    xvfb-run -a cargo test --test gui -- --ignored --test-threads=1
elif [ "${DENSEMERGE_SKIP_GUI_TEST:-}" = 1 ]; then
    echo "test.sh: NOT RUN (DENSEMERGE_SKIP_GUI_TEST=1): the sumo-gui tests"
else
    echo "test.sh: FAILED: the sumo-gui tests need xvfb-run (apt-get install xvfb), or set DENSEMERGE_SKIP_GUI_TEST=1 to skip them knowingly" >&2
    exit 1
fi
"$root/scripts/ensure-python.sh"
echo "test.sh: the Python package's tests (pytest tests/python)"
DENSEMERGE_BIN="$root/target/debug/densemerge" "$root/.venv/bin/python" -m pytest "$root/tests/python" -q -p no:cacheprovider
