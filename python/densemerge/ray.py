"""Batches on Ray: ``batch(spec, out)`` runs a densemerge batch spec with one
actor per CPU, each its own process with its own libsumo. Rows are journaled
as they arrive and a killed batch resumes exactly as ``densemerge batch
--resume`` does; the final CSV is byte-identical to ``densemerge batch``'s for
the same spec. An actor that dies (killed, out of memory, a crash in SUMO)
costs only the episode it was running: that job becomes an ``error`` row
naming the failure (it is not retried; ``resume`` does not rerun it either —
remove the row from the CSV to run it again), and a new actor takes its place.

On a cluster: start Ray on every node (``ray start --head`` on one,
``ray start --address=HEAD:6379`` on the others) from the same venv (the
pinned SUMO, ``densemerge`` and ``ray`` installed at the same path on every
node, and the spec's scenario files at the same paths), then
``batch(spec, out, address="auto")`` on the head node.
"""

from __future__ import annotations

from pathlib import Path

from ._densemerge import _BatchRun, _run_job


def _runner_class(ray):
    @ray.remote(num_cpus=1, max_restarts=0)
    class EpisodeRunner:
        """One process, one libsumo: runs jobs one at a time."""

        def run(self, job_json: str) -> str:
            return _run_job(job_json)

    return EpisodeRunner


def batch(
    spec: str | Path,
    out: str | Path | None = None,
    address: str | None = None,
    num_cpus: int | None = None,
    resume: bool = False,
    shard: tuple[int, int] | None = None,
    warmup_cache: bool | str | Path | None = None,
) -> Path:
    """Runs the batch spec ``spec`` on Ray and writes the final CSV ``out``
    (default as ``densemerge batch``); returns its path. Joins the running Ray
    (or ``address``; ``ray.init`` is called when Ray is not yet initialised,
    with ``num_cpus`` for a local one). One actor per CPU Ray has.
    ``warmup_cache`` is as for ``densemerge.batch``: True (default) keeps the
    warm-up states beside ``out``, a folder keeps them there (every node must
    see it), False keeps none."""
    import ray

    cache = warmup_cache if isinstance(warmup_cache, bool) or warmup_cache is None else str(warmup_cache)
    plan = _BatchRun(str(spec), None if out is None else str(out), resume, shard, cache)
    todo = plan.todo()
    if not ray.is_initialized():
        # With num_cpus and no address, a Ray of this process's own ("local"):
        # without it, ray.init joins whatever cluster /tmp/ray names, and refuses num_cpus.
        if address is None and num_cpus is not None:
            address = "local"
        ray.init(address=address, num_cpus=num_cpus, include_dashboard=False, log_to_driver=False)
    runner = _runner_class(ray)
    cpus = int(ray.available_resources().get("CPU", 1)) or 1
    actors = [runner.remote() for _ in range(max(1, min(cpus, len(todo))))]
    pending = {}
    queue = list(reversed(todo))

    def give(actor):
        if queue:
            job = queue.pop()
            pending[actor.run.remote(job)] = (actor, job)

    for actor in actors:
        give(actor)
    while pending:
        done, _ = ray.wait(list(pending), num_returns=1)
        ref = done[0]
        actor, job = pending.pop(ref)
        try:
            plan.record(job, ray.get(ref))
        except ray.exceptions.RayActorError as e:
            plan.record_failure(job, f"ray actor died ({type(e).__name__}: {str(e).splitlines()[0]})")
            ray.kill(actor)
            actor = runner.remote()
        except ray.exceptions.RayTaskError as e:
            plan.record_failure(job, f"ray task failed ({str(e).splitlines()[0]})")
        give(actor)
    path = plan.out
    plan.finish()
    return Path(path)
