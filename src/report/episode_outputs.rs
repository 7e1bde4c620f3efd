//! One episode with the files it writes — SUMO's own (FCD, trip information,
//! collisions), the traffic model's trace, the planner's decisions, the CSV row
//! — all written to temporary files first and put in place together, or not at
//! all (`densemerge run`, and `densemerge.run` in Python).

use super::atomic::{AtomicFile, OutputSet};
use super::decisions::{write_decisions, SharedRows};
use super::row::{to_csv, BatchLabel, EpisodeRow};
use super::trace::TraceWriter;
use crate::bad_input::{bad_input, sim_error_in};
use crate::outputs;
use crate::runner::{run_scenario, threshold_traffic, RunOptions};
use crate::scenario::{PolicyKind, Scenario, TrafficModelKind};
use crate::sumo::gui::GuiOptions;
use anyhow::Context;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The files an episode writes, each optional.
#[derive(Debug, Clone, Default)]
pub struct EpisodeFiles {
    /// The CSV row (header + one row).
    pub out: Option<PathBuf>,
    /// SUMO's FCD output (format by the extension: `.xml`, `.csv`, `.parquet`).
    pub fcd: Option<PathBuf>,
    /// SUMO's trip information (unfinished trips included).
    pub tripinfo: Option<PathBuf>,
    /// SUMO's collision report.
    pub collision_output: Option<PathBuf>,
    /// The traffic model's per-step trace (CSV).
    pub trace: Option<PathBuf>,
    /// The planner's decision record (CSV; policy "game-tree" only).
    pub decisions: Option<PathBuf>,
    /// A folder of warm-up states the episode reads and adds to (`sumo::warmup_cache`).
    pub warmup_cache: Option<PathBuf>,
}

impl EpisodeFiles {
    /// The warm-up cache folder, if given, is one the episode can write to.
    fn check_warmup_cache(&self) -> anyhow::Result<()> {
        match &self.warmup_cache {
            Some(dir) => outputs::check_folder("--warmup-cache", dir),
            None => Ok(()),
        }
    }

    /// Each file with the option that names it.
    fn named(&self) -> Vec<(&'static str, &Path)> {
        [
            ("--out", &self.out),
            ("--fcd", &self.fcd),
            ("--tripinfo", &self.tripinfo),
            ("--collision-output", &self.collision_output),
            ("--trace", &self.trace),
            ("--decisions", &self.decisions),
        ]
        .into_iter()
        .filter_map(|(flag, p)| p.as_deref().map(|p| (flag, p)))
        .collect()
    }
}

/// Runs one episode of `sc` under `seed` (in sumo-gui with `gui`), writing
/// `files` (the row labelled as the batch `job` labels it, if given); returns its row and the row's CSV bytes. Bad input (an output path
/// that cannot be written, decisions asked of a policy that makes none) is
/// refused before SUMO starts.
pub fn run_episode_with_files(
    sc: &Scenario,
    seed: u64,
    files: &EpisodeFiles,
    gui: Option<GuiOptions>,
    job: Option<&BatchLabel>,
) -> anyhow::Result<(EpisodeRow, Vec<u8>)> {
    if files.decisions.is_some() && sc.policy() != PolicyKind::GameTree {
        return Err(bad_input(format!(
            "{}: --decisions: expected policy = \"game-tree\" (the policy is \"{}\", which makes no decisions to record)",
            sc.file().display(),
            sc.policy()
        )));
    }
    let named = files.named();
    for (flag, p) in &named {
        outputs::check_file(flag, p)?;
    }
    outputs::check_distinct(&named)?;
    outputs::check_not_inputs(&named, &sc.input_files())?;
    files.check_warmup_cache()?;
    let sumo_file = |path: &Option<PathBuf>, what: &str| -> anyhow::Result<Option<AtomicFile>> {
        path.as_deref()
            .map(AtomicFile::create)
            .transpose()
            .with_context(|| format!("cannot create the {what} file"))
    };
    let fcd = sumo_file(&files.fcd, "FCD")?;
    let tripinfo = sumo_file(&files.tripinfo, "tripinfo")?;
    let collisions = sumo_file(&files.collision_output, "collision output")?;
    let temp = |f: &Option<AtomicFile>| f.as_ref().map(|f| f.temp_path().to_path_buf());
    let opts = RunOptions {
        fcd_output: temp(&fcd),
        tripinfo_output: temp(&tripinfo),
        collision_output: temp(&collisions),
        observe_range_m: None,
        gui,
        warmup_cache: files.warmup_cache.clone(),
    };
    let rows = SharedRows::default();
    let thresholds = match sc.traffic().model {
        TrafficModelKind::Threshold => Some(threshold_traffic(sc, seed).source().clone()),
        TrafficModelKind::Idm | TrafficModelKind::CIdm => None,
    };
    let mut trace = files
        .trace
        .as_deref()
        .map(|p| TraceWriter::create(p, thresholds))
        .transpose()
        .context("cannot create the trace file")?;
    let report = match trace.as_mut() {
        Some(t) => run_scenario(sc, seed, &opts, Box::new(rows.clone()), t),
        None => run_scenario(sc, seed, &opts, Box::new(rows.clone()), &mut ()),
    }
    .map_err(|e| sim_error_in(sc.file(), e))?;
    // Every output is written to its temporary file first; all appear together.
    let mut set = OutputSet::new();
    if let Some(t) = trace {
        set.add(t.finish().context("cannot write the trace file")?);
    }
    if let Some(path) = &files.decisions {
        set.add(write_decisions(path, &rows.0.borrow()).context("cannot write the decisions file")?);
    }
    let mut row = EpisodeRow::new(sc, &report);
    if let Some(label) = job {
        row.label_as(label);
    }
    let bytes = to_csv(std::slice::from_ref(&row)).context("cannot format the CSV row")?;
    for f in [fcd, tripinfo, collisions].into_iter().flatten() {
        set.add(f);
    }
    if let Some(path) = &files.out {
        let mut f = AtomicFile::create(path).with_context(|| format!("cannot create {}", path.display()))?;
        f.write_all(&bytes)
            .with_context(|| format!("cannot write {}", path.display()))?;
        set.add(f);
    }
    set.commit()?;
    Ok((row, bytes))
}
