//! `densemerge check`: validate a scenario and its network without running.

use super::{bad_input, sim_error_in};
use clap::Args;
use densemerge::runner::probe_sumo;
use densemerge::scenario;
use std::path::PathBuf;
use std::process::ExitCode;

/// Validate a scenario file and the network it names, without running an episode.
///
/// Checks every key's range, that the network's ego lane ends and the target lane
/// beside it continues, lane widths, the merge-zone length and that the network is
/// long enough to hold traffic for the whole episode; then asks SUMO itself
/// whether it takes the scenario's configuration, network and options (SUMO is
/// started and closed, no episode runs). Exits 0 when valid, 2 with a one-line
/// reason when not.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Scenario file (TOML).
    scenario: PathBuf,
}

pub(super) fn run(args: CheckArgs) -> anyhow::Result<ExitCode> {
    let sc = scenario::load(&args.scenario).map_err(bad_input)?;
    probe_sumo(&sc).map_err(sim_error_in(sc.file()))?;
    let net = &sc.network();
    println!(
        "{}: ok — scenario '{}', policy {}, gap {} ± {} m at {} m/s; network {}: ego lane '{}' ends after a {:.1} m merge zone, target lane '{}' continues ({} lanes in its chain, {:.0} m upstream, {:.0} m downstream)",
        sc.file().display(),
        sc.name(),
        sc.policy(),
        sc.traffic().gap_mean_m,
        sc.traffic().gap_noise_m,
        sc.traffic().speed_mps,
        net.net_file.display(),
        net.ego_lane.id,
        net.merge_zone_m(),
        net.target_lane().id,
        net.chain.len(),
        -net.frame.start_s_m(),
        net.frame.end_s_m() - net.ego_lane_end_s_m,
    );
    println!(
        "{}: ok — SUMO {} takes it",
        sc.file().display(),
        densemerge::sumo::PINNED_SUMO_VERSION
    );
    Ok(ExitCode::SUCCESS)
}
