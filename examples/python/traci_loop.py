"""densemerge's planner in a SUMO loop of your own.

The loop below is plain TraCI (or libsumo, the same API in-process): it
starts SUMO on the scenario's network and traffic, and every step reads the
cars, asks ``densemerge.Planner`` for the ego's command, moves the ego there
and steps SUMO. Nothing of densemerge's own episode runner is used. SUMO
drives the traffic with its own car-following model here (scenarios whose
``traffic.model`` is "idm" behave the same in densemerge.run).

    .venv/bin/python examples/python/traci_loop.py scenarios/gap-9.6.toml --seed 3
"""

from __future__ import annotations

import argparse
import tempfile

import densemerge


def merge_in_own_loop(scenario: densemerge.Scenario, seed: int, use_traci: bool = False):
    """Runs one episode in a plain SUMO loop; returns (outcome, merge time in s
    or None, the target gap (follower, leader) of the last command)."""
    if use_traci:
        import traci as sumo
    else:
        import libsumo as sumo
    road = scenario.road()
    planner = densemerge.Planner(scenario)
    with tempfile.TemporaryDirectory() as folder:
        sumo.start(scenario.sumo_command(folder, seed))
        try:
            sumo.simulationStep()  # the ego departs
            sumo.vehicle.setSpeedMode("ego", 0)
            sumo.vehicle.setLaneChangeMode("ego", 0)
            ego = scenario.ego_start()
            steps, target = 0, None
            max_steps = round(scenario.timeout_s / scenario.step_s)
            while steps < max_steps:
                _, cars = densemerge.sumo_view(sumo, "ego", road, ego=ego)
                command = planner.step(steps * scenario.step_s, ego, cars)
                target = command.target or target
                ego = command.next_ego
                x, y, angle = road.ego_to_sumo(ego)
                sumo.vehicle.moveToXY("ego", "", -1, x, y, angle, 2)
                sumo.vehicle.setSpeed("ego", ego.speed_mps)
                sumo.simulationStep()
                steps += 1
                if any("ego" in (c.collider, c.victim) for c in sumo.simulation.getCollisions()):
                    return "collision", None, target
                if road.merged(ego):
                    return "merged", round(steps * scenario.step_s, 6), target
            return "timeout", None, target
        finally:
            sumo.simulationStep()
            sumo.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario")
    parser.add_argument("--seed", type=int, default=None)
    parser.add_argument("--traci", action="store_true", help="TraCI (a SUMO process) instead of libsumo")
    args = parser.parse_args()
    scenario = densemerge.Scenario.load(args.scenario, overrides={"traffic.model": "idm"})
    seed = scenario.seed if args.seed is None else args.seed
    outcome, time_s, target = merge_in_own_loop(scenario, seed, args.traci)
    row = densemerge.run(scenario, seed=seed)
    print(f"own loop:       {outcome:8} {time_s!s:6} gap {target}")
    print(f"densemerge.run: {row['outcome']:8} {row['merge_time_s']!s:6}")


if __name__ == "__main__":
    main()
