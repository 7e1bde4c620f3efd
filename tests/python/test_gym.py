"""densemerge.gym.MergeEnv: the Gymnasium API, determinism, and the planner
as a policy through the environment reproducing densemerge.run."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import densemerge
import densemerge.gym
from conftest import SCENARIOS

SCENARIO = SCENARIOS / "gap-4.8.toml"


@pytest.mark.parametrize("action", ["continuous", "intention"])
def test_check_env_passes(action: str) -> None:
    env = densemerge.gym.MergeEnv(SCENARIO, action=action)
    check_env(env, skip_render_check=True)
    env.close()


def test_the_registered_id_makes_the_env() -> None:
    env = gymnasium.make("densemerge/Merge-v0", scenario=str(SCENARIO))
    obs, info = env.reset(seed=3)
    assert obs.shape == env.observation_space.shape and info["time_s"] == 0.0
    env.close()


def play(env, seed: int, actions) -> list:
    obs, info = env.reset(seed=seed)
    seen = [obs]
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        seen.append((obs, reward, terminated, truncated))
        if terminated or truncated:
            break
    return seen


def test_the_same_seed_gives_the_same_episode() -> None:
    env = densemerge.gym.MergeEnv(SCENARIO)
    rng = np.random.default_rng(0)
    actions = [env.action_space.low + rng.random(2) * (env.action_space.high - env.action_space.low) for _ in range(60)]
    a, b = play(env, 11, actions), play(env, 11, actions)
    other = play(env, 12, actions)
    env.close()
    assert len(a) == len(b)
    for x, y in zip(a[1:], b[1:]):
        assert np.array_equal(x[0], y[0]) and x[1:] == y[1:]
    assert not np.array_equal(a[0], other[0]), "another seed, other traffic"


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_the_planner_through_the_env_reproduces_run(seed: int) -> None:
    sc = densemerge.Scenario.load(SCENARIO)
    env = densemerge.gym.MergeEnv(sc)
    planner = densemerge.Planner(sc)
    obs, info = env.reset(seed=seed)
    total = 0.0
    while True:
        command = planner.step(info["time_s"], info["ego"], info["cars"])
        obs, reward, terminated, truncated, info = env.step(np.array(command.action))
        total += reward
        if terminated or truncated:
            break
    env.close()
    row = densemerge.run(sc, seed=seed)
    assert info["outcome"] == row["outcome"] == "merged"
    assert terminated and not truncated
    keep = lambda r: {k: v for k, v in r.items() if not k.startswith("wall_")}  # noqa: E731
    assert keep(info["row"]) == keep(row)
    assert total > densemerge.gym.MERGE_BONUS - 2.0


def test_the_observation_follows_its_documented_layout() -> None:
    env = densemerge.gym.MergeEnv(SCENARIO)
    obs, info = env.reset(seed=5)
    ego, cars, road = info["ego"], info["cars"], env.road
    assert obs[0] == pytest.approx(road.ego_lane_end_s_m - ego.s_m)
    assert obs[1] == pytest.approx(ego.d_m) and obs[3] == pytest.approx(ego.speed_mps)
    slots = obs[densemerge.gym.EGO_FEATURES :].reshape(densemerge.gym.N_CARS, densemerge.gym.CAR_FEATURES)
    present = slots[slots[:, 0] == 1.0]
    assert len(present) == min(len(cars), densemerge.gym.N_CARS)
    assert list(present[:, 1]) == sorted(present[:, 1]), "rear to front"
    nearest = sorted(abs(c.s_m - ego.s_m) for c in cars)[: len(present)]
    assert sorted(abs(present[:, 1])) == pytest.approx(nearest)
    env.close()


def test_intention_actions_drive_the_intentions_and_the_fallback() -> None:
    env = densemerge.gym.MergeEnv(SCENARIO, action="intention")
    n = env.action_space.n
    assert n == len(env.scenario.intentions) + 1
    obs, info = env.reset(seed=9)
    start_d = info["ego"].d_m
    commit = env.scenario.intentions.index("commit")
    for _ in range(8):
        obs, reward, terminated, truncated, info = env.step(commit)
    assert info["ego"].d_m > start_d + 0.5, "commit steers towards the target lane"
    peak = info["ego"].d_m
    for _ in range(60):
        obs, reward, terminated, truncated, info = env.step(n - 1)
        peak = max(peak, info["ego"].d_m)
    assert not (terminated or truncated)
    assert info["ego"].d_m < peak - 0.15 and info["ego"].heading_rad < 0, "the fallback turns back home"
    with pytest.raises(ValueError, match="intention"):
        env._episode.intention_command(n)
    env.close()


def test_an_open_episode_is_named_instead_of_waited_for() -> None:
    sc = densemerge.Scenario.load(SCENARIO)
    env = densemerge.gym.MergeEnv(sc)
    env.reset(seed=1)
    with pytest.raises(densemerge.SimulationError, match="close it first"):
        densemerge.run(sc, seed=1)
    env.close()
    assert densemerge.run(sc, seed=1)["outcome"] == "merged"
