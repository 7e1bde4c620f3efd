"""A Gymnasium environment of the merge: ``MergeEnv`` (registered as
``densemerge/Merge-v0``). Each step is one SUMO step of the scenario's
``step_s``; the episode is densemerge's own (the same SUMO, traffic model,
contact checks and outcome as ``densemerge.run``), with the ego driven by the
agent.

Actions
    ``action="continuous"``: ``Box([-max_brake, -max_steer], [max_accel,
    max_steer])`` (float64): the acceleration (m/s²) and the front-wheel
    angle (rad) that the bicycle model reaches at its bounded steering rate.
    ``Planner(scenario).step(...).action`` is such an action.
    ``action="intention"``: ``Discrete(len(scenario.intentions) + 1)``: the
    planner's intention ``i`` driven towards the gap nearest the ego; the last
    action is the fallback (brake, back to the ego lane).

Observation (float64, ``5 + 6 * N_CARS`` values)
    ``[0:5]`` the ego: distance to the end of its lane (m), offset from the
    marking ``d`` (m, positive towards the target lane), heading relative to
    the road (rad), speed (m/s), front-wheel angle (rad). Then ``N_CARS`` = 6
    slots for the target-lane cars the ego sees, nearest first by distance
    along the road, then ordered rear to front: ``present`` (1, or 0 for an
    empty slot, all of whose values are 0), ``s - s_ego`` (m), ``d`` (m),
    speed (m/s), acceleration (m/s²), length (m).

Reward
    Every step ``-TIME_COST * step_s - COMFORT_COST * a**2 * step_s`` (``a``
    the commanded acceleration within the limits); ``+MERGE_BONUS`` when the
    ego has merged, ``-COLLISION_PENALTY`` on contact. ``terminated`` on merge
    or collision, ``truncated`` at the scenario's timeout.

``info`` holds ``time_s``, the ``ego`` (``Ego``) and the visible ``cars``
(``Car`` list) in the road frame — what ``Planner.step`` takes — and, at the
end, ``outcome`` and the episode's CSV ``row``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from ._densemerge import Scenario, _Episode

N_CARS = 6
EGO_FEATURES = 5
CAR_FEATURES = 6
TIME_COST = 0.1
COMFORT_COST = 0.01
MERGE_BONUS = 10.0
COLLISION_PENALTY = 10.0
ENV_ID = "densemerge/Merge-v0"
# Every observed value lies within ±OBS_BOUND (m, m/s, rad, …).
OBS_BOUND = 1e6


class MergeEnv(gymnasium.Env):
    """The merge of ``scenario`` (a path or a ``Scenario``) as a Gymnasium
    environment; see the module's documentation for the spaces and reward."""

    metadata = {"render_modes": []}

    def __init__(self, scenario: str | Path | Scenario, action: str = "continuous"):
        super().__init__()
        self.scenario = scenario if isinstance(scenario, Scenario) else Scenario.load(str(scenario))
        if self.scenario.policy not in ("game-tree", "gap-acceptance"):
            raise ValueError(
                f"{self.scenario.file}: policy: expected a Rust policy (game-tree or gap-acceptance) "
                f"for MergeEnv, got {self.scenario.policy!r} (SUMO drives that ego itself)"
            )
        self.road = self.scenario.road()
        limits = self.scenario.ego_limits
        if action == "continuous":
            self.action_space = spaces.Box(
                low=np.array([-limits["max_brake_mps2"], -limits["max_steer_rad"]]),
                high=np.array([limits["max_accel_mps2"], limits["max_steer_rad"]]),
                dtype=np.float64,
            )
        elif action == "intention":
            self.action_space = spaces.Discrete(len(self.scenario.intentions) + 1)
        else:
            raise ValueError(f"action: expected 'continuous' or 'intention', got {action!r}")
        self.action_kind = action
        size = EGO_FEATURES + CAR_FEATURES * N_CARS
        self.observation_space = spaces.Box(low=-OBS_BOUND, high=OBS_BOUND, shape=(size,), dtype=np.float64)
        self._episode: _Episode | None = None

    def _observation(self) -> np.ndarray:
        ep = self._episode
        assert ep is not None
        ego = ep.ego
        obs = np.zeros(self.observation_space.shape, dtype=np.float64)
        obs[:EGO_FEATURES] = [
            self.road.ego_lane_end_s_m - ego.s_m,
            ego.d_m,
            ego.heading_rad,
            ego.speed_mps,
            ego.steer_rad,
        ]
        nearest = sorted(ep.cars, key=lambda c: (abs(c.s_m - ego.s_m), c.id))[:N_CARS]
        for i, c in enumerate(sorted(nearest, key=lambda c: (c.s_m, c.id))):
            at = EGO_FEATURES + CAR_FEATURES * i
            obs[at : at + CAR_FEATURES] = [1.0, c.s_m - ego.s_m, c.d_m, c.speed_mps, c.accel_mps2, c.length_m]
        return obs

    def _info(self) -> dict[str, Any]:
        ep = self._episode
        assert ep is not None
        info: dict[str, Any] = {"time_s": ep.time_s, "ego": ep.ego, "cars": ep.cars}
        row = ep.row()
        if row is not None:
            info["outcome"] = row["outcome"]
            info["row"] = row
        return info

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Starts a new episode. With ``seed`` the episode is that seed's
        densemerge episode (the same traffic as ``densemerge.run(scenario,
        seed=seed)``); without, a seed is drawn from the environment's
        generator. ``options`` is not used."""
        super().reset(seed=seed)
        self.close()
        episode_seed = seed if seed is not None else int(self.np_random.integers(0, 2**31))
        self._episode = _Episode(self.scenario, episode_seed)
        return self._observation(), self._info()

    def step(self, action):
        if self._episode is None:
            raise RuntimeError("MergeEnv.step before reset")
        limits = self.scenario.ego_limits
        if self.action_kind == "continuous":
            a = np.asarray(action, dtype=np.float64).reshape(2)
            accel = float(np.clip(a[0], -limits["max_brake_mps2"], limits["max_accel_mps2"]))
            steer = float(np.clip(a[1], -limits["max_steer_rad"], limits["max_steer_rad"]))
        else:
            accel, steer = self._episode.intention_command(int(action))
            accel = min(max(accel, -limits["max_brake_mps2"]), limits["max_accel_mps2"])
        ended = self._episode.step(accel, steer)
        dt = self.scenario.step_s
        reward = -TIME_COST * dt - COMFORT_COST * accel * accel * dt
        terminated = truncated = False
        info = self._info()
        if ended:
            outcome = info["outcome"]
            if outcome == "merged":
                reward += MERGE_BONUS
                terminated = True
            elif outcome in ("collision", "off_road"):
                reward -= COLLISION_PENALTY
                terminated = True
            else:
                truncated = True
        return self._observation(), reward, terminated, truncated, info

    def close(self):
        if self._episode is not None:
            self._episode.close()
            self._episode = None


if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="densemerge.gym:MergeEnv")
