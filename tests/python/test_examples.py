"""The example scripts run and print what they say."""

from __future__ import annotations

import subprocess
import sys

from conftest import ROOT, SCENARIOS


def run_example(script: str, *args: str) -> list[str]:
    """The lines ``examples/python/<script>`` prints (it must exit 0)."""
    done = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "python" / script), *args],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout.splitlines()


def test_the_gym_example_prints_the_random_and_planner_table() -> None:
    lines = run_example("gym_policies.py", str(SCENARIOS / "gap-9.6.toml"), "--seeds", "3")
    assert lines[0].split()[:5] == ["policy", "merged", "collision", "off_road", "timeout"]
    table = {line.split()[0]: line.split()[1:] for line in lines[1:]}
    assert set(table) == {"random", "planner"}
    assert table["planner"][:4] == ["3", "0", "0", "0"], lines
    assert sum(int(n) for n in table["random"][:4]) == 3


def test_the_traci_example_prints_both_merges() -> None:
    own, run = run_example("traci_loop.py", str(SCENARIOS / "gap-9.6.toml"), "--seed", "2")[-2:]
    assert own.split()[2:4] == run.split()[1:3] and own.split()[2] == "merged", (own, run)
