//! `densemerge plot-episode`: run one episode and draw its time-space diagram.

use super::{bad_input, outputs, sim_error_in};
use anyhow::Context;
use clap::Args;
use densemerge::episode::{DecisionRecord, StepObserver};
use densemerge::report::atomic::OutputSet;
use densemerge::report::plots::{self, SpaceTime, SpaceTimePoint};
use densemerge::runner::{run_scenario, RunOptions};
use densemerge::scenario;
use densemerge::world::CarId;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Run one episode and draw its time-space diagram.
///
/// A time-space diagram (s over t) of the target-lane cars the ego sees and of the ego, the rear car coloured by its mode (ignore,
/// block, yield, hand-back), the merge or the collision marked. Writes STEM.svg
/// and STEM.png.
#[derive(Debug, Args)]
pub struct PlotEpisodeArgs {
    /// Scenario file (TOML).
    scenario: PathBuf,
    /// Seed (overrides the scenario's `seed`): a whole number, 0 or more.
    #[arg(long, allow_negative_numbers = true)]
    seed: Option<u64>,
    /// Output path without extension; `.svg` and `.png` are added (a given
    /// `.svg` or `.png` is dropped first). Default: out/<scenario>-seed<N>-spacetime.
    #[arg(long, value_name = "STEM")]
    out: Option<PathBuf>,
}

#[derive(Default)]
struct Collector {
    cars: BTreeMap<CarId, Vec<SpaceTimePoint>>,
    data: SpaceTime,
    last_ego: Option<SpaceTimePoint>,
}

impl StepObserver for Collector {
    fn on_decision(&mut self, r: &DecisionRecord) {
        for c in r.visible {
            self.cars.entry(c.id).or_default().push(SpaceTimePoint {
                time_s: r.time_s,
                s_m: c.s_m,
            });
            let at = SpaceTimePoint {
                time_s: r.time_s,
                s_m: c.s_m,
            };
            if let Some(d) = r.traffic.rear.filter(|d| d.car == c.id) {
                self.data.rear.push((at, d.mode.into()));
            } else if r.traffic.handing_back.contains(&c.id) {
                self.data.rear.push((at, "handback"));
            }
        }
        let ego = SpaceTimePoint {
            time_s: r.time_s,
            s_m: r.ego.s_m,
        };
        self.data.ego.push((ego, r.ego.d_m > -0.95));
        self.last_ego = Some(ego);
    }
}

/// `stem` with `.ext` added to its whole name (a dot inside, as in `gap-4.8`,
/// is kept), after dropping an `.svg` or `.png` the user gave.
fn with_suffix(stem: &Path, ext: &str) -> PathBuf {
    let given = stem.extension().and_then(|e| e.to_str());
    let base = if matches!(given, Some("svg" | "png")) {
        stem.with_extension("")
    } else {
        stem.to_path_buf()
    };
    let mut name = base.into_os_string();
    name.push(format!(".{ext}"));
    PathBuf::from(name)
}

pub(super) fn run(args: PlotEpisodeArgs) -> anyhow::Result<ExitCode> {
    let sc = scenario::load(&args.scenario).map_err(bad_input)?;
    let seed = args.seed.unwrap_or(sc.seed());
    let stem = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{}-seed{seed}-spacetime", sc.name())));
    if args.out.is_none() {
        if let Some(dir) = stem.parent().filter(|p| !p.as_os_str().is_empty()) {
            outputs::check_folder("--out", dir)?;
            std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        }
    }
    let (svg, png) = (with_suffix(&stem, "svg"), with_suffix(&stem, "png"));
    outputs::check_file("--out", &svg)?;
    outputs::check_file("--out", &png)?;
    outputs::check_not_inputs(&[("--out", &svg), ("--out", &png)], &sc.input_files())?;
    let mut col = Collector::default();
    let report =
        run_scenario(&sc, seed, &RunOptions::default(), Box::new(()), &mut col).map_err(sim_error_in(sc.file()))?;
    let r = &report.result;
    let mut data = std::mem::take(&mut col.data);
    data.cars = col.cars.into_values().collect();
    data.title = format!(
        "{} seed {seed} [{} d{}]: {}",
        sc.name(),
        sc.policy(),
        sc.depth(),
        match r.merge_time_s {
            Some(t) => format!("{} at {t:.1} s", r.outcome),
            None => r.outcome.to_string(),
        }
    );
    data.end = col.last_ego.map(|p| (p, r.outcome.to_string()));
    let mut files = OutputSet::new();
    files.extend(plots::space_time(&stem, &data)?);
    files.commit()?;
    eprintln!(
        "plot-episode: {} → {}.svg, {}.png",
        data.title,
        stem.display(),
        stem.display()
    );
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_suffix_is_added_to_the_whole_name() {
        assert_eq!(
            with_suffix(Path::new("p/gap-4.8"), "svg"),
            PathBuf::from("p/gap-4.8.svg")
        );
        assert_eq!(with_suffix(Path::new("p/a.png"), "svg"), PathBuf::from("p/a.svg"));
        assert_eq!(with_suffix(Path::new("a.svg"), "png"), PathBuf::from("a.png"));
    }
}
