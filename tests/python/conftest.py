"""Shared fixtures of the Python package's tests (real SUMO through libsumo).

``DENSEMERGE_BIN`` names the densemerge binary the results are compared with
(scripts/test.sh sets it to cargo's build); without it, target/debug/densemerge.
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"


def binary() -> Path:
    path = Path(os.environ.get("DENSEMERGE_BIN", ROOT / "target" / "debug" / "densemerge"))
    assert path.is_file(), f"no densemerge binary at {path} (run cargo build, or set DENSEMERGE_BIN)"
    return path


def cli(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    """The densemerge command line, run to its end."""
    return subprocess.run(
        [str(binary()), *args],
        capture_output=True,
        text=True,
        env={**os.environ, **(env or {})},
        timeout=600,
    )


def mini_spec(folder: Path, episodes: int = 2, name: str = "mini") -> Path:
    """A small batch spec: two scenarios × depths 1, 2 × 2 seed sets × ``episodes``."""
    text = (
        f'name = "{name}"\n'
        f'scenarios = ["{SCENARIOS / "gap-9.6.toml"}", "{SCENARIOS / "gap-4.8.toml"}"]\n'
        'policies = ["game-tree"]\ndepths = [1, 2]\nseed_sets = 2\n'
        f"episodes_per_set = {episodes}\nbase_seed = 500\n"
    )
    path = folder / f"{name}.toml"
    path.write_text(text)
    return path


@pytest.fixture
def scenario_path() -> Path:
    return SCENARIOS / "gap-4.8.toml"
