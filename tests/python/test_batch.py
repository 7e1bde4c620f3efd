"""densemerge.batch and densemerge.ray.batch: byte-identical to densemerge
batch, resumable, a killed actor costs only its episode, and a Ray cluster of
two nodes (``ray start --head`` and ``ray start --address``, both on this
machine) gives the rows of ``densemerge batch``."""

from __future__ import annotations

import shutil
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

import densemerge
import densemerge.ray
from conftest import cli, mini_spec


def rows(path: Path) -> list[str]:
    return path.read_text().splitlines()[1:]


def test_batch_is_byte_identical_to_the_cli(tmp_path: Path) -> None:
    spec = mini_spec(tmp_path)
    ours = densemerge.batch(spec, jobs=2, out=tmp_path / "py.csv")
    done = cli("batch", str(spec), "--jobs", "2", "--out", str(tmp_path / "cli.csv"))
    assert done.returncode == 0, done.stderr
    assert ours == tmp_path / "py.csv"
    assert ours.read_bytes() == (tmp_path / "cli.csv").read_bytes()
    assert len(rows(ours)) == 2 * 2 * 2 * 2 and not (tmp_path / "py.csv.journal").exists()


def test_batch_resumes_from_its_journal(tmp_path: Path) -> None:
    spec = mini_spec(tmp_path)
    whole = densemerge.batch(spec, jobs=2, out=tmp_path / "whole.csv")
    # A batch killed after three rows leaves them in its journal.
    journal = tmp_path / "part.csv.journal"
    journal.write_text("\n".join(whole.read_text().splitlines()[:4]) + "\n")
    with pytest.raises(densemerge.ScenarioError, match="--resume"):
        densemerge.batch(spec, jobs=2, out=tmp_path / "part.csv")
    part = densemerge.batch(spec, jobs=2, out=tmp_path / "part.csv", resume=True)
    assert part.read_bytes() == whole.read_bytes()


def test_ray_batch_is_byte_identical_and_a_killed_actor_costs_one_episode(tmp_path: Path) -> None:
    import ray

    spec = mini_spec(tmp_path)
    reference = densemerge.batch(spec, jobs=2, out=tmp_path / "local.csv")
    # address="local": a Ray of the test's own, whatever cluster /tmp/ray names.
    ray.init(
        address="local",
        num_cpus=2,
        include_dashboard=False,
        log_to_driver=False,
        runtime_env={"env_vars": {"DENSEMERGE_FAULT": "abort@501"}},
    )
    try:
        faulty = densemerge.ray.batch(spec, out=tmp_path / "faulty.csv")
    finally:
        ray.shutdown()
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        out = densemerge.ray.batch(spec, out=tmp_path / "ray.csv")
        # Resume: a journal of the first rows, the rest run on Ray.
        journal = tmp_path / "again.csv.journal"
        journal.write_text("\n".join(out.read_text().splitlines()[:6]) + "\n")
        again = densemerge.ray.batch(spec, out=tmp_path / "again.csv", resume=True)
    finally:
        ray.shutdown()
    assert out.read_bytes() == reference.read_bytes()
    assert again.read_bytes() == reference.read_bytes()
    ref_rows, faulty_rows = rows(reference), rows(faulty)
    assert len(faulty_rows) == len(ref_rows)
    errors = [r for r in faulty_rows if ",error," in r]
    # Seed 501 runs once per scenario and depth; the other rows are untouched.
    assert len(errors) == 4 and all(",501," in r and "ray actor died" in r for r in errors), errors
    assert [r for r in faulty_rows if ",error," not in r] == [r for r in ref_rows if ",501," not in r]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_ray_batch_on_a_two_node_cluster_equals_the_cli(tmp_path: Path) -> None:
    import ray

    spec = mini_spec(tmp_path)
    done = cli("batch", str(spec), "--jobs", "2", "--out", str(tmp_path / "cli.csv"))
    assert done.returncode == 0, done.stderr
    ray_cli = str(Path(sys.executable).parent / "ray")
    port = free_port()
    address = f"127.0.0.1:{port}"
    # --block: each node's processes live as long as its `ray start`, and end with it.
    common = ["--num-cpus=1", "--disable-usage-stats", "--block"]
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    # The cluster's files in a folder of its own (short: Ray's socket paths must fit
    # in 107 bytes), so that no later ray.init finds this cluster named in /tmp/ray.
    temp = tempfile.mkdtemp(prefix="dmray", dir="/tmp")
    head = subprocess.Popen(
        [ray_cli, "start", "--head", f"--port={port}", f"--temp-dir={temp}", "--include-dashboard=false", *common],
        **quiet,
    )
    nodes = [head]
    try:
        for _ in range(120):
            try:
                ray.init(address=address, log_to_driver=False)
                break
            except (ConnectionError, RuntimeError, ValueError):
                time.sleep(0.5)
        assert ray.is_initialized(), "the head node never answered"
        nodes.append(subprocess.Popen([ray_cli, "start", f"--address={address}", *common], **quiet))
        for _ in range(120):
            if len([n for n in ray.nodes() if n["Alive"]]) == 2:
                break
            time.sleep(0.5)
        alive = [n for n in ray.nodes() if n["Alive"]]
        assert len(alive) == 2 and ray.cluster_resources().get("CPU") == 2.0, alive
        # Two actors of one CPU each: one on either node.
        out = densemerge.ray.batch(spec, out=tmp_path / "cluster.csv")
    finally:
        ray.shutdown()
        for node in reversed(nodes):
            node.terminate()
            node.wait(timeout=60)
        shutil.rmtree(temp, ignore_errors=True)
    assert out.read_bytes() == (tmp_path / "cli.csv").read_bytes()


def test_bad_batch_input_raises_scenario_error(tmp_path: Path) -> None:
    with pytest.raises(densemerge.ScenarioError, match="none.toml"):
        densemerge.batch(tmp_path / "none.toml", jobs=1, out=tmp_path / "x.csv")
    spec = mini_spec(tmp_path)
    with pytest.raises(densemerge.ScenarioError, match="--out"):
        densemerge.batch(spec, jobs=1, out=tmp_path / "missing" / "x.csv")
    with pytest.raises(ValueError, match="shard"):
        densemerge.batch(spec, jobs=1, out=tmp_path / "x.csv", shard=(3, 2))
    with pytest.raises(ValueError, match="jobs"):
        densemerge.batch(spec, jobs=0, out=tmp_path / "x.csv")
    with pytest.raises(ValueError, match="MiB each"):
        densemerge.batch(spec, jobs=10**6, out=tmp_path / "x.csv")


def routes_spec(folder: Path) -> Path:
    """Two seeds of the planner in SUMO's own demand (scenarios/routes.toml, 30 s episodes)."""
    root = Path(__file__).resolve().parents[2]
    text = (root / "scenarios" / "routes.toml").read_text()
    text = text.replace('"../sumo_nets/', f'"{root / "sumo_nets"}/').replace("timeout_s = 120.0", "timeout_s = 30.0")
    assert "timeout_s = 30.0" in text and str(root / "sumo_nets") in text
    scenario = folder / "routes.toml"
    scenario.write_text(text)
    spec = folder / "cache.toml"
    spec.write_text(
        f'name = "cache"\nscenarios = ["{scenario}"]\npolicies = ["game-tree"]\ndepths = [1]\n'
        "seed_sets = 1\nepisodes_per_set = 2\nbase_seed = 50000\n"
    )
    return spec


def routes_spec_and_cli_rows_without_cache(folder: Path) -> tuple[Path, bytes]:
    """routes_spec in `folder`, and the bytes `densemerge batch --no-warmup-cache` writes for it."""
    spec = routes_spec(folder)
    done = cli("batch", str(spec), "--jobs", "2", "--no-warmup-cache", "--out", str(folder / "cli.csv"))
    assert done.returncode == 0, done.stderr
    return spec, (folder / "cli.csv").read_bytes()


def test_batch_warmup_cache_choices_give_the_rows_of_the_cli_without_it(tmp_path: Path) -> None:
    spec, reference = routes_spec_and_cli_rows_without_cache(tmp_path)
    states = tmp_path / "states"
    kept = densemerge.batch(spec, jobs=2, out=tmp_path / "kept.csv", warmup_cache=states)
    assert kept.read_bytes() == reference
    assert len(list(states.glob("*.state.xml"))) == 2, "one warm-up per seed, kept"
    off = densemerge.batch(spec, jobs=2, out=tmp_path / "off.csv", warmup_cache=False)
    assert off.read_bytes() == reference
    beside = densemerge.batch(spec, jobs=2, out=tmp_path / "beside.csv")
    assert beside.read_bytes() == reference
    assert not (tmp_path / "beside.csv.warmup").exists(), "the batch's own cache is removed at the end"
    with pytest.raises(ValueError, match="warmup_cache"):
        densemerge.batch(spec, jobs=2, out=tmp_path / "bad.csv", warmup_cache=3)


def test_ray_batch_warmup_cache_choices_give_the_rows_of_the_cli_without_it(tmp_path: Path) -> None:
    import ray

    spec, reference = routes_spec_and_cli_rows_without_cache(tmp_path)
    states = tmp_path / "states"
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        kept = densemerge.ray.batch(spec, out=tmp_path / "kept.csv", warmup_cache=states)
        off = densemerge.ray.batch(spec, out=tmp_path / "off.csv", warmup_cache=False)
        beside = densemerge.ray.batch(spec, out=tmp_path / "beside.csv")
    finally:
        ray.shutdown()
    assert kept.read_bytes() == reference
    assert len(list(states.glob("*.state.xml"))) == 2, "one warm-up per seed, kept in the folder given"
    assert off.read_bytes() == reference and not (tmp_path / "off.csv.warmup").exists()
    assert beside.read_bytes() == reference
    assert not (tmp_path / "beside.csv.warmup").exists(), "the batch's own cache is removed at the end"
