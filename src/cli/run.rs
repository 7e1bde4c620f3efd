//! `densemerge run`: one headless SUMO episode of a scenario, one CSV row.

use super::{bad_input, outputs, sim_error_in};
use anyhow::Context;
use clap::Args;
use densemerge::report::atomic::{AtomicFile, OutputSet};
use densemerge::report::decisions::write_decisions;
use densemerge::report::decisions::SharedRows;
use densemerge::report::row::{to_csv, EpisodeRow};
use densemerge::report::trace::TraceWriter;
use densemerge::runner::{run_scenario, threshold_traffic, RunOptions};
use densemerge::scenario::{self, PolicyKind, TrafficModelKind};
use densemerge::sumo::gui::GuiOptions;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Run one headless SUMO episode of a scenario and write its CSV row.
///
/// SUMO simulates the network and the target-lane traffic; the ego is integrated
/// in Rust (kinematic bicycle model) and placed into SUMO every step. Prints a
/// one-line summary. Output files are written atomically: they appear complete
/// or not at all.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (TOML).
    scenario: PathBuf,
    /// Seed (overrides the scenario's `seed`).
    #[arg(long)]
    seed: Option<u64>,
    /// CSV file for the episode's row (header + one row); printed to stdout if omitted.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// SUMO's FCD output (every vehicle's position and speed each step): XML
    /// for a `.xml` file, SUMO's tabular CSV for `.csv`, Parquet for `.parquet`
    /// (SUMO picks the format by the extension; sumolib, pandas and SUMO's tools read them).
    #[arg(long, value_name = "FILE")]
    fcd: Option<PathBuf>,
    /// SUMO's trip information (`--tripinfo-output`, unfinished trips
    /// included); format by the extension as for --fcd.
    #[arg(long, value_name = "FILE")]
    tripinfo: Option<PathBuf>,
    /// SUMO's own collision report (`--collision-output`); format by the extension as for --fcd.
    #[arg(long, value_name = "FILE")]
    collision_output: Option<PathBuf>,
    /// Per-step CSV of the traffic model: time, car, role (rear/other), mode,
    /// thresholds ρ and η, ego offset, position, gap, speed, acceleration.
    #[arg(long, value_name = "FILE")]
    trace: Option<PathBuf>,
    /// The planner's decision record (policy "game-tree"): one CSV row per replan
    /// and ego intention — target gap, its p and tree value, the interactive agent
    /// and its intention probabilities, admissibility, rewards, frontier, choice.
    #[arg(long, value_name = "FILE")]
    decisions: Option<PathBuf>,
    /// Watch the episode in sumo-gui (through traci, the same API as libsumo):
    /// the view tracks the ego, cars are coloured by role (ego red; rear car by
    /// mode: ignore blue, block orange, yield green, hand-back purple; target
    /// gap leader cyan, follower yellow), the planner's intention labels its
    /// target gap, the outcome is shown at the end and the window stays open.
    /// Needs a display (see the README).
    #[arg(long)]
    gui: bool,
    /// With --gui: delay per step, ms (default: the step length, real time).
    #[arg(long, value_name = "MS", requires = "gui")]
    gui_delay: Option<f64>,
    /// With --gui: close sumo-gui at the end instead of leaving it open (scripts).
    #[arg(long, requires = "gui")]
    gui_close: bool,
    /// With --gui: save a screenshot (PNG) every --gui-screenshot-every steps into DIR.
    #[arg(long, value_name = "DIR", requires = "gui")]
    gui_screenshots: Option<PathBuf>,
    /// With --gui-screenshots: steps between screenshots.
    #[arg(long, value_name = "N", default_value_t = 10, requires = "gui_screenshots")]
    gui_screenshot_every: u32,
}

/// What `--gui` and its options ask for (`None` headless); the screenshot folder
/// is checked and made before the episode.
fn gui_options(args: &RunArgs) -> anyhow::Result<Option<GuiOptions>> {
    if !args.gui {
        return Ok(None);
    }
    if let Some(ms) = args.gui_delay {
        if !(ms.is_finite() && (0.0..=60_000.0).contains(&ms)) {
            return Err(bad_input(format!("--gui-delay: expected 0 to 60000 ms, got {ms}")));
        }
    }
    if args.gui_screenshot_every == 0 {
        return Err(bad_input("--gui-screenshot-every: expected at least 1 step, got 0"));
    }
    if let Some(dir) = &args.gui_screenshots {
        outputs::check_folder("--gui-screenshots", dir)?;
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let screenshots = match &args.gui_screenshots {
        Some(dir) => Some((std::path::absolute(dir)?, args.gui_screenshot_every)),
        None => None,
    };
    Ok(Some(GuiOptions {
        delay_ms: args.gui_delay,
        close_at_end: args.gui_close,
        screenshots,
        ..GuiOptions::default()
    }))
}

pub(super) fn run(args: RunArgs) -> anyhow::Result<ExitCode> {
    let sc = scenario::load(&args.scenario).map_err(bad_input)?;
    let seed = args.seed.unwrap_or(sc.seed());
    if args.decisions.is_some() && sc.policy() != PolicyKind::GameTree {
        return Err(bad_input(format!(
            "{}: --decisions: expected policy = \"game-tree\" (the policy is \"{}\", which makes no decisions to record)",
            sc.file().display(),
            sc.policy()
        )));
    }
    let outputs: Vec<(&str, &Path)> = [
        ("--out", &args.out),
        ("--fcd", &args.fcd),
        ("--tripinfo", &args.tripinfo),
        ("--collision-output", &args.collision_output),
        ("--trace", &args.trace),
        ("--decisions", &args.decisions),
    ]
    .into_iter()
    .filter_map(|(flag, p)| p.as_deref().map(|p| (flag, p)))
    .collect();
    for (flag, p) in &outputs {
        outputs::check_file(flag, p)?;
    }
    outputs::check_distinct(&outputs)?;
    let sumo_file = |path: &Option<PathBuf>, what: &str| -> anyhow::Result<Option<AtomicFile>> {
        path.as_deref()
            .map(AtomicFile::create)
            .transpose()
            .with_context(|| format!("cannot create the {what} file"))
    };
    let fcd = sumo_file(&args.fcd, "FCD")?;
    let tripinfo = sumo_file(&args.tripinfo, "tripinfo")?;
    let collisions = sumo_file(&args.collision_output, "collision output")?;
    let temp = |f: &Option<AtomicFile>| f.as_ref().map(|f| f.temp_path().to_path_buf());
    let opts = RunOptions {
        fcd_output: temp(&fcd),
        tripinfo_output: temp(&tripinfo),
        collision_output: temp(&collisions),
        observe_range_m: None,
        gui: gui_options(&args)?,
    };
    let rows = SharedRows::default();
    let thresholds = match sc.traffic().model {
        TrafficModelKind::Threshold => Some(threshold_traffic(&sc, seed).source().clone()),
        TrafficModelKind::Idm | TrafficModelKind::CIdm => None,
    };
    let mut trace = args
        .trace
        .as_deref()
        .map(|p| TraceWriter::create(p, thresholds))
        .transpose()
        .context("cannot create the trace file")?;
    let report = match trace.as_mut() {
        Some(t) => run_scenario(&sc, seed, &opts, Box::new(rows.clone()), t),
        None => run_scenario(&sc, seed, &opts, Box::new(rows.clone()), &mut ()),
    }
    .map_err(sim_error_in(sc.file()))?;
    // Every output is written to its temporary file first; all appear together.
    let mut files = OutputSet::new();
    if let Some(t) = trace {
        files.add(t.finish().context("cannot write the trace file")?);
    }
    if let Some(path) = &args.decisions {
        files.add(write_decisions(path, &rows.0.borrow()).context("cannot write the decisions file")?);
    }
    let row = EpisodeRow::new(&sc, &report);
    let bytes = to_csv(std::slice::from_ref(&row)).context("cannot format the CSV row")?;
    for f in [fcd, tripinfo, collisions].into_iter().flatten() {
        files.add(f);
    }
    if let Some(path) = &args.out {
        let mut f = AtomicFile::create(path).with_context(|| format!("cannot create {}", path.display()))?;
        f.write_all(&bytes)
            .with_context(|| format!("cannot write {}", path.display()))?;
        files.add(f);
    }
    files.commit()?;
    eprintln!("{}", row.summary());
    if args.out.is_none() {
        std::io::stdout().write_all(&bytes)?;
    }
    Ok(ExitCode::SUCCESS)
}
