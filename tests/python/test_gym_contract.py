"""The Gymnasium contract of densemerge.gym.MergeEnv over whole episodes: a
timeout is ``truncated`` and not ``terminated``; a collision (the ego held in
its lane to the lane's end) is ``terminated`` with the collision penalty;
every observation of every step is finite and inside the observation space;
``reset(seed=s)`` twice starts the same episode, and so does an unseeded
``reset()`` after a seeded one."""

from __future__ import annotations

import numpy as np
import pytest

import densemerge
import densemerge.gym
from conftest import SCENARIOS

SCENARIO = SCENARIOS / "gap-4.8.toml"


def step_cost(env: densemerge.gym.MergeEnv, accel: float) -> float:
    dt = env.scenario.step_s
    return -densemerge.gym.TIME_COST * dt - densemerge.gym.COMFORT_COST * accel * accel * dt


def run_to_the_end(env, action, seed: int) -> tuple[list, float, bool, bool, dict]:
    obs, info = env.reset(seed=seed)
    seen = [obs]
    while True:
        obs, reward, terminated, truncated, info = env.step(action(obs))
        seen.append(obs)
        if terminated or truncated:
            return seen, reward, terminated, truncated, info


def test_a_timeout_is_truncated_not_terminated() -> None:
    # Standing still in the ego lane for the whole (short) episode: nobody merges, nothing hits.
    sc = densemerge.Scenario.load(SCENARIO, {"timeout_s": 3.0})
    env = densemerge.gym.MergeEnv(sc)
    brake = np.array([-sc.ego_limits["max_brake_mps2"], 0.0])
    try:
        seen, reward, terminated, truncated, info = run_to_the_end(env, lambda _: brake, seed=4)
    finally:
        env.close()
    assert info["outcome"] == "timeout"
    assert truncated and not terminated
    assert reward == pytest.approx(step_cost(env, -sc.ego_limits["max_brake_mps2"]))
    assert len(seen) == 31, "3 s of 0.1 s steps, then the end"


def test_a_collision_is_terminated_with_the_penalty() -> None:
    env = densemerge.gym.MergeEnv(SCENARIO)
    full = np.array([env.scenario.ego_limits["max_accel_mps2"], 0.0])
    try:
        seen, reward, terminated, truncated, info = run_to_the_end(env, lambda _: full, seed=2)
    finally:
        env.close()
    assert info["outcome"] == "collision", "straight on to the end of the ego lane"
    assert terminated and not truncated
    assert reward == pytest.approx(step_cost(env, full[0]) - densemerge.gym.COLLISION_PENALTY)


@pytest.mark.parametrize("seed", [1, 7, 13])
def test_every_observation_of_whole_episodes_is_finite_and_in_the_space(seed: int) -> None:
    env = densemerge.gym.MergeEnv(densemerge.Scenario.load(SCENARIO, {"timeout_s": 40.0}))
    env.action_space.seed(seed)
    try:
        seen, *_ = run_to_the_end(env, lambda _: env.action_space.sample(), seed=seed)
    finally:
        env.close()
    space = env.observation_space
    assert len(seen) > 10
    for k, obs in enumerate(seen):
        assert obs.dtype == space.dtype and obs.shape == space.shape
        assert np.all(np.isfinite(obs)), f"step {k}: {obs}"
        assert space.contains(obs), f"step {k}: {obs}"


def test_resets_with_one_seed_start_the_same_episode_and_unseeded_ones_follow_it() -> None:
    env = densemerge.gym.MergeEnv(SCENARIO)
    try:
        first, _ = env.reset(seed=21)
        again, _ = env.reset(seed=21)
        other, _ = env.reset(seed=22)
        # An unseeded reset draws from the generator the seeded one set: the
        # same sequence after the same seed, in this environment and in a new one.
        env.reset(seed=5)
        a = [env.reset()[0] for _ in range(2)]
    finally:
        env.close()
    assert np.array_equal(first, again), "the first observations of one seed"
    assert not np.array_equal(first, other)
    fresh = densemerge.gym.MergeEnv(SCENARIO)
    try:
        fresh.reset(seed=5)
        b = [fresh.reset()[0] for _ in range(2)]
    finally:
        fresh.close()
    for x, y in zip(a, b):
        assert np.array_equal(x, y)
    assert not np.array_equal(a[0], a[1]), "two unseeded resets, two episodes"
