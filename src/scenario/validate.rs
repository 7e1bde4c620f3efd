//! Phase two of loading a scenario: each section checks itself (its parameter
//! struct's `validate`, keys relative to the section); then what ties sections
//! together (depth, step and timeout, speeds across traffic and ego, the start
//! offset within the zone); then the network it names and whether that network
//! holds traffic for the whole episode.

use super::demand_types::DemandValues;
use super::sensing::SightInputs;
use super::{PolicyKind, RawScenario, Scenario, ScenarioError};
use crate::checks::{in_range, in_range_above, positive, ParamError};
use crate::network::{net_file_of_config, MergeNetwork};
use crate::planner::params::PlannerParams;
use std::path::Path;

/// Ranges, paths relative to `file`, and the network.
pub fn validate(file: &Path, mut raw: RawScenario) -> Result<Scenario, ScenarioError> {
    check_sections(&raw).map_err(|e| invalid(file, e))?;
    let sumocfg = file.parent().unwrap_or(Path::new(".")).join(&raw.network.sumocfg);
    let net_err = |source| ScenarioError::Network {
        file: file.to_path_buf(),
        source,
    };
    let net_file = net_file_of_config(&sumocfg).map_err(net_err)?;
    let network = load_network(&net_file, &raw).map_err(net_err)?;
    // The lanes as found: the fingerprint names them.
    raw.network.ego_lane = Some(network.ego_lane.id.clone());
    raw.network.target_lane = Some(network.target_lane().id.clone());
    let sumocfg_fnv = crate::files::read_text(&sumocfg).map_or(0, |t| crate::files::fnv1a64(t.as_bytes()));
    on_network(file, raw, &network, sumocfg_fnv)
}

/// The network of `raw`: its lanes as named, found on the ego's route, or the defaults.
fn load_network(net_file: &Path, raw: &RawScenario) -> Result<MergeNetwork, crate::network::NetworkError> {
    use super::raw::{DEFAULT_EGO_LANE, DEFAULT_TARGET_LANE};
    let n = &raw.network;
    let named = n.ego_lane.as_deref().zip(n.target_lane.as_deref());
    if raw.ego.route.is_empty() {
        let ego = n.ego_lane.as_deref().unwrap_or(DEFAULT_EGO_LANE);
        let target = n.target_lane.as_deref().unwrap_or(DEFAULT_TARGET_LANE);
        MergeNetwork::load(net_file, ego, target)
    } else {
        MergeNetwork::load_on_route(net_file, &raw.ego.route, named)
    }
}

/// Everything but loading the network: `raw` checked against the already loaded `network`.
/// `sumocfg_fnv` fingerprints the SUMO configuration's text.
pub(super) fn validate_on(
    file: &Path,
    raw: RawScenario,
    network: &MergeNetwork,
    sumocfg_fnv: u64,
) -> Result<Scenario, ScenarioError> {
    check_sections(&raw).map_err(|e| invalid(file, e))?;
    on_network(file, raw, network, sumocfg_fnv)
}

/// `raw`, its sections already checked, fitted to `network` and made a `Scenario`.
fn on_network(
    file: &Path,
    mut raw: RawScenario,
    network: &MergeNetwork,
    sumocfg_fnv: u64,
) -> Result<Scenario, ScenarioError> {
    fill_from_network(&mut raw, network);
    let route_files = route_files(file, &raw.traffic.route_files).map_err(|e| invalid(file, e))?;
    if raw.policy == PolicyKind::SumoSl2015 {
        check_sublane_demand(&route_files).map_err(|e| invalid(file, e))?;
    }
    let mut planner = derived_planner(&raw, &route_files);
    let sensing_range_m = raw.sensing_range_m.resolve(&sight_inputs(&raw, &planner));
    raw.planner.open_road_m = sensing_range_m;
    planner.open_road_m = sensing_range_m;
    check_network_fit(&raw, network).map_err(|e| invalid(file, e))?;
    let merge_zone_m = raw.merge_zone_m.unwrap_or_else(|| network.merge_zone_m());
    let sumocfg = file.parent().unwrap_or(Path::new(".")).join(&raw.network.sumocfg);
    let name = raw.name.clone().unwrap_or_else(|| {
        file.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    });
    Ok(Scenario {
        file: file.to_path_buf(),
        name,
        seed: raw.seed,
        policy: raw.policy,
        depth: raw.depth,
        timeout_s: raw.timeout_s,
        step_s: raw.step_s,
        sensing_range_m,
        merge_zone_m,
        sumocfg,
        route_files,
        network: network.clone(),
        traffic: raw.traffic.clone(),
        ego: raw.ego.clone(),
        gap_acceptance: raw.gap_acceptance,
        threshold: raw.threshold.clone(),
        planner,
        sumo_lc: raw.sumo_lc,
        cidm: raw.cidm,
        raw,
        sumocfg_fnv,
    })
}

/// `traffic.route_files` resolved against the scenario's folder; each must be a file.
fn route_files(file: &Path, names: &[String]) -> Result<Vec<std::path::PathBuf>, ParamError> {
    let dir = file.parent().unwrap_or(Path::new("."));
    names
        .iter()
        .map(|name| {
            let path = dir.join(name);
            if path.is_file() {
                Ok(path)
            } else {
                Err(ParamError::new(
                    "traffic.route_files",
                    format!(
                        "expected SUMO route files (relative to the scenario), got '{name}': no file at {}",
                        path.display()
                    ),
                ))
            }
        })
        .collect()
}

/// `sumo-sl2015` runs SUMO's sublane model, which quits on a `vType` naming
/// another lane-change model: refused here, naming the file and the type.
fn check_sublane_demand(route_files: &[std::path::PathBuf]) -> Result<(), ParamError> {
    for path in route_files {
        let Ok(text) = crate::files::read_text(path) else {
            continue;
        };
        if let Some((id, model)) = super::demand_types::sublane_refused_type(&text) {
            return Err(ParamError::new(
                "traffic.route_files",
                format!(
                    "vTypes SUMO's sublane model takes (policy sumo-sl2015): {} has vType '{id}' with laneChangeModel=\"{model}\" (leave laneChangeModel out or set SL2015)",
                    path.display()
                ),
            ));
        }
    }
    Ok(())
}

fn invalid(file: &Path, e: ParamError) -> ScenarioError {
    ScenarioError::Invalid {
        file: file.to_path_buf(),
        key: e.key,
        expected: e.expected,
    }
}

/// Every section on its own, then the checks across sections.
fn check_sections(raw: &RawScenario) -> Result<(), ParamError> {
    check_top_level(raw)?;
    raw.traffic.validate().map_err(|e| e.within("traffic"))?;
    raw.ego.validate().map_err(|e| e.within("ego"))?;
    check_ego_against_traffic(raw)?;
    raw.gap_acceptance.validate().map_err(|e| e.within("gap_acceptance"))?;
    raw.threshold.validate().map_err(|e| e.within("threshold"))?;
    raw.planner.validate(raw.step_s).map_err(|e| e.within("planner"))?;
    raw.sumo_lc.validate().map_err(|e| e.within("sumo_lc"))?;
    raw.cidm.validate().map_err(|e| e.within("cidm"))
}

/// The longest episode, s (a day).
const MAX_TIMEOUT_S: f64 = 86_400.0;

fn check_top_level(raw: &RawScenario) -> Result<(), ParamError> {
    if !(1..=3).contains(&raw.depth) {
        return Err(ParamError::new(
            "depth",
            format!("expected 1, 2 or 3, got {}", raw.depth),
        ));
    }
    in_range_above("timeout_s", raw.timeout_s, 0.0, MAX_TIMEOUT_S)?;
    // SUMO counts time in whole milliseconds: a step it would round is refused.
    in_range("step_s", raw.step_s, 0.001, 1.0)?;
    let ms = raw.step_s * 1000.0;
    if (ms - ms.round()).abs() > 1e-6 {
        return Err(ParamError::new(
            "step_s",
            format!(
                "expected a whole number of milliseconds (SUMO's resolution), got {}",
                raw.step_s
            ),
        ));
    }
    if raw.timeout_s < raw.step_s {
        return Err(ParamError::new(
            "timeout_s",
            format!("expected at least one step ({} s), got {}", raw.step_s, raw.timeout_s),
        ));
    }
    raw.sensing_range_m.validate()?;
    raw.merge_zone_m.map_or(Ok(()), |z| positive("merge_zone_m", z))
}

/// What a scenario leaves to its network, filled in from it (so that the
/// fingerprint names it): the merge zone's length, to 0.1 m; with SUMO's own
/// demand, an ego top speed left at its default raised to
/// [`ROUTE_EGO_SPEED_FACTOR`] × its lanes' fastest limit; and ego
/// intentions left at their defaults (made for 3.7 m lanes) fitted to other
/// lane widths ([`fitted_intentions`]).
fn fill_from_network(raw: &mut RawScenario, network: &MergeNetwork) {
    if raw.merge_zone_m.is_none() {
        raw.merge_zone_m = Some((network.merge_zone_m() * 10.0).round() / 10.0);
    }
    let default_speed = crate::vehicle::bicycle::BicycleParams::default().max_speed_mps;
    if raw.traffic.from_routes() && raw.ego.bicycle.max_speed_mps == default_speed {
        let fastest = network
            .approach
            .iter()
            .chain([&network.ego_lane, network.target_lane()])
            .map(|l| l.speed_mps)
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        let v = (fastest * ROUTE_EGO_SPEED_FACTOR * 100.0).round() / 100.0;
        raw.ego.bicycle.max_speed_mps = v.max(default_speed);
    }
    let (ego_w, target_w) = (network.ego_lane.width_m, network.target_lane().width_m);
    let default_lanes =
        (ego_w - DEFAULT_INTENTION_LANE_M).abs() < 1e-9 && (target_w - DEFAULT_INTENTION_LANE_M).abs() < 1e-9;
    if !default_lanes && raw.planner.intentions == PlannerParams::default().intentions {
        raw.planner.intentions = fitted_intentions(ego_w, target_w, raw.ego.width_m, raw.traffic.car_width_m);
    }
}

/// What `sensing_range_m = "auto"` is made from: the traffic's top speed (a
/// queue's IDM desired speed, or with SUMO's demand `traffic.speed_mps`), the
/// smallest `b_safe_mps2` of the planner and gap acceptance (the view is the
/// same whichever policy drives), the prediction IDM's `s0` (of `planner`, as
/// derived) and the lengths.
fn sight_inputs(raw: &RawScenario, planner: &PlannerParams) -> SightInputs {
    let t = &raw.traffic;
    let traffic_top_speed_mps = if t.from_routes() {
        t.speed_mps
    } else {
        t.desired_speed_mps.max(t.leader_speed().max_speed_mps())
    };
    SightInputs {
        traffic_top_speed_mps,
        b_safe_mps2: [raw.planner.b_safe_mps2, raw.gap_acceptance.b_safe_mps2]
            .into_iter()
            .flatten()
            .reduce(f64::min),
        min_gap_m: planner.prediction_idm.min_gap_m,
        ego_length_m: raw.ego.length_m,
        car_length_m: t.car_length_m,
    }
}

/// With SUMO's own demand, an ego whose top speed is left at its default may
/// drive this much above the fastest speed limit of its lanes (SUMO's cars
/// drive by their speed factor, up to about this much above the limit).
const ROUTE_EGO_SPEED_FACTOR: f64 = 1.2;

/// The lane width the default intentions are made for, m (the bundled networks').
const DEFAULT_INTENTION_LANE_M: f64 = 3.7;

/// The default intentions' lateral targets fitted to the lanes, to the
/// millimetre (offsets from the marking, m; the gains are the defaults'):
/// hold and commit on the ego and target lane centres, nudge with the ego's
/// side 0.95 m into its lane's outer half, probe with its side 0.15 m short of
/// a centred target-lane car (`ego_width_m`, `car_width_m`). At 3.7 m lanes
/// and 1.9 m cars these are the defaults.
pub fn fitted_intentions(
    ego_lane_m: f64,
    target_lane_m: f64,
    ego_width_m: f64,
    car_width_m: f64,
) -> Vec<crate::planner::params::IntentionSpec> {
    let mm = |x: f64| (x * 1000.0).round() / 1000.0;
    let targets = [
        -ego_lane_m / 2.0,
        -ego_lane_m / 2.0 + 0.95,
        target_lane_m / 2.0 - car_width_m / 2.0 - ego_width_m / 2.0 - 0.15,
        target_lane_m / 2.0,
    ];
    PlannerParams::default()
        .intentions
        .into_iter()
        .zip(targets)
        .map(|(mut i, d)| {
            i.lateral_d_m = mm(d);
            i
        })
        .collect()
}

fn check_ego_against_traffic(raw: &RawScenario) -> Result<(), ParamError> {
    check_ego_route(raw)
}

/// `ego.route` and its departure keys go together; with a route the lanes are
/// named both or neither (without one, a lane not named takes its default).
fn check_ego_route(raw: &RawScenario) -> Result<(), ParamError> {
    let (e, n) = (&raw.ego, &raw.network);
    if !e.route.is_empty() && n.ego_lane.is_some() != n.target_lane.is_some() {
        let missing = if n.ego_lane.is_some() {
            "network.target_lane"
        } else {
            "network.ego_lane"
        };
        return Err(ParamError::new(
            missing,
            "expected network.ego_lane and network.target_lane together with ego.route (or neither: found on the route)",
        ));
    }
    if e.route.is_empty() {
        for (key, given) in [
            ("ego.depart_pos_m", e.depart_pos_m.is_some()),
            ("ego.depart_speed_mps", e.depart_speed_mps.is_some()),
        ] {
            if given {
                return Err(ParamError::new(
                    key,
                    "expected only with ego.route (the edges the ego departs on)",
                ));
            }
        }
        return Ok(());
    }
    if e.start_offset_m != 0.0 {
        return Err(ParamError::new(
            "ego.start_offset_m",
            "expected none with ego.route: the ego departs at ego.depart_pos_m on the route's first edge",
        ));
    }
    Ok(())
}

/// The zone length matches, and the network is long enough upstream and
/// downstream for the queue to travel for the whole timeout (the queue's
/// concern only: route-file demand enters where SUMO's routes start).
fn check_network_fit(raw: &RawScenario, network: &MergeNetwork) -> Result<(), ParamError> {
    let net_file = network.net_file.display();
    let (e, t) = (&raw.ego, &raw.traffic);
    // The ego starts at traffic.speed_mps unless it departs on a route (then
    // at ego.depart_speed_mps); SUMO's own demand has no queue speed to keep up with.
    let starts_at_traffic_speed = e.route.is_empty() || !t.from_routes();
    if starts_at_traffic_speed && e.bicycle.max_speed_mps < t.speed_mps {
        return Err(ParamError::new(
            "ego.max_speed_mps",
            format!(
                "expected at least traffic.speed_mps = {}, got {}",
                t.speed_mps, e.bicycle.max_speed_mps
            ),
        ));
    }
    if let Some(v) = e.depart_speed_mps {
        in_range("ego.depart_speed_mps", v, 0.0, e.bicycle.max_speed_mps)?;
    }
    if !raw.ego.route.is_empty() {
        let first = network.approach.first().unwrap_or(&network.ego_lane);
        let pos = raw.ego.depart_pos_m.unwrap_or(raw.ego.length_m);
        if !(raw.ego.length_m..=first.length_m).contains(&pos) {
            return Err(ParamError::new(
                "ego.depart_pos_m",
                format!(
                    "expected the ego's front bumper on the route's first lane '{}': {} to {:.1} m (its length), got {pos}",
                    first.id, raw.ego.length_m, first.length_m
                ),
            ));
        }
    }
    let zone = raw.merge_zone_m.unwrap_or_else(|| network.merge_zone_m());
    if (network.merge_zone_m() - zone).abs() > 0.5 {
        return Err(ParamError::new(
            "merge_zone_m",
            format!(
                "expected the network's merge zone of {:.1} m ({net_file}; or leave the key out to take it), got {zone}",
                network.merge_zone_m(),
            ),
        ));
    }
    in_range("ego.start_offset_m", raw.ego.start_offset_m, 0.0, zone / 2.0)?;
    let t = &raw.traffic;
    if t.from_routes() {
        // SUMO's own demand enters where its routes start; nothing to hold.
        return Ok(());
    }
    let travel = t.leader_speed().travel_m(raw.timeout_s);
    // The sensing range as resolved (`on_network` sets the open road to it).
    let margin = raw.planner.open_road_m + 2.0 * t.car_length_m;
    let need_up = travel + margin - network.ego_start_bound_s_m();
    let have_up = -network.frame.start_s_m();
    let need_down = travel + margin;
    let have_down = network.frame.end_s_m() - network.ego_lane_end_s_m;
    for (need, have, side) in [(need_up, have_up, "upstream of"), (need_down, have_down, "after")] {
        if have < need {
            return Err(ParamError::new(
                "timeout_s",
                format!(
                    "expected the network to hold traffic for the whole episode: {net_file} needs {need:.0} m of target lane {side} the zone for the {travel:.0} m the queue travels in timeout_s = {} s, has {have:.0} m",
                    raw.timeout_s
                ),
            ));
        }
    }
    Ok(())
}

/// The planner's parameters, predicting traffic with its car-following model
/// (`traffic.car_following` sets the prediction's coolness).
/// With SUMO's own demand, a prediction left at the defaults' minimum gap,
/// acceleration and deceleration takes the demand's (`demand_types`,
/// `planner.prediction_from_demand`).
fn derived_planner(raw: &RawScenario, route_files: &[std::path::PathBuf]) -> PlannerParams {
    let mut p = raw.planner.clone();
    p.prediction_idm.coolness = raw.traffic.car_following.coolness();
    if raw.traffic.from_routes() && p.prediction_from_demand {
        p.prediction_idm = DemandValues::of_files(route_files).fill(p.prediction_idm);
    }
    p
}
