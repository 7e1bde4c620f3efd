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
/// beside it continues, the widths of the car lanes the episode uses (its route's
/// edges, the ego lane's and the target chain's: footways and lanes elsewhere
/// are skipped and counted), the merge-zone length and that the network is
/// long enough to hold traffic for the whole episode; then asks SUMO itself
/// whether it takes the scenario's configuration, network and options (SUMO is
/// started and closed, no episode runs). With traffic from route files
/// (`traffic.source = "routes"`), SUMO reads every route at the start and runs
/// the warm-up until the ego departs: unknown edges, vehicle types or routes,
/// and demand of which nothing can be inserted are refused, naming
/// `traffic.route_files` and SUMO's reason. With an ego route, a note names
/// the approach's lanes drawn over the target lanes (an OSM ramp joining the
/// motorway's centre line), where cars SUMO drives side by side overlap as
/// drawn. Exits 0 when valid, 2 with a one-line
/// reason when not. Given a batch spec, checks the spec and every scenario
/// case it names (each scenario under each `[[vary]]` case) the same way.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Scenario file (TOML), or a batch spec (a file that lists `scenarios`).
    scenario: PathBuf,
}

/// The approach's lanes drawn over the target chain's, one line (a note:
/// the network is usable, but SUMO's own drivers there overlap the cars beside
/// them as drawn, which the own contact check counts).
fn print_overlaps(file: &str, overlaps: &[densemerge::network::overlap::LaneOverlap]) {
    if overlaps.is_empty() {
        println!("{file}: ok — the approach's lanes are drawn clear of the target lanes");
        return;
    }
    let each: Vec<String> = overlaps
        .iter()
        .map(|o| {
            format!(
                "'{}' over '{}' by up to {:.2} m (centre lines {:.2} m apart) along {:.0} m, from {:.0} m before its end",
                o.approach_lane, o.chain_lane, o.max_depth_m, o.closest_centres_m, o.length_m, o.starts_before_end_m
            )
        })
        .collect();
    println!(
        "{file}: note — approach lanes drawn over target lanes: {}; SUMO keeps cars of different edges apart by lane, not by the drawing, so where the centre lines are closer than a car's width an ego SUMO drives there (sumo-lc2013) overlaps the car beside it, which the own contact check counts; densemerge's own approach keeps the ego's body off the marking",
        each.join("; ")
    );
}

pub(super) fn run(args: CheckArgs) -> anyhow::Result<ExitCode> {
    if super::run::is_batch_spec(&args.scenario) {
        return check_spec(&args.scenario);
    }
    check_scenario(&args.scenario)
}

/// A batch spec: it loads (every scenario under every case validated), and
/// SUMO takes every case's configuration, network and demand.
fn check_spec(file: &std::path::Path) -> anyhow::Result<ExitCode> {
    let spec = densemerge::batch::spec::load(file).map_err(bad_input)?;
    for ((_, case), sc) in &spec.scenarios {
        let label = if case.is_empty() {
            String::new()
        } else {
            format!(" [{case}]")
        };
        eprintln!("check: {}{label}: asking SUMO", sc.file().display());
        probe_sumo(sc).map_err(sim_error_in(sc.file()))?;
    }
    let files: std::collections::BTreeSet<_> = spec
        .scenarios
        .keys()
        .map(|(path, _)| path.display().to_string())
        .collect();
    println!(
        "{}: ok — batch spec '{}': {} episodes; {} scenario case(s) from {} file(s) checked, and SUMO takes each ({})",
        file.display(),
        spec.name,
        spec.jobs.len(),
        spec.scenarios.len(),
        files.len(),
        files.into_iter().collect::<Vec<_>>().join(", ")
    );
    Ok(ExitCode::SUCCESS)
}

fn check_scenario(file: &std::path::Path) -> anyhow::Result<ExitCode> {
    let sc = scenario::load(file).map_err(bad_input)?;
    probe_sumo(&sc).map_err(sim_error_in(sc.file()))?;
    let net = &sc.network();
    let traffic = if sc.traffic().from_routes() {
        let files: Vec<String> = sc.route_files().iter().map(|f| f.display().to_string()).collect();
        format!(
            "traffic from SUMO's route files {} after a {} s warm-up, ego at {} m/s",
            files.join(", "),
            sc.traffic().warmup_s,
            sc.traffic().speed_mps
        )
    } else {
        format!(
            "gap {} ± {} m at {} m/s",
            sc.traffic().gap_mean_m,
            sc.traffic().gap_noise_m,
            sc.traffic().speed_mps
        )
    };
    println!(
        "{}: ok — scenario '{}', policy {}, {traffic}, sensing range {} m; network {}: ego lane '{}' ends after a {:.1} m merge zone, target lane '{}' continues ({} lanes in its chain, {:.0} m upstream, {:.0} m downstream)",
        sc.file().display(),
        sc.name(),
        sc.policy(),
        sc.sensing_range_m(),
        net.net_file.display(),
        net.ego_lane.id,
        net.merge_zone_m(),
        net.target_lane().id,
        net.chain.len(),
        -net.frame.start_s_m(),
        net.frame.end_s_m() - net.ego_lane_end_s_m,
    );
    println!(
        "{}: ok — lane widths: {} car lanes on the episode's edges checked; {} other lanes (other edges, footways, cycleways, sidewalks) not checked",
        sc.file().display(),
        net.lanes_checked,
        net.lanes_skipped
    );
    if !net.route.is_empty() {
        let e = sc.ego();
        let first = net.approach.first().unwrap_or(&net.ego_lane);
        let found = if net.merge_found_on_route {
            "found on the route"
        } else {
            "as named by network.ego_lane and network.target_lane"
        };
        let approach = if net.approach.is_empty() {
            "none".to_string()
        } else {
            net.approach
                .iter()
                .map(|l| l.id.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        println!(
            "{file}: ok — ego route {route}: departs on lane '{first}' with its front at {pos} m, at {speed} m/s; its approach ({approach}) is {back:.0} m long along its lanes, {left:.0} m of them ahead of the ego; the merge {found}: ego lane '{ego}' ends beside '{target}', which continues",
            file = sc.file().display(),
            route = net.route.join(" → "),
            first = first.id,
            pos = e.depart_pos_m.unwrap_or(e.length_m),
            speed = e.depart_speed_mps.unwrap_or(sc.traffic().speed_mps),
            back = net.approach_length_m(),
            left = (net.approach_length_m() - e.depart_pos_m.unwrap_or(e.length_m)).max(0.0),
            ego = net.ego_lane.id,
            target = net.target_lane().id,
        );
        print_overlaps(&sc.file().display().to_string(), &net.approach_overlaps());
    }
    println!(
        "{}: ok — SUMO {} takes it",
        sc.file().display(),
        densemerge::sumo::PINNED_SUMO_VERSION
    );
    Ok(ExitCode::SUCCESS)
}
