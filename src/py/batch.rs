//! `densemerge.batch` (a spec on local worker processes, as `densemerge
//! batch`), the worker loop those processes serve, and `_BatchRun` with
//! `_run_job`: the bookkeeping and the episode of one job, for runners of
//! other kinds (`densemerge.ray`). Every path keeps the same journal, resume
//! and final CSV, so the rows are byte-identical whoever ran them.

use super::{panic_err, to_py_err};
use crate::batch::pool::{self, PoolOptions};
use crate::batch::run::{BatchOptions, BatchRun, WarmupCache};
use crate::batch::spec::{Job, Shard};
use crate::batch::worker::{answer, serve, ScenarioCache};
use crate::report::row::EpisodeRow;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Mutex;

fn shard_of(shard: Option<(usize, usize)>) -> PyResult<Shard> {
    let (k, n) = shard.unwrap_or((1, 1));
    if n == 0 || k == 0 || k > n {
        return Err(PyValueError::new_err(format!(
            "shard: expected (K, N) with 1 <= K <= N, got ({k}, {n})"
        )));
    }
    Ok(Shard { k, n })
}

/// `warmup_cache` as Python gives it: None or True, the default folder beside
/// the output; False, none; a path, that folder (kept).
fn warmup_cache_of(value: Option<&Bound<'_, PyAny>>) -> PyResult<WarmupCache> {
    let Some(v) = value.filter(|v| !v.is_none()) else {
        return Ok(WarmupCache::BesideOutput);
    };
    if let Ok(on) = v.extract::<bool>() {
        return Ok(if on {
            WarmupCache::BesideOutput
        } else {
            WarmupCache::Off
        });
    }
    v.extract::<PathBuf>().map(WarmupCache::Folder).map_err(|_| {
        PyValueError::new_err(format!(
            "warmup_cache: expected True, False or a folder's path, got {}",
            v.repr().map(|r| r.to_string()).unwrap_or_default()
        ))
    })
}

/// Runs the batch spec `spec` on `jobs` local worker processes (default: the
/// number of cores), as `densemerge batch` does: rows journaled as they finish,
/// `resume` continues an interrupted batch, `shard=(K, N)` runs part K of N;
/// `warmup_cache` (True: beside the output, removed at the end; a folder:
/// kept there; False: none) keeps the warm-up states of SUMO's own demand.
/// Returns the final CSV's path.
#[pyfunction]
#[pyo3(signature = (spec, jobs = None, out = None, resume = false, shard = None, timings = false, warmup_cache = None))]
#[allow(clippy::too_many_arguments)]
pub fn batch(
    py: Python<'_>,
    spec: PathBuf,
    jobs: Option<usize>,
    out: Option<PathBuf>,
    resume: bool,
    shard: Option<(usize, usize)>,
    timings: bool,
    warmup_cache: Option<&Bound<'_, PyAny>>,
) -> PyResult<PathBuf> {
    super::episode::sumo_is_free("batch")?;
    let shard = shard_of(shard)?;
    let workers = pool::worker_count(jobs).map_err(|e| PyValueError::new_err(e.replacen("--jobs", "jobs", 1)))?;
    let python: String = py.import("sys")?.getattr("executable")?.extract()?;
    let opts = BatchOptions {
        spec,
        out,
        resume,
        shard,
        warmup_cache: warmup_cache_of(warmup_cache)?,
    };
    py.detach(move || -> anyhow::Result<PathBuf> {
        let mut run = BatchRun::open(&opts)?;
        let todo = run.todo()?;
        let pool_opts = PoolOptions {
            workers,
            worker: vec![
                python.into(),
                "-c".into(),
                "import sys; from densemerge import _densemerge; _densemerge._serve_worker('--timings' in sys.argv)"
                    .into(),
            ],
            timings,
        };
        let scenarios = run.spec.scenarios.clone();
        pool::run(todo, &scenarios, &pool_opts, |job, row| run.record(job, row))?;
        let out = run.out.clone();
        run.finish()?;
        Ok(out)
    })
    .map_err(to_py_err)
}

/// Serves jobs on standard input as `densemerge worker` does (the worker
/// processes of `densemerge.batch`); returns when standard input closes.
#[pyfunction(name = "_serve_worker")]
pub fn serve_worker(py: Python<'_>, timings: bool) -> PyResult<()> {
    py.detach(|| serve(timings)).map_err(to_py_err)
}

/// Scenarios loaded by `_run_job` in this process.
static SCENARIOS: Mutex<ScenarioCache> = Mutex::new(ScenarioCache::new());

/// Runs the job `job_json` (from `_BatchRun.todo`) in this process's SUMO and
/// returns its row as JSON (an error row if it failed).
#[pyfunction(name = "_run_job")]
#[pyo3(signature = (job_json, timings = false))]
pub fn run_job(py: Python<'_>, job_json: &str, timings: bool) -> PyResult<String> {
    let job: Job = serde_json::from_str(job_json).map_err(|e| PyValueError::new_err(format!("job: {e}")))?;
    let row = py.detach(|| {
        let mut cache = SCENARIOS.lock().unwrap_or_else(|p| p.into_inner());
        answer(&mut cache, &job, timings)
    });
    serde_json::to_string(&row).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// A batch's bookkeeping for a runner written in Python (`densemerge.ray`):
/// the jobs to run, the journal of finished rows, the final CSV.
#[pyclass(name = "_BatchRun", module = "densemerge", unsendable)]
pub struct PyBatchRun {
    run: Option<BatchRun>,
}

impl PyBatchRun {
    fn open_run(&mut self) -> PyResult<&mut BatchRun> {
        self.run
            .as_mut()
            .ok_or_else(|| PyRuntimeError::new_err("the batch is finished"))
    }
}

fn job_of(run: &BatchRun, job_json: &str) -> PyResult<Job> {
    let job: Job = serde_json::from_str(job_json).map_err(|e| PyValueError::new_err(format!("job: {e}")))?;
    run.job(job.index)
        .filter(|j| **j == job)
        .cloned()
        .ok_or_else(|| PyValueError::new_err(format!("job {} is not one of this batch's", job.index)))
}

#[pymethods]
impl PyBatchRun {
    /// Opens the batch of `spec` (checks, SUMO's consent to every scenario, the
    /// finished rows when `resume`).
    #[new]
    #[pyo3(signature = (spec, out = None, resume = false, shard = None, warmup_cache = None))]
    fn new(
        py: Python<'_>,
        spec: PathBuf,
        out: Option<PathBuf>,
        resume: bool,
        shard: Option<(usize, usize)>,
        warmup_cache: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        super::episode::sumo_is_free("_BatchRun")?;
        let opts = BatchOptions {
            spec,
            out,
            resume,
            shard: shard_of(shard)?,
            warmup_cache: warmup_cache_of(warmup_cache)?,
        };
        let run = py
            .detach(|| std::panic::catch_unwind(|| BatchRun::open(&opts)))
            .map_err(|_| panic_err("opening the batch"))?
            .map_err(to_py_err)?;
        Ok(Self { run: Some(run) })
    }

    /// The spec's name.
    #[getter]
    fn name(&mut self) -> PyResult<String> {
        Ok(self.open_run()?.spec.name.clone())
    }

    /// The final CSV's path.
    #[getter]
    fn out(&mut self) -> PyResult<PathBuf> {
        Ok(self.open_run()?.out.clone())
    }

    /// Episodes in the batch (of the shard).
    #[getter]
    fn total(&mut self) -> PyResult<usize> {
        Ok(self.open_run()?.jobs.len())
    }

    /// Episodes already finished when the batch was opened.
    #[getter]
    fn resumed(&mut self) -> PyResult<usize> {
        Ok(self.open_run()?.resumed())
    }

    /// The jobs still to run, as JSON, in the spec's order.
    fn todo(&mut self) -> PyResult<Vec<String>> {
        let todo = self.open_run()?.todo().map_err(to_py_err)?;
        todo.iter()
            .map(|j| serde_json::to_string(j).map_err(|e| PyRuntimeError::new_err(e.to_string())))
            .collect()
    }

    /// Journals the row `row_json` (from `_run_job`) of the job `job_json`.
    fn record(&mut self, job_json: &str, row_json: &str) -> PyResult<()> {
        let run = self.open_run()?;
        let job = job_of(run, job_json)?;
        let row: EpisodeRow = serde_json::from_str(row_json).map_err(|e| PyValueError::new_err(format!("row: {e}")))?;
        run.record(&job, row).map_err(to_py_err)
    }

    /// Journals an error row for the job `job_json`, which gave none (`message`: why).
    fn record_failure(&mut self, job_json: &str, message: &str) -> PyResult<()> {
        let run = self.open_run()?;
        let job = job_of(run, job_json)?;
        let row = run.failed_row(&job, message);
        run.record(&job, row).map_err(to_py_err)
    }

    /// Writes the final CSV in the spec's order, removes the journal, and
    /// returns the number of rows of each outcome.
    fn finish(&mut self) -> PyResult<std::collections::BTreeMap<String, usize>> {
        let run = self
            .run
            .take()
            .ok_or_else(|| PyRuntimeError::new_err("the batch is finished"))?;
        let rows = run.finish().map_err(to_py_err)?;
        let mut counts = std::collections::BTreeMap::new();
        for r in &rows {
            *counts.entry(r.outcome.to_string()).or_insert(0) += 1;
        }
        Ok(counts)
    }
}
