"""Scenario loading and densemerge.run against the command line."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import pytest

import densemerge
from conftest import SCENARIOS, cli


def strip_wall(row: dict) -> dict:
    return {k: v for k, v in row.items() if not k.startswith("wall_")}


def test_a_scenario_loads_with_its_keys(scenario_path: Path) -> None:
    sc = densemerge.Scenario.load(scenario_path)
    assert sc.name == "gap-4.8" and sc.policy == "game-tree"
    assert sc.step_s > 0 and sc.timeout_s > sc.step_s
    road = sc.road()
    assert road.ego_lane_d_m < 0 < road.target_lane_d_m
    s, d = road.to_road(*road.to_world(12.5, -1.0))
    assert abs(s - 12.5) < 1e-9 and abs(d + 1.0) < 1e-9
    assert not road.merged(sc.ego_start())
    assert road.merged(densemerge.Ego(50.0, road.target_lane_d_m))


@pytest.mark.parametrize(
    "text,key",
    [
        ('policy = "teleport"\n', "policy"),
        ("timeout_s = -1\n", "timeout_s"),
        ("[traffic]\ngap_mean_m = \"wide\"\n", "gap_mean_m"),
    ],
)
def test_bad_input_raises_scenario_error_with_the_cli_message(tmp_path: Path, text: str, key: str) -> None:
    base = (SCENARIOS / "gap-4.8.toml").read_text()
    bad = tmp_path / "bad.toml"
    bad.write_text(_replace_or_append(base, text))
    with pytest.raises(densemerge.ScenarioError) as err:
        densemerge.Scenario.load(bad)
    message = str(err.value)
    assert key in message and str(bad) in message and "\n" not in message
    refused = cli("check", str(bad))
    assert refused.returncode == 2
    assert message in refused.stderr, (message, refused.stderr)


def _replace_or_append(base: str, line: str) -> str:
    """``base`` with the top-level key of ``line`` set to its value."""
    if line.startswith("["):
        table, rest = line.split("\n", 1)
        key = rest.split("=")[0].strip()
        out, in_table = [], False
        for l in base.splitlines():
            if l.startswith("["):
                in_table = l.strip() == table
            if in_table and l.split("=")[0].strip() == key:
                continue
            out.append(l)
            if l.strip() == table:
                out.append(rest.strip())
        return "\n".join(out) + "\n"
    key = line.split("=")[0].strip()
    lines = [l for l in base.splitlines() if l.split("=")[0].strip() != key]
    first_table = next(i for i, l in enumerate(lines) if l.startswith("["))
    lines.insert(first_table, line.strip())
    return "\n".join(lines) + "\n"


def test_a_missing_file_and_a_bad_override_raise_scenario_error(tmp_path: Path) -> None:
    with pytest.raises(densemerge.ScenarioError, match="cannot read scenario"):
        densemerge.Scenario.load(tmp_path / "none.toml")
    with pytest.raises(densemerge.ScenarioError, match="gap_mean_m"):
        densemerge.Scenario.load(SCENARIOS / "gap-4.8.toml", overrides={"traffic.gap_mean_m": -3.0})
    with pytest.raises(densemerge.ScenarioError, match="expected a finite number"):
        densemerge.Scenario.load(SCENARIOS / "gap-4.8.toml", overrides={"traffic.gap_mean_m": float("nan")})
    with pytest.raises(densemerge.ScenarioError, match="'depth'"):
        densemerge.Scenario.load(SCENARIOS / "gap-4.8.toml", overrides={"depth": "deep"})


def test_run_returns_the_cli_row_as_a_dict(tmp_path: Path, scenario_path: Path) -> None:
    sc = densemerge.Scenario.load(scenario_path)
    row = densemerge.run(sc, seed=7)
    out = tmp_path / "cli.csv"
    done = cli("run", str(scenario_path), "--seed", "7", "--out", str(out))
    assert done.returncode == 0, done.stderr
    (cli_row,) = list(csv.DictReader(io.StringIO(out.read_text())))
    assert list(row) == list(cli_row), "the columns and their order are the CSV's"
    as_text = {k: "" if v is None else str(v) for k, v in strip_wall(row).items()}
    for k, v in strip_wall(cli_row).items():
        if isinstance(row[k], float):
            assert float(v) == pytest.approx(row[k], rel=1e-12, abs=1e-12), k
        else:
            assert as_text[k] == v, k
    assert row["outcome"] in ("merged", "timeout", "collision", "off_road")
    assert row["seed"] == 7


def test_run_writes_the_trace_and_decisions_it_is_asked_for(tmp_path: Path, scenario_path: Path) -> None:
    sc = densemerge.Scenario.load(scenario_path)
    trace, decisions = tmp_path / "trace.csv", tmp_path / "decisions.csv"
    row = densemerge.run(sc, seed=2, trace=trace, decisions=decisions)
    assert row["outcome"] == "merged"
    assert trace.read_text().count("\n") > 10
    header = decisions.read_text().splitlines()[0]
    assert "intention" in header and decisions.read_text().count("\n") > 4


def test_overrides_change_the_episode(scenario_path: Path) -> None:
    wide = densemerge.Scenario.load(scenario_path, overrides={"traffic.gap_mean_m": 9.6, "depth": 1})
    assert wide.depth == 1
    row = densemerge.run(wide, seed=4)
    assert row["gap_mean_m"] == 9.6 and row["depth"] == 1


def test_an_output_in_a_missing_folder_is_refused_before_sumo_starts(tmp_path: Path, scenario_path: Path) -> None:
    sc = densemerge.Scenario.load(scenario_path)
    with pytest.raises(densemerge.ScenarioError, match="--trace"):
        densemerge.run(sc, trace=tmp_path / "missing" / "trace.csv")


def test_an_output_that_is_the_scenario_is_refused_and_the_scenario_kept(tmp_path: Path, scenario_path: Path) -> None:
    copy = tmp_path / "mine.toml"
    copy.write_text(scenario_path.read_text().replace("../sumo_nets", str(scenario_path.parent.parent / "sumo_nets")))
    before = copy.read_bytes()
    sc = densemerge.Scenario.load(copy)
    with pytest.raises(densemerge.ScenarioError, match="the scenario this command reads"):
        densemerge.run(sc, seed=1, out=tmp_path / "." / "mine.toml")
    assert copy.read_bytes() == before


@pytest.mark.parametrize("method, args", [
    ("to_road", (float("nan"), 0.0)),
    ("to_world", (0.0, float("inf"))),
    ("heading_to_road", (0.0, float("nan"))),
    ("heading_to_world", (float("-inf"), 0.0)),
    ("on_target_lane", (float("nan"),)),
    ("sumo_to_road", (0.0, 0.0, float("nan"), 4.8)),
])
def test_road_conversions_refuse_numbers_that_are_not_finite(scenario_path: Path, method: str, args: tuple) -> None:
    road = densemerge.Scenario.load(scenario_path).road()
    with pytest.raises(ValueError, match=f"Road.{method}.*expected a finite number"):
        getattr(road, method)(*args)
