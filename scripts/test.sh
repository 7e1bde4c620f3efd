#!/usr/bin/env bash
# Runs the whole test suite with the real SUMO: installs the pinned SUMO into
# the git-ignored .venv if missing, then `cargo test` (unit tests, and
# integration tests that start SUMO through libsumo), then the sumo-gui test
# under a virtual display (installing Debian's xvfb first when run as root;
# without xvfb-run it fails, unless DENSEMERGE_SKIP_GUI_TEST=1 says to skip them),
# then the Python package's pytest suite (scripts/ensure-python.sh builds the
# package into .venv first; the report page's test drives Debian's chromium
# through chromedriver, installed first when run as root). Extra arguments go to cargo test. Idempotent.
#
# scripts/test.sh --fast: the edit-test loop's tier, a few minutes here: the
# unit tests, the integration tests that need no SUMO, and a small smoke set
# with the real SUMO (a rear-end SUMO reports, the lane-end wall, a timeout,
# the placement at t = 0). The full suite stays the README's test command.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/ensure-sumo.sh"
export DENSEMERGE_VENV="$root/.venv"
cd "$root"
if [ "${1:-}" = "--fast" ]; then
    echo "test.sh --fast: unit tests and the integration tests without SUMO"
    cargo test --lib --bins --test layers --test docs --test geometry_properties --test fuzz_scenarios --test scenarios
    echo "test.sh --fast: the SUMO smoke set"
    cargo test --test sumo_episode -- \
        a_scripted_rear_end_is_reported_by_sumo_and_by_the_own_check \
        holding_the_lane_to_its_end_hits_the_wall \
        at_time_zero_every_car_and_the_ego_are_where_the_scenario_puts_them \
        each_density_holds_its_gaps_in_the_merge_zone
    cargo test --test regression -- --exact seed_16_a_blocking_car_does_not_ram_an_ego_already_in_its_path
    exit 0
fi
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
if { [ ! -x /usr/bin/chromium ] || [ ! -x /usr/bin/chromedriver ]; } && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "test.sh: installing chromium and chromium-driver (a real browser for the report page's test)"
    (apt-get install -y -qq chromium chromium-driver >/dev/null 2>&1 || { apt-get update -qq >/dev/null && apt-get install -y -qq chromium chromium-driver >/dev/null; })
fi
"$root/scripts/ensure-python.sh"
echo "test.sh: the Python package's tests (pytest tests/python)"
DENSEMERGE_BIN="$root/target/debug/densemerge" "$root/.venv/bin/python" -m pytest "$root/tests/python" -q -p no:cacheprovider
