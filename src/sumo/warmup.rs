//! The warm-up of SUMO's own demand, run by a `sumo` process of its own: no
//! TraCI, no outputs but its summary, stopped one step before the ego departs
//! with SUMO's whole state saved (`warmup_cache`). The episode then starts
//! libsumo (or sumo-gui) from that state (`--load-state`).
//!
//! Every episode of such a demand starts this way, whether its state was just
//! made or came from the cache, for two reasons found by soaking: SUMO's state
//! file rounds a little of what a car remembers (LC2013 writes its look-ahead
//! speed to 10⁻⁷ m/s, and it cannot be set back exactly), which a minute later
//! can change an episode; and a warm-up run by libsumo in a process that had
//! loaded a state before saves a different state (libsumo keeps something
//! across simulations). A fresh process per warm-up and the same file either
//! way make the cache change no row, on any number of workers.

use super::api::SumoApi;
use super::launch::{blame_route_files, headless_without_outputs, start_sumo, SumoOptions};
use super::python::sumo_program;
use super::warmup_cache::{CachePlan, WarmupCounts, SAVE_OPTIONS};
use crate::simulator::SimError;
use std::path::Path;
use std::process::{Command, Stdio};

/// An episode's warm-up: where its state is, the warm-up's command line, and
/// what making the state gave.
pub(super) struct Warmup {
    plan: Option<CachePlan>,
    args: Vec<String>,
    counts: Option<WarmupCounts>,
    failed: Option<SimError>,
}

impl Warmup {
    /// The warm-up of an episode of `opts` whose route file `route_file` holds
    /// `routes_xml`, its state made now unless the cache has it (`scratch`:
    /// the episode's temporary folder, where a state outside the cache goes).
    pub(super) fn prepare(
        opts: &SumoOptions,
        (route_file, routes_xml): (&Path, &str),
        sumo_version: &str,
        scratch: &Path,
    ) -> Result<Self, SimError> {
        let args = warmup_args(opts, route_file)?;
        let plan = CachePlan::new(opts, &args, (route_file, routes_xml), sumo_version, scratch);
        let (mut counts, mut failed) = (None, None);
        if let Some(p) = &plan {
            match warm_state(p, opts, &args) {
                Ok(c) => counts = Some(c),
                Err(e) => failed = Some(e),
            }
        }
        // After a failed warm-up, starting SUMO says best what is wrong (and
        // whether the route files are).
        let plan = if failed.is_some() { None } else { plan };
        Ok(Self {
            plan,
            args,
            counts,
            failed,
        })
    }

    /// Starts the episode's SUMO (through `api`, command line `args`) from the
    /// warm-up's state, making the state again if SUMO will not load it;
    /// returns the warm-up's counts (None: no warm-up state). `files`: the
    /// episode's route file and sumo-gui settings, for SUMO's refusal.
    pub(super) fn start_episode(
        &mut self,
        api: &mut dyn SumoApi,
        opts: &SumoOptions,
        args: &[String],
        files: (&Path, &Path),
    ) -> Result<Option<WarmupCounts>, SimError> {
        let from_state = |plan: &Option<CachePlan>| match plan {
            Some(p) => p.loading(args.to_vec()),
            None => args.to_vec(),
        };
        let mut started = start_sumo(api, from_state(&self.plan), opts);
        if started.is_err() && self.plan.as_ref().is_some_and(|p| p.hit.is_some()) {
            // A state SUMO will not load (written by another SUMO?) is made again.
            self.plan = self.plan.take().map(CachePlan::missed);
            if let Some(plan) = &self.plan {
                self.counts = Some(warm_state(plan, opts, &self.args)?);
            }
            started = start_sumo(api, from_state(&self.plan), opts);
        }
        if let Err(e) = started {
            return Err(blame_route_files(api, e, opts, files.0, files.1));
        }
        if let Some(e) = self.failed.take() {
            let _ = api.close();
            return Err(e);
        }
        Ok(self.counts)
    }
}

/// SUMO's command line for the warm-up of an episode of `opts` whose route
/// file is `route_file` (also what the cache key is made of).
fn warmup_args(opts: &SumoOptions, route_file: &Path) -> Result<Vec<String>, SimError> {
    super::launch::sumo_args(&headless_without_outputs(opts), route_file, route_file)
}

/// The counts of the warm-up whose state `plan` names: read from the cache,
/// or the warm-up run now by `sumo` with `args` and its state saved.
fn warm_state(plan: &CachePlan, opts: &SumoOptions, args: &[String]) -> Result<WarmupCounts, SimError> {
    if let Some(counts) = plan.hit {
        return Ok(counts);
    }
    let program = sumo_program("sumo")?;
    // SUMO's clock is in whole milliseconds.
    let at = format!("{:.3}", plan.steps as f64 * opts.step_s);
    let end = format!("{:.3}", (plan.steps + 1) as f64 * opts.step_s);
    plan.store(|state| {
        let summary = state.with_extension("summary.xml");
        let output = Command::new(&program)
            .args(&args[1..])
            .args(SAVE_OPTIONS)
            .args(["--save-state.times", &at, "--end", &end])
            .arg("--save-state.files")
            .arg(state)
            .arg("--summary-output")
            .arg(&summary)
            .stdin(Stdio::null())
            .output()
            .map_err(|e| SimError::setup(format!("cannot run {}: {e}", program.display())))?;
        let counts = std::fs::read_to_string(&summary).ok().and_then(|s| last_counts(&s));
        let _ = std::fs::remove_file(&summary);
        match counts {
            Some((loaded, departed)) if output.status.success() && state.is_file() => Ok(WarmupCounts {
                steps: plan.steps,
                loaded,
                departed,
            }),
            _ => {
                let said = String::from_utf8_lossy(&output.stderr);
                let reason: Vec<&str> = said.lines().map(str::trim).filter(|l| !l.is_empty()).collect();
                Err(SimError::setup(format!(
                    "SUMO's warm-up of {} stopped before {at} s ({})",
                    opts.sumocfg.display(),
                    reason.join(" ")
                )))
            }
        }
    })
}

/// The vehicles loaded and inserted so far by the last step of SUMO's summary output.
fn last_counts(summary: &str) -> Option<(i64, i64)> {
    let step = &summary[summary.rfind("<step ")?..];
    let attribute = |name: &str| -> Option<i64> {
        let at = step.find(&format!(" {name}=\""))? + name.len() + 3;
        step[at..].split('"').next()?.parse().ok()
    };
    Some((attribute("loaded")?, attribute("inserted")?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_counts_are_read_from_the_summarys_last_step() {
        let summary = "<summary>\n    <step time=\"0.10\" loaded=\"7\" inserted=\"6\" running=\"6\"/>\n    <step time=\"156.90\" loaded=\"265\" inserted=\"264\" running=\"227\"/>\n</summary>\n";
        assert_eq!(last_counts(summary), Some((265, 264)));
        assert_eq!(last_counts("<summary/>"), None);
        assert_eq!(last_counts("<step time=\"1\" loaded=\"x\" inserted=\"2\"/>"), None);
    }
}
