//! The worker process (`densemerge worker`, started by `batch`): reads one job
//! per line (JSON) on stdin, runs it in SUMO, answers one line
//! `REPLY_PREFIX{json}` on stdout. A failing episode — SUMO error or panic —
//! becomes an error row; the worker goes on with the next job.
//!
//! For tests of the fault handling, `DENSEMERGE_FAULT=KIND@SEED` makes the job
//! with that seed fail: `error` (a simulator error), `panic`, or `abort` (the
//! worker dies by SIGABRT).

use super::spec::Job;
use crate::episode::Outcome;
use crate::report::atomic::AtomicFile;
use crate::report::row::EpisodeRow;
use crate::runner::{run_scenario, RunOptions};
use crate::scenario::{self, Scenario, ScenarioError};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::{BufRead, Write};
use std::path::PathBuf;

/// Marks the worker's reply lines on stdout.
pub const REPLY_PREFIX: &str = "densemerge-reply ";

/// Environment variable of the fault-injection hook.
pub const FAULT_VAR: &str = "DENSEMERGE_FAULT";

/// Environment variable naming a file to which each worker appends its process
/// id when it starts (for tests that must see how many workers ran).
pub const WORKER_LOG_VAR: &str = "DENSEMERGE_WORKER_LOG";

/// Environment variable naming a file to which each worker appends the index
/// of every job it runs (for tests that must see which episodes ran).
pub const JOB_LOG_VAR: &str = "DENSEMERGE_JOB_LOG";

/// A worker's answer to one job.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Reply {
    /// The job's index.
    pub index: usize,
    /// Its row (outcome `error` if it failed).
    pub row: EpisodeRow,
}

fn injected_fault(seed: u64) -> Option<String> {
    let spec = std::env::var(FAULT_VAR).ok()?;
    let (kind, at) = spec.split_once('@')?;
    (at.parse::<u64>().ok()? == seed).then(|| kind.to_string())
}

/// The scenario of `job`, with the job's policy and depth.
fn scenario_of(cache: &mut ScenarioCache, job: &Job) -> Result<Scenario, ScenarioError> {
    let key = (job.scenario.clone(), job.case.clone());
    if !cache.contains_key(&key) {
        let sc = scenario::load_with(&job.scenario, &job.overrides)?;
        cache.insert(key.clone(), sc);
    }
    cache[&key].with_variant(job.policy, job.depth)
}

fn run_job(sc: &Scenario, job: &Job, timings: bool) -> EpisodeRow {
    let fault = injected_fault(job.seed);
    let attempt = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        match fault.as_deref() {
            Some("panic") => panic!("injected panic for seed {}", job.seed),
            Some("abort") => std::process::abort(),
            Some("error") => return Err(format!("injected simulator error for seed {}", job.seed)),
            _ => {}
        }
        let fcd = job
            .fcd_output
            .as_deref()
            .map(AtomicFile::create)
            .transpose()
            .map_err(|e| format!("cannot create the FCD file: {e}"))?;
        let opts = RunOptions {
            fcd_output: fcd.as_ref().map(|f| f.temp_path().to_path_buf()),
            warmup_cache: job.warmup_cache.clone(),
            ..RunOptions::default()
        };
        let report = run_scenario(sc, job.seed, &opts, Box::new(()), &mut ())
            .map_err(|e| format!("{}: {}", sc.file().display(), e.chain()))?;
        if let Some(f) = fcd {
            f.commit().map_err(|e| format!("cannot write the FCD file: {e}"))?;
        }
        Ok(report)
    }));
    let mut row = match attempt {
        Ok(Ok(report)) => {
            let row = EpisodeRow::new(sc, &report);
            if timings {
                row
            } else {
                row.without_wall_times()
            }
        }
        Ok(Err(message)) => EpisodeRow::failed(sc, job.seed, &message),
        Err(panic) => {
            let message = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown panic".into());
            EpisodeRow::failed(sc, job.seed, &format!("panic: {message}"))
        }
    };
    row.seed_set = job.seed_set.to_string();
    row.case = job.case.clone();
    row.config = job.config.clone();
    row
}

/// Scenarios loaded by a worker, by file and case.
pub type ScenarioCache = BTreeMap<(PathBuf, String), Scenario>;

/// The row of `job`: its episode run in SUMO, or an error row (a scenario that
/// does not load, a simulator error, a panic). Without `timings` the `wall_*`
/// columns are blank, so rows are the same on any machine.
pub fn answer(cache: &mut ScenarioCache, job: &Job, timings: bool) -> EpisodeRow {
    match scenario_of(cache, job) {
        Ok(sc) => run_job(&sc, job, timings),
        Err(message) => {
            let mut row = EpisodeRow {
                scenario: job.scenario_name.clone(),
                case: job.case.clone(),
                seed: job.seed,
                seed_set: job.seed_set.to_string(),
                depth: job.depth,
                outcome: Outcome::Error,
                error: message.to_string(),
                config: job.config.clone(),
                ..EpisodeRow::default()
            };
            row.set_variant(job.policy);
            row
        }
    }
}

/// The worker's main loop; returns when stdin closes.
pub fn serve(timings: bool) -> anyhow::Result<()> {
    if let Some(log) = std::env::var_os(WORKER_LOG_VAR) {
        let mut f = std::fs::OpenOptions::new().create(true).append(true).open(log)?;
        writeln!(f, "{}", std::process::id())?;
    }
    // Panics are reported in the row; keep them off the parent's terminal.
    std::panic::set_hook(Box::new(|_| {}));
    let mut cache = BTreeMap::new();
    let stdin = std::io::stdin();
    let mut stdout = std::io::stdout();
    for line in stdin.lock().lines() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let job: Job = serde_json::from_str(&line)?;
        if let Some(log) = std::env::var_os(JOB_LOG_VAR) {
            let mut f = std::fs::OpenOptions::new().create(true).append(true).open(log)?;
            writeln!(f, "{}", job.index)?;
        }
        let row = answer(&mut cache, &job, timings);
        let reply = serde_json::to_string(&Reply { index: job.index, row })?;
        writeln!(stdout, "{REPLY_PREFIX}{reply}")?;
        stdout.flush()?;
    }
    Ok(())
}
