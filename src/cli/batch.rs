//! `densemerge batch`: a sweep of scenarios × policies × depths × seeds in
//! parallel worker processes, resumable, shardable, in a deterministic order.

use super::{bad_input, outputs, sim_error_in};
use anyhow::Context;
use clap::Args;
use densemerge::batch::journal::{journal_path, read_rows, Journal};
use densemerge::batch::pool::{self, PoolOptions};
use densemerge::batch::spec::{self, row_key, Job, JobKey, Shard};
use densemerge::episode::Outcome;
use densemerge::report::atomic::AtomicFile;
use densemerge::report::row::{to_csv, EpisodeRow};
use densemerge::runner::probe_sumo;
use indicatif::{ProgressBar, ProgressStyle};
use std::collections::BTreeMap;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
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
    #[arg(long, value_name = "SEEDS", value_delimiter = ',', requires = "fcd_dir")]
    fcd_seeds: Vec<u64>,
    /// With --fcd-dir: the files' format, as SUMO writes it (xml, csv or parquet).
    #[arg(long, value_enum, default_value_t = FcdFormat::Xml, requires = "fcd_dir")]
    fcd_format: FcdFormat,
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
    let spec = spec::load(&args.spec).map_err(bad_input)?;
    let shard = args.shard.unwrap_or(Shard { k: 1, n: 1 });
    let mut jobs: Vec<_> = spec.jobs.iter().filter(|j| shard.takes(j.index)).cloned().collect();
    with_fcd_files(&args, &mut jobs)?;
    let workers = worker_count(args.jobs)?;
    let out = output_path(&args, &spec.name, shard)?;
    let journal_file = journal_path(&out);
    outputs::check_file("--out", &journal_file)?;
    // SUMO must take every scenario file before any worker starts (one case
    // each: `[[vary]]` cases change keys, not SUMO's files).
    let mut probed = std::collections::BTreeSet::new();
    for ((path, _), sc) in &spec.scenarios {
        if probed.insert(path.clone()) {
            probe_sumo(sc).map_err(sim_error_in(sc.file()))?;
        }
    }
    let mut done = finished_rows(&args, &jobs, &out, &journal_file)?;
    let resumed = done.len();
    let mut journal = Journal::rewrite(&journal_file, &done.values().cloned().collect::<Vec<_>>())
        .with_context(|| format!("cannot write {}", journal_file.display()))?;
    let todo: Vec<_> = jobs.iter().filter(|j| !done.contains_key(&j.index)).cloned().collect();
    eprintln!(
        "batch {}: {} episodes{} ({} already done, {} to run) on {} worker process(es) → {}",
        spec.name,
        jobs.len(),
        if shard.n > 1 {
            format!(" in shard {}/{}", shard.k, shard.n)
        } else {
            String::new()
        },
        resumed,
        todo.len(),
        workers.min(todo.len().max(1)),
        out.display()
    );
    let mut progress = Progress::new(&spec.name, jobs.len() as u64, resumed as u64);
    let opts = PoolOptions {
        workers,
        exe: std::env::current_exe().context("cannot find the densemerge executable")?,
        timings: args.timings,
    };
    pool::run(todo, &spec.scenarios, &opts, |job, row| {
        journal
            .append(&row)
            .with_context(|| format!("cannot append to {}", journal_file.display()))?;
        progress.finished(row.outcome == Outcome::Error);
        done.insert(job.index, row);
        Ok(())
    })?;
    progress.bar.finish_and_clear();
    let rows: Vec<EpisodeRow> = done.into_values().collect();
    write_results(&out, &rows)?;
    journal
        .remove()
        .with_context(|| format!("cannot remove {}", journal_file.display()))?;
    let count = |o: Outcome| rows.iter().filter(|r| r.outcome == o).count();
    eprintln!(
        "batch {}: {} episodes in {:.1} s ({} resumed): merged {}, timeout {}, collision {}, error {} → {}",
        spec.name,
        rows.len(),
        progress.started.elapsed().as_secs_f64(),
        resumed,
        count(Outcome::Merged),
        count(Outcome::Timeout),
        count(Outcome::Collision),
        count(Outcome::Error),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// `--jobs`, or the number of cores; at least 1, and no more worker processes
/// than the machine's memory holds.
fn worker_count(jobs: Option<usize>) -> anyhow::Result<usize> {
    let most = max_workers();
    match jobs {
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get()).min(most)),
        Some(n) if (1..=most).contains(&n) => Ok(n),
        Some(n) => Err(bad_input(format!(
            "--jobs: expected 1 to {most} worker processes ({WORKER_MIB} MiB each in this machine's memory), got {n}"
        ))),
    }
}

/// Memory one worker process (embedded Python and a SUMO) may take, MiB.
const WORKER_MIB: u64 = 256;

/// How many workers this machine's memory holds (`MemTotal` / [`WORKER_MIB`]), at least 1.
fn max_workers() -> usize {
    let total_kib = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|m| {
            m.lines()
                .find(|l| l.starts_with("MemTotal:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse::<u64>().ok())
        })
        .unwrap_or(4 << 20);
    ((total_kib / 1024 / WORKER_MIB) as usize).max(1)
}

/// `--out`, or `out/<name>.csv` (`out/<name>.shard-K-of-N.csv` for a shard),
/// whose folder must exist (the default one is made).
fn output_path(args: &BatchArgs, name: &str, shard: Shard) -> anyhow::Result<PathBuf> {
    let out = args.out.clone().unwrap_or_else(|| {
        let file = if shard.n > 1 {
            format!("{name}.shard-{}-of-{}.csv", shard.k, shard.n)
        } else {
            format!("{name}.csv")
        };
        PathBuf::from("out").join(file)
    });
    if args.out.is_none() {
        if let Some(dir) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
            outputs::check_folder("--out", dir)?;
            std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        }
    }
    outputs::check_file("--out", &out)?;
    Ok(out)
}

/// With `--resume`, the rows of `jobs` already in the output or the journal,
/// by job index; without it, none (and a journal left behind is refused).
fn finished_rows(
    args: &BatchArgs,
    jobs: &[Job],
    out: &Path,
    journal_file: &Path,
) -> anyhow::Result<BTreeMap<usize, EpisodeRow>> {
    let mut done = BTreeMap::new();
    if !args.resume {
        if journal_file.exists() {
            return Err(bad_input(format!(
                "{}: an interrupted batch left its journal here; continue it with --resume, or remove the file",
                journal_file.display()
            )));
        }
        return Ok(done);
    }
    let order: BTreeMap<JobKey, usize> = jobs.iter().map(|j| (j.key(), j.index)).collect();
    for source in [out, journal_file] {
        if source.exists() {
            let rows = read_rows(source).map_err(|e| {
                bad_input(format!(
                    "{}: --resume: expected the rows of an earlier run of this batch ({e:#})",
                    source.display()
                ))
            })?;
            for row in rows {
                if let Some(&i) = order.get(&row_key(&row)) {
                    done.insert(i, row);
                }
            }
        }
    }
    Ok(done)
}

/// The final CSV, written atomically.
fn write_results(out: &Path, rows: &[EpisodeRow]) -> anyhow::Result<()> {
    let mut file = AtomicFile::create(out).with_context(|| format!("cannot create {}", out.display()))?;
    file.write_all(&to_csv(rows)?)?;
    file.commit().with_context(|| format!("cannot write {}", out.display()))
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
