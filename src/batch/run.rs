//! A batch's bookkeeping, whoever runs its episodes (`densemerge batch`'s
//! worker processes, `densemerge.batch` in Python, or Ray actors): the spec's
//! jobs (of a shard), the output checked before any work, SUMO's consent to
//! every scenario file, the rows already finished (`resume`), the journal every
//! new row is appended to, and the final CSV in job order.

use super::journal::{journal_path, read_rows, Journal};
use super::spec::{self, row_key, BatchSpec, Job, JobKey, Shard};
use crate::bad_input::bad_input;
use crate::outputs;
use crate::report::atomic::AtomicFile;
use crate::report::row::{to_csv, EpisodeRow};
use crate::runner::probe_sumo;
use anyhow::Context;
use std::collections::{BTreeMap, BTreeSet};
use std::io::Write;
use std::path::{Path, PathBuf};

/// What to run of a spec, and where its rows go.
#[derive(Debug, Clone)]
pub struct BatchOptions {
    /// The spec (TOML).
    pub spec: PathBuf,
    /// The final CSV (`None`: `out/<spec name>.csv`, or `out/<name>.shard-K-of-N.csv`).
    pub out: Option<PathBuf>,
    /// Continue from the journal (and the final CSV, if there is one).
    pub resume: bool,
    /// The part of the spec to run.
    pub shard: Shard,
    /// Where the episodes keep their warm-up states.
    pub warmup_cache: WarmupCache,
}

/// Where a batch's episodes of SUMO's own demand keep the state their warm-up
/// reaches (`sumo::warmup_cache`), so that each warm-up runs once per seed
/// and not once per policy, depth and case.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum WarmupCache {
    /// In `OUT.warmup/` beside the final CSV, removed when the batch finishes.
    #[default]
    BesideOutput,
    /// In this folder, kept (for other batches of the same seeds).
    Folder(PathBuf),
    /// No cache: every episode runs its warm-up.
    Off,
}

/// The default warm-up cache folder of the batch whose final CSV is `out`.
pub fn warmup_cache_path(out: &Path) -> PathBuf {
    let mut name = out.file_name().unwrap_or_default().to_os_string();
    name.push(".warmup");
    out.with_file_name(name)
}

/// A batch in progress.
pub struct BatchRun {
    /// The loaded spec.
    pub spec: BatchSpec,
    /// The jobs of the shard, in the spec's order.
    pub jobs: Vec<Job>,
    /// The final CSV.
    pub out: PathBuf,
    journal_file: PathBuf,
    journal: Option<Journal>,
    done: BTreeMap<usize, EpisodeRow>,
    resumed: usize,
    /// The warm-up cache folder to remove at the end (the default one).
    own_warmup_cache: Option<PathBuf>,
}

impl BatchRun {
    /// Loads the spec, checks the output, asks SUMO to take every scenario file,
    /// and reads back the finished rows when resuming. Bad input is
    /// [`crate::bad_input::BadInput`].
    pub fn open(opts: &BatchOptions) -> anyhow::Result<Self> {
        let spec = spec::load(&opts.spec).map_err(bad_input)?;
        let jobs: Vec<Job> = spec
            .jobs
            .iter()
            .filter(|j| opts.shard.takes(j.index))
            .cloned()
            .collect();
        let out = output_path(opts, &spec.name)?;
        if crate::files::is_stream(&out) {
            return Err(crate::bad_input::bad_input(format!(
                "{}: --out: expected a file (a batch keeps its journal beside it and can resume), got a stream",
                out.display()
            )));
        }
        let journal_file = journal_path(&out);
        outputs::check_file("--out", &journal_file)?;
        let mut inputs: Vec<(&str, &Path)> = vec![("the batch spec", opts.spec.as_path())];
        for sc in spec.scenarios.values() {
            inputs.extend(sc.input_files());
        }
        outputs::check_not_inputs(&[("--out", &out), ("--out", &journal_file)], &inputs)?;
        // SUMO must take every scenario file before any episode runs (one case
        // each: `[[vary]]` cases change keys, not SUMO's files).
        let mut probed = BTreeSet::new();
        for ((path, _), sc) in &spec.scenarios {
            if probed.insert(path.clone()) {
                probe_sumo(sc).map_err(|e| crate::bad_input::sim_error_in(sc.file(), e))?;
            }
        }
        let done = finished_rows(opts.resume, &jobs, &spec.scenarios, &out, &journal_file)?;
        let (jobs, own_warmup_cache) = with_warmup_cache(jobs, &opts.warmup_cache, &out)?;
        Ok(Self {
            own_warmup_cache,
            resumed: done.len(),
            spec,
            jobs,
            out,
            journal_file,
            journal: None,
            done,
        })
    }

    /// The jobs still to run, in order (opens the journal with the finished rows).
    pub fn todo(&mut self) -> anyhow::Result<Vec<Job>> {
        self.open_journal()?;
        Ok(self
            .jobs
            .iter()
            .filter(|j| !self.done.contains_key(&j.index))
            .cloned()
            .collect())
    }

    /// Opens the journal, once, with the rows finished so far.
    fn open_journal(&mut self) -> anyhow::Result<()> {
        if self.journal.is_none() {
            let rows: Vec<EpisodeRow> = self.done.values().cloned().collect();
            self.journal = Some(
                Journal::rewrite(&self.journal_file, &rows)
                    .with_context(|| format!("cannot write {}", self.journal_file.display()))?,
            );
        }
        Ok(())
    }

    /// How many rows were already finished when the batch was opened.
    pub fn resumed(&self) -> usize {
        self.resumed
    }

    /// The job of index `index`, if the shard has it.
    pub fn job(&self, index: usize) -> Option<&Job> {
        self.jobs.iter().find(|j| j.index == index)
    }

    /// Appends `row`, the result of `job`, to the journal at once.
    pub fn record(&mut self, job: &Job, row: EpisodeRow) -> anyhow::Result<()> {
        self.open_journal()?;
        if let Some(journal) = self.journal.as_mut() {
            journal
                .append(&row)
                .with_context(|| format!("cannot append to {}", self.journal_file.display()))?;
        }
        self.done.insert(job.index, row);
        Ok(())
    }

    /// The error row of `job`, which gave none (`message`: why; e.g. its worker died).
    pub fn failed_row(&self, job: &Job, message: &str) -> EpisodeRow {
        job.failed_row(&self.spec.scenarios, message)
    }

    /// Writes the final CSV (atomically) in job order, removes the journal, and
    /// returns the rows.
    pub fn finish(mut self) -> anyhow::Result<Vec<EpisodeRow>> {
        self.todo()?;
        let rows: Vec<EpisodeRow> = std::mem::take(&mut self.done).into_values().collect();
        let mut file =
            AtomicFile::create(&self.out).with_context(|| format!("cannot create {}", self.out.display()))?;
        file.write_all(&to_csv(&rows)?)?;
        file.commit()
            .with_context(|| format!("cannot write {}", self.out.display()))?;
        if let Some(journal) = self.journal.take() {
            journal
                .remove()
                .with_context(|| format!("cannot remove {}", self.journal_file.display()))?;
        }
        if let Some(dir) = self.own_warmup_cache.take().filter(|d| d.exists()) {
            std::fs::remove_dir_all(&dir).with_context(|| format!("cannot remove {}", dir.display()))?;
        }
        Ok(rows)
    }
}

/// `jobs` with the warm-up cache folder of `choice` (absolute: workers may
/// run elsewhere), checked; and the folder to remove at the end, if the
/// batch owns it.
fn with_warmup_cache(
    mut jobs: Vec<Job>,
    choice: &WarmupCache,
    out: &Path,
) -> anyhow::Result<(Vec<Job>, Option<PathBuf>)> {
    let (dir, owned) = match choice {
        WarmupCache::Off => return Ok((jobs, None)),
        WarmupCache::BesideOutput => (warmup_cache_path(out), true),
        WarmupCache::Folder(dir) => (dir.clone(), false),
    };
    outputs::check_folder("--warmup-cache", &dir)?;
    let dir = std::path::absolute(&dir).with_context(|| format!("cannot resolve {}", dir.display()))?;
    for job in jobs.iter_mut() {
        job.warmup_cache = Some(dir.clone());
    }
    Ok((jobs, owned.then_some(dir)))
}

/// `out`, or `out/<name>.csv` (`out/<name>.shard-K-of-N.csv` for a shard),
/// whose folder must exist (the default one is made).
fn output_path(opts: &BatchOptions, name: &str) -> anyhow::Result<PathBuf> {
    let shard = opts.shard;
    let out = opts.out.clone().unwrap_or_else(|| {
        let file = if shard.n > 1 {
            format!("{name}.shard-{}-of-{}.csv", shard.k, shard.n)
        } else {
            format!("{name}.csv")
        };
        PathBuf::from("out").join(file)
    });
    if opts.out.is_none() {
        if let Some(dir) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
            outputs::check_folder("--out", dir)?;
            std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        }
    }
    outputs::check_file("--out", &out)?;
    Ok(out)
}

/// With `resume`, the rows of `jobs` already in the output or the journal, by
/// job index; without it, none (and a journal left behind is refused).
fn finished_rows(
    resume: bool,
    jobs: &[Job],
    scenarios: &std::collections::BTreeMap<(PathBuf, String), crate::scenario::Scenario>,
    out: &Path,
    journal_file: &Path,
) -> anyhow::Result<BTreeMap<usize, EpisodeRow>> {
    let mut done = BTreeMap::new();
    if !resume {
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
                // A row is kept only if the columns that describe its job are
                // the job's: one edited by hand, or by another build, runs again.
                if let Some(&i) = order.get(&row_key(&row)) {
                    if row.describes_the_same(&jobs[i].failed_row(scenarios, "")) {
                        done.insert(i, row);
                    }
                }
            }
        }
    }
    Ok(done)
}
