//! `densemerge batch`: a sweep of scenarios × policies × depths × seeds in
//! parallel worker processes, resumable, shardable, in a deterministic order.

use super::{bad_input, outputs};
use anyhow::Context;
use clap::Args;
use densemerge::batch::pool::{self, PoolOptions};
use densemerge::batch::run::{BatchOptions, BatchRun, WarmupCache};
use densemerge::batch::spec::{Job, Shard};
use densemerge::episode::Outcome;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Run a batch spec: scenarios × policies × depths × seed sets × episodes.
///
/// Episodes run in parallel worker processes (libsumo is one simulation per
/// process). Every finished row is appended at once to OUT.journal; the final
/// CSV is written (atomically) in the spec's order whatever the number of jobs,
/// and the journal removed. An episode that fails — SUMO error, panic, a worker
/// that dies — becomes a row with outcome "error" and its message. A batch that
/// was killed continues with --resume without redoing or losing a finished row.
/// With --fcd-dir, SUMO's FCD output of chosen episodes is kept, one file each.
#[derive(Debug, Args)]
pub struct BatchArgs {
    /// Batch spec (TOML), e.g. scenarios/ablation.toml.
    spec: PathBuf,
    /// Worker processes (default: the number of cores).
    #[arg(long, short = 'j')]
    jobs: Option<usize>,
    /// Final CSV (default: out/<spec name>.csv, or out/<name>.shard-K-of-N.csv).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Continue an interrupted batch from OUT.journal (and OUT, if it exists).
    #[arg(long)]
    resume: bool,
    /// Run only part K of N of the spec (jobs whose index is K−1 modulo N).
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
    /// Keep the wall_* timing columns (then two runs differ in those columns).
    #[arg(long)]
    timings: bool,
    /// Write SUMO's FCD output of each episode (of --fcd-seeds, if given) into
    /// DIR, one file per episode named by scenario, case, policy, depth and seed.
    #[arg(long, value_name = "DIR")]
    fcd_dir: Option<PathBuf>,
    /// With --fcd-dir: only the episodes of these seeds (comma-separated).
    #[arg(
        long,
        value_name = "SEEDS",
        value_delimiter = ',',
        requires = "fcd_dir",
        allow_negative_numbers = true
    )]
    fcd_seeds: Vec<u64>,
    /// With --fcd-dir: the files' format, as SUMO writes it (xml, csv or parquet).
    #[arg(long, value_enum, default_value_t = FcdFormat::Xml, requires = "fcd_dir")]
    fcd_format: FcdFormat,
    /// Keep the warm-up states of SUMO's own demand in DIR, and keep DIR after
    /// the batch (for other batches of the same seeds). Without it they are kept
    /// in OUT.warmup/ and removed at the end. Each (scenario, seed) warms up once,
    /// and every policy, depth and case of it starts from the saved state; the
    /// rows are those of a batch without the cache (docs/reference.md#warm-up-cache).
    #[arg(long, value_name = "DIR", conflicts_with = "no_warmup_cache")]
    warmup_cache: Option<PathBuf>,
    /// Run every episode's warm-up, saving no state.
    #[arg(long)]
    no_warmup_cache: bool,
}

/// `--fcd-format`: the extension SUMO picks its FCD format by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum FcdFormat {
    /// SUMO's XML.
    Xml,
    /// SUMO's tabular CSV (';'-separated).
    Csv,
    /// Apache Parquet.
    Parquet,
}

impl FcdFormat {
    fn extension(self) -> &'static str {
        match self {
            FcdFormat::Xml => "xml",
            FcdFormat::Csv => "csv",
            FcdFormat::Parquet => "parquet",
        }
    }
}

/// Gives the chosen jobs their FCD file in `dir` (made if missing).
fn with_fcd_files(args: &BatchArgs, jobs: &mut [Job]) -> anyhow::Result<()> {
    let Some(dir) = &args.fcd_dir else {
        return Ok(());
    };
    outputs::check_folder("--fcd-dir", dir)?;
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let dir = std::path::absolute(dir)?;
    for j in jobs.iter_mut() {
        if args.fcd_seeds.is_empty() || args.fcd_seeds.contains(&j.seed) {
            j.fcd_output = Some(dir.join(format!("{}.fcd.{}", j.file_stem(), args.fcd_format.extension())));
        }
    }
    Ok(())
}

pub(super) fn run(args: BatchArgs) -> anyhow::Result<ExitCode> {
    let shard = args.shard.unwrap_or(Shard { k: 1, n: 1 });
    let workers = pool::worker_count(args.jobs).map_err(bad_input)?;
    let mut batch = BatchRun::open(&BatchOptions {
        spec: args.spec.clone(),
        out: args.out.clone(),
        resume: args.resume,
        shard,
        warmup_cache: match (&args.warmup_cache, args.no_warmup_cache) {
            (_, true) => WarmupCache::Off,
            (Some(dir), false) => WarmupCache::Folder(dir.clone()),
            (None, false) => WarmupCache::BesideOutput,
        },
    })?;
    with_fcd_files(&args, &mut batch.jobs)?;
    let todo = batch.todo()?;
    let resumed = batch.resumed();
    let (name, total, out) = (batch.spec.name.clone(), batch.jobs.len(), batch.out.clone());
    eprintln!(
        "batch {name}: {total} episodes{} ({resumed} already done, {} to run) on {} worker process(es) → {}",
        if shard.n > 1 {
            format!(" in shard {}/{}", shard.k, shard.n)
        } else {
            String::new()
        },
        todo.len(),
        workers.min(todo.len().max(1)),
        out.display()
    );
    let mut progress = Progress::new(&name, total as u64, resumed as u64);
    let exe = std::env::current_exe().context("cannot find the densemerge executable")?;
    let opts = PoolOptions {
        workers,
        worker: vec![exe.into_os_string(), "worker".into()],
        timings: args.timings,
    };
    let scenarios = batch.spec.scenarios.clone();
    pool::run(todo, &scenarios, &opts, |job, row| {
        progress.finished(row.outcome == Outcome::Error);
        batch.record(job, row)
    })?;
    progress.bar.finish_and_clear();
    let rows = batch.finish()?;
    let count = |o: Outcome| rows.iter().filter(|r| r.outcome == o).count();
    eprintln!(
        "batch {name}: {} episodes in {:.1} s ({resumed} resumed): merged {}, timeout {}, collision {}, off road {}, error {} → {}",
        rows.len(),
        progress.started.elapsed().as_secs_f64(),
        count(Outcome::Merged),
        count(Outcome::Timeout),
        count(Outcome::Collision),
        count(Outcome::OffRoad),
        count(Outcome::Error),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// Progress: an indicatif bar on a terminal; a plain line every tenth of the
/// batch otherwise (CI logs).
struct Progress {
    name: String,
    bar: ProgressBar,
    started: Instant,
    resumed: u64,
    errors: usize,
    plain_every: Option<u64>,
}

impl Progress {
    fn new(name: &str, episodes: u64, resumed: u64) -> Self {
        let bar = ProgressBar::new(episodes).with_position(resumed);
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} episodes  {per_sec}  ETA {eta}  {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        Self {
            name: name.to_string(),
            bar,
            started: Instant::now(),
            resumed,
            errors: 0,
            plain_every: (!std::io::stderr().is_terminal()).then(|| (episodes / 10).max(1)),
        }
    }

    /// One more episode finished (`error`: as an error row).
    fn finished(&mut self, error: bool) {
        if error {
            self.errors += 1;
            self.bar.set_message(format!("{} error(s)", self.errors));
        }
        self.bar.inc(1);
        let (pos, len) = (self.bar.position(), self.bar.length().unwrap_or(1));
        if self.plain_every.is_some_and(|every| pos % every == 0 || pos == len) {
            let ran = pos.saturating_sub(self.resumed).max(1) as f64;
            let rate = ran / self.started.elapsed().as_secs_f64().max(1e-9);
            eprintln!(
                "batch {}: {pos}/{len} episodes, {rate:.1}/s, ETA {:.0} s{}",
                self.name,
                (len - pos) as f64 / rate,
                if self.errors > 0 {
                    format!(", {} error(s)", self.errors)
                } else {
                    String::new()
                }
            );
        }
    }
}
