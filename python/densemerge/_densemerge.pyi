"""Type stubs of the extension module (src/py/ in the crate)."""

from os import PathLike
from pathlib import Path
from typing import Any

StrPath = str | PathLike[str]

__version__: str
SUMO_VERSION: str

class ScenarioError(Exception):
    """Bad input: the command line's one-line message."""

class SimulationError(Exception):
    """SUMO failed while running an episode."""

class Ego:
    """The ego in the road frame."""

    s_m: float
    d_m: float
    heading_rad: float
    speed_mps: float
    steer_rad: float
    def __init__(
        self, s_m: float, d_m: float, heading_rad: float = 0.0, speed_mps: float = 0.0, steer_rad: float = 0.0
    ) -> None: ...

class Car:
    """A traffic car in the road frame."""

    id: int
    s_m: float
    d_m: float
    speed_mps: float
    accel_mps2: float
    length_m: float
    width_m: float
    def __init__(
        self,
        id: int,
        s_m: float,
        d_m: float,
        speed_mps: float,
        accel_mps2: float = 0.0,
        length_m: float = 5.0,
        width_m: float = 1.8,
    ) -> None: ...

class Command:
    """What a policy commands for one step."""

    accel_mps2: float
    steer_rad: float
    intention: str | None
    target: tuple[int, int] | None
    replanned: bool
    decisions: list[dict[str, Any]]
    next_ego: Ego
    @property
    def action(self) -> tuple[float, float]: ...

class Road:
    """The road frame of a scenario's merge, with SUMO's vehicle frame."""

    ego_lane_d_m: float
    target_lane_d_m: float
    ego_lane_end_s_m: float
    traffic_speed_mps: float
    sensing_range_m: float
    ego_length_m: float
    ego_width_m: float
    def to_road(self, x_m: float, y_m: float) -> tuple[float, float]: ...
    def to_world(self, s_m: float, d_m: float) -> tuple[float, float]: ...
    def heading_to_road(self, s_m: float, world_rad: float) -> float: ...
    def heading_to_world(self, s_m: float, relative_rad: float) -> float: ...
    def on_target_lane(self, d_m: float) -> bool: ...
    def merged(self, ego: Ego) -> bool: ...
    def ego_to_sumo(self, ego: Ego) -> tuple[float, float, float]: ...
    def sumo_to_road(self, x_m: float, y_m: float, angle_deg: float, length_m: float) -> tuple[float, float, float]: ...

class Scenario:
    """A loaded, validated scenario."""

    @staticmethod
    def load(path: StrPath, overrides: dict[str, Any] | None = None) -> Scenario: ...
    file: Path
    name: str
    seed: int
    policy: str
    depth: int
    step_s: float
    timeout_s: float
    sensing_range_m: float
    intentions: list[str]
    ego_limits: dict[str, float]
    def road(self) -> Road: ...
    def ego_start(self) -> Ego: ...
    def sumo_command(self, folder: StrPath, seed: int | None = None) -> list[str]: ...

class Planner:
    """The scenario's Rust policy in a loop of the caller's."""

    def __init__(self, scenario: Scenario) -> None: ...
    def step(self, time_s: float, ego: Ego, cars: list[Car]) -> Command: ...

class _Episode:
    def __init__(self, scenario: Scenario, seed: int) -> None: ...
    time_s: float
    ego: Ego
    cars: list[Car]
    def row(self) -> dict[str, Any] | None: ...
    def step(self, accel_mps2: float, steer_rad: float) -> bool: ...
    def intention_command(self, index: int) -> tuple[float, float]: ...
    def close(self) -> None: ...

class _BatchRun:
    def __init__(
        self,
        spec: StrPath,
        out: StrPath | None = None,
        resume: bool = False,
        shard: tuple[int, int] | None = None,
        warmup_cache: bool | StrPath | None = None,
    ) -> None: ...
    name: str
    out: Path
    total: int
    resumed: int
    def todo(self) -> list[str]: ...
    def record(self, job_json: str, row_json: str) -> None: ...
    def record_failure(self, job_json: str, message: str) -> None: ...
    def finish(self) -> dict[str, int]: ...

def run(
    scenario: Scenario,
    seed: int | None = None,
    trace: StrPath | None = None,
    decisions: StrPath | None = None,
    fcd: StrPath | None = None,
    out: StrPath | None = None,
) -> dict[str, Any]: ...
def batch(
    spec: StrPath,
    jobs: int | None = None,
    out: StrPath | None = None,
    resume: bool = False,
    shard: tuple[int, int] | None = None,
    timings: bool = False,
    warmup_cache: bool | StrPath | None = None,
) -> Path: ...
def _run_job(job_json: str, timings: bool = False) -> str: ...
def _serve_worker(timings: bool) -> None: ...
