"""densemerge: an autonomous car merging into dense traffic by game-tree
decision making (Isele), co-simulated with Eclipse SUMO through libsumo.

The same Rust library as the ``densemerge`` command, as a Python package:

- ``Scenario.load(path)`` loads and validates a scenario (bad input raises
  ``ScenarioError`` with the command line's one-line message);
- ``run(scenario, seed=...)`` runs one episode in SUMO and returns its CSV row
  as a dict; ``batch(spec, jobs=..., out=...)`` runs a batch spec as
  ``densemerge batch`` does;
- ``Planner(scenario)`` is the scenario's policy for a SUMO loop of your own:
  ``planner.step(time_s, ego, cars)`` returns a ``Command``; ``sumo_view``
  reads ``ego`` and ``cars`` from a running traci or libsumo connection;
- ``densemerge.gym.MergeEnv`` is a Gymnasium environment
  (``densemerge/Merge-v0``), ``densemerge.ray.batch`` runs a batch on Ray.

Only one SUMO simulation runs per process (libsumo is a singleton): a run
waits for the one before it, and while a ``MergeEnv`` episode is open,
``run``, ``batch`` and a second episode raise ``SimulationError``.
"""

from ._densemerge import (
    SUMO_VERSION,
    Car,
    Command,
    Ego,
    Planner,
    Road,
    Scenario,
    ScenarioError,
    SimulationError,
    __version__,
    batch,
    run,
)
from .sumo_view import sumo_view

__all__ = [
    "SUMO_VERSION",
    "Car",
    "Command",
    "Ego",
    "Planner",
    "Road",
    "Scenario",
    "ScenarioError",
    "SimulationError",
    "__version__",
    "batch",
    "run",
    "sumo_view",
]
