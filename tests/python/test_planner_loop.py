"""densemerge.Planner in a plain SUMO loop written without densemerge's
runner (examples/python/traci_loop.py) merges as densemerge.run does."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

import densemerge
from conftest import ROOT, SCENARIOS

sys.path.insert(0, str(ROOT / "examples" / "python"))
from traci_loop import merge_in_own_loop  # noqa: E402


def idm(name: str) -> densemerge.Scenario:
    return densemerge.Scenario.load(SCENARIOS / name, overrides={"traffic.model": "idm"})


@pytest.mark.parametrize("seed", [1, 2, 5])
def test_a_libsumo_loop_of_the_users_gives_the_same_merge_as_run(seed: int) -> None:
    sc = idm("gap-9.6.toml")
    outcome, time_s, target = merge_in_own_loop(sc, seed)
    row = densemerge.run(sc, seed=seed)
    assert outcome == "merged" == row["outcome"]
    assert time_s == pytest.approx(row["merge_time_s"], abs=1e-9)
    assert target is not None


def test_a_traci_loop_merges_too() -> None:
    sc = idm("gap-9.6.toml")
    outcome, time_s, _ = merge_in_own_loop(sc, 3, use_traci=True)
    row = densemerge.run(sc, seed=3)
    assert outcome == "merged" and time_s == pytest.approx(row["merge_time_s"], abs=1e-9)


def test_the_planner_reports_its_replans_and_decisions() -> None:
    sc = densemerge.Scenario.load(SCENARIOS / "gap-4.8.toml")
    road = sc.road()
    planner = densemerge.Planner(sc)
    ego = sc.ego_start()
    cars = [
        densemerge.Car(i, ego.s_m - 30 + 9.8 * i, road.target_lane_d_m, 5.0, 0.0, 5.0, 1.8) for i in range(7)
    ]
    first = planner.step(0.0, ego, cars)
    assert first.replanned and first.decisions, "the first step replans"
    assert {"intention", "chosen"} <= set(first.decisions[0]), first.decisions[0].keys()
    assert first.intention in sc.intentions + ["fallback"]
    assert first.target is not None and first.target[0] in range(7)
    assert first.next_ego.s_m > ego.s_m
    second = planner.step(sc.step_s, first.next_ego, cars)
    assert not second.replanned and second.decisions == []


def test_the_planner_refuses_what_it_cannot_drive(tmp_path: Path) -> None:
    sumo_driven = densemerge.Scenario.load(SCENARIOS / "gap-4.8.toml", overrides={"policy": "sumo-lc2013"})
    with pytest.raises(densemerge.ScenarioError, match="policy"):
        densemerge.Planner(sumo_driven)
    with pytest.raises(ValueError, match="Car.length_m"):
        densemerge.Car(1, 0.0, 1.0, 5.0, 0.0, -4.0, 1.8)
    with pytest.raises(ValueError, match="finite"):
        densemerge.Ego(float("nan"), 0.0)
