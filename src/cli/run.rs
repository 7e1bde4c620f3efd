//! `densemerge run`: one headless SUMO episode of a scenario, one CSV row.

use super::{bad_input, outputs};
use anyhow::Context;
use clap::Args;
use densemerge::report::episode_outputs::{run_episode_with_files, EpisodeFiles};
use densemerge::report::row::BatchLabel;
use densemerge::scenario;
use densemerge::sumo::gui::GuiOptions;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// Run one headless SUMO episode of a scenario and write its CSV row.
///
/// The file is a scenario, or a batch spec with --job naming one of its
/// episodes (the replay commands of `densemerge report` are of this form).
///
/// SUMO simulates the network and the target-lane traffic; the ego is integrated
/// in Rust (kinematic bicycle model) and placed into SUMO every step. Prints a
/// one-line summary. Output files are written atomically: they appear complete
/// or not at all.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (TOML), or a batch spec with --job.
    scenario: PathBuf,
    /// With a batch spec as the file: the episode to run, by its name
    /// (scenario-case-policy-dDEPTH-seedSEED, as `report` prints it and
    /// `batch --fcd-dir` names its files); its row is the batch's row.
    #[arg(long, value_name = "NAME")]
    job: Option<String>,
    /// Seed (overrides the scenario's `seed`): a whole number, 0 or more.
    #[arg(long, allow_negative_numbers = true)]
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
    /// Keep SUMO's state at the end of the warm-up of SUMO's own demand in DIR
    /// (made if missing), and start from it instead of warming up again when an
    /// episode would repeat that warm-up: same network, demand, seed, SUMO and
    /// options. The row is the one without DIR (docs/reference.md#warm-up-cache).
    #[arg(long, value_name = "DIR")]
    warmup_cache: Option<PathBuf>,
    /// Watch the episode in sumo-gui (through traci, the same API as libsumo):
    /// the view tracks the ego, cars are coloured by role (ego red; rear car by
    /// mode: ignore blue, block orange, yield green, hand-back purple; target
    /// gap leader cyan, follower yellow), the planner's intention labels its
    /// target gap, the outcome is shown at the end and the window stays open.
    /// Needs a display (see docs/reference.md).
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

/// Whether `path` is a batch spec (it lists `scenarios`) rather than a scenario.
pub(super) fn is_batch_spec(path: &std::path::Path) -> bool {
    densemerge::files::read_text(path)
        .ok()
        .and_then(|text| text.parse::<toml::Table>().ok())
        .is_some_and(|t| t.contains_key("scenarios"))
}

/// The scenario, seed and batch label of `args`: the file's scenario, or the
/// spec's episode named by `--job`.
fn episode_of(args: &RunArgs) -> anyhow::Result<(scenario::Scenario, u64, Option<BatchLabel>)> {
    let file = &args.scenario;
    if !is_batch_spec(file) {
        if args.job.is_some() {
            return Err(bad_input(format!(
                "{}: --job: expected a batch spec (a file that lists `scenarios`), got a scenario",
                file.display()
            )));
        }
        let sc = scenario::load(file).map_err(bad_input)?;
        let seed = args.seed.unwrap_or(sc.seed());
        return Ok((sc, seed, None));
    }
    let spec = densemerge::batch::spec::load(file).map_err(bad_input)?;
    let example = spec.jobs.first().map(|j| j.file_stem()).unwrap_or_default();
    let Some(name) = &args.job else {
        return Err(bad_input(format!(
            "{}: a batch spec: expected --job NAME naming one of its {} episodes, e.g. --job {example}",
            file.display(),
            spec.jobs.len()
        )));
    };
    let job = spec.jobs.iter().find(|j| j.file_stem() == *name).ok_or_else(|| {
        bad_input(format!(
            "{}: --job {name}: expected the name of one of the spec's {} episodes, e.g. {example}",
            file.display(),
            spec.jobs.len()
        ))
    })?;
    let sc = spec.scenarios[&(job.scenario.clone(), job.case.clone())]
        .with_variant(job.policy, job.depth)
        .map_err(bad_input)?;
    let label = BatchLabel {
        case: job.case.clone(),
        seed_set: job.seed_set.to_string(),
        config: job.config.clone(),
    };
    Ok((sc, args.seed.unwrap_or(job.seed), Some(label)))
}

pub(super) fn run(args: RunArgs) -> anyhow::Result<ExitCode> {
    let (sc, seed, label) = episode_of(&args)?;
    let files = EpisodeFiles {
        out: args.out.clone(),
        fcd: args.fcd.clone(),
        tripinfo: args.tripinfo.clone(),
        collision_output: args.collision_output.clone(),
        trace: args.trace.clone(),
        decisions: args.decisions.clone(),
        warmup_cache: args.warmup_cache.clone(),
    };
    let (row, bytes) = run_episode_with_files(&sc, seed, &files, gui_options(&args)?, label.as_ref())?;
    eprintln!("{}", row.summary());
    if args.out.is_none() {
        std::io::stdout().write_all(&bytes)?;
    }
    Ok(ExitCode::SUCCESS)
}
