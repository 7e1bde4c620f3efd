"""A random policy and the planner as a policy, side by side, through the
Gymnasium environment ``densemerge/Merge-v0`` (nothing is trained).

    .venv/bin/python examples/python/gym_policies.py scenarios/gap-4.8.toml --seeds 20
"""

from __future__ import annotations

import argparse
from collections import Counter

import gymnasium
import numpy as np

import densemerge
import densemerge.gym  # noqa: F401  (registers densemerge/Merge-v0)


def episode(env, seed: int, policy) -> tuple[str, float, float | None]:
    """One episode under ``policy(obs, info) -> action``: (outcome, return, merge time)."""
    obs, info = env.reset(seed=seed)
    total = 0.0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs, info))
        total += reward
        if terminated or truncated:
            return info["outcome"], total, info["row"]["merge_time_s"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario")
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--base-seed", type=int, default=1)
    args = parser.parse_args()
    scenario = densemerge.Scenario.load(args.scenario)
    env = gymnasium.make("densemerge/Merge-v0", scenario=scenario, disable_env_checker=True)
    env.action_space.seed(0)
    planner_of = {}

    def planner(obs, info):
        return np.array(planner_of["p"].step(info["time_s"], info["ego"], info["cars"]).action)

    def random(obs, info):
        return env.action_space.sample()

    print(f"{'policy':8} {'merged':>7} {'collision':>9} {'off_road':>8} {'timeout':>7} {'mean return':>11} {'mean merge time s':>17}")
    for name, policy in [("random", random), ("planner", planner)]:
        outcomes, returns, times = Counter(), [], []
        for seed in range(args.base_seed, args.base_seed + args.seeds):
            planner_of["p"] = densemerge.Planner(scenario)
            outcome, total, merge_time = episode(env, seed, policy)
            outcomes[outcome] += 1
            returns.append(total)
            if merge_time is not None:
                times.append(merge_time)
        mean_time = f"{np.mean(times):.1f}" if times else "-"
        print(
            f"{name:8} {outcomes['merged']:>7} {outcomes['collision']:>9} {outcomes['off_road']:>8} {outcomes['timeout']:>7} "
            f"{np.mean(returns):>11.2f} {mean_time:>17}"
        )
    env.close()


if __name__ == "__main__":
    main()
