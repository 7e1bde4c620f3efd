"""The example scripts run and print what they say."""

from __future__ import annotations

import subprocess
import sys

from conftest import ROOT, SCENARIOS


def test_the_gym_example_prints_the_random_and_planner_table() -> None:
    done = subprocess.run(
        [sys.executable, str(ROOT / "examples/python/gym_policies.py"), str(SCENARIOS / "gap-9.6.toml"), "--seeds", "3"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0].split()[:4] == ["policy", "merged", "collision", "timeout"]
    table = {line.split()[0]: line.split()[1:] for line in lines[1:]}
    assert set(table) == {"random", "planner"}
    assert table["planner"][:3] == ["3", "0", "0"], lines
    assert sum(int(n) for n in table["random"][:3]) == 3


def test_the_traci_example_prints_both_merges() -> None:
    done = subprocess.run(
        [sys.executable, str(ROOT / "examples/python/traci_loop.py"), str(SCENARIOS / "gap-9.6.toml"), "--seed", "2"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr
    own, run = done.stdout.splitlines()[-2:]
    assert own.split()[2:4] == run.split()[1:3] and own.split()[2] == "merged", done.stdout
