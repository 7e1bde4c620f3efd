//! One episode of a scenario, end to end with the real SUMO: plan it once (the
//! queue drawn, the cars placed at t = 0, the feed of the rest, the route
//! file: [`EpisodePlan`]), build its traffic model and policy, start libsumo,
//! run the loop.

use crate::episode::SafetyFilters;
use crate::episode::{run_episode, EgoDriver, EpisodeResult, EpisodeSetup, StepObserver};
use crate::planner::decisions::DecisionSink;
use crate::planner::GameTreePlanner;
use crate::policy::gap_acceptance::GapAcceptance;
use crate::policy::EgoPolicy;
use crate::scenario::{PolicyKind, Scenario, TrafficModelKind};
use crate::seeds;
use crate::simulator::SimError;
use crate::sumo::gui::GuiOptions;
use crate::sumo::routes::{route_xml, EgoDeparture};
use crate::sumo::{LibsumoSimulator, SumoOptions};
use crate::traffic::cidm::{CidmTraffic, MergeGeometry};
use crate::traffic::feed::QueueFeed;
use crate::traffic::guard::Guard;
use crate::traffic::queue::{build_queue, QueuedCar};
use crate::traffic::rear_car::{ThresholdSource, ThresholdTraffic, TrafficModel};
use crate::vehicle::idm::IdmParams;
use crate::world::CarId;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

/// Per-run options that are not part of the scenario.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Where SUMO writes FCD output (its format by the extension: `.xml`, `.csv`, `.parquet`).
    pub fcd_output: Option<PathBuf>,
    /// Where SUMO writes its trip information (unfinished trips included).
    pub tripinfo_output: Option<PathBuf>,
    /// Where SUMO writes the collisions it detects.
    pub collision_output: Option<PathBuf>,
    /// Radius of the observation around the ego, m (default: sensing range + 3 car lengths).
    pub observe_range_m: Option<f64>,
    /// Watch the episode in sumo-gui (through traci) instead of headless libsumo, shown so.
    pub gui: Option<GuiOptions>,
    /// A folder of warm-up states (`sumo::warmup_cache`): an episode of SUMO's
    /// own demand loads the state its warm-up would reach, or saves it there.
    pub warmup_cache: Option<PathBuf>,
}

/// What an episode produced.
#[derive(Debug, Clone)]
pub struct EpisodeReport {
    /// The loop's result.
    pub result: EpisodeResult,
    /// SUMO's version.
    pub sumo_version: String,
    /// Seed used.
    pub seed: u64,
    /// Wall time of the whole episode including SUMO start and close, s.
    pub wall_s: f64,
}

/// The initial target-lane queue of `scenario` under `seed` (none when the
/// traffic is SUMO's own demand).
pub fn traffic_queue(scenario: &Scenario, seed: u64) -> Vec<QueuedCar> {
    let net = &scenario.network;
    let t = &scenario.traffic;
    if t.from_routes() {
        return Vec::new();
    }
    let margin = scenario.sensing_range_m + 2.0 * t.car_length_m;
    let front = net.ego_lane_end_s_m + margin;
    let back = net.ego_start_bound_s_m() - t.leader_speed().travel_m(scenario.timeout_s) - margin;
    build_queue(t, front, back, &mut seeds::stream(seed, "traffic"))
}

/// Everything drawn for one episode of a scenario under a seed, made once and
/// handed to the traffic model and the simulator.
#[derive(Debug, Clone)]
pub struct EpisodePlan {
    /// The master seed.
    pub seed: u64,
    /// The target-lane queue, leader first ([`traffic_queue`]).
    pub queue: Vec<QueuedCar>,
    /// Its cars in SUMO at t = 0; the rest wait in the feed.
    pub placed: Vec<QueuedCar>,
    /// The cars entering later (`traffic::feed`; None: none wait).
    pub feed: Option<QueueFeed>,
    /// The episode's route file (XML text).
    pub routes: String,
}

impl EpisodePlan {
    /// The plan of `scenario` under `seed`.
    pub fn new(scenario: &Scenario, seed: u64) -> Self {
        let queue = traffic_queue(scenario, seed);
        let (placed, feed) = placed_queue(scenario, queue.clone());
        let routes = route_file(scenario, &queue, &placed);
        Self {
            seed,
            queue,
            placed,
            feed,
            routes,
        }
    }
}

/// How far behind the ego's centre the queue's cars enter SUMO, m: 4 car
/// lengths beyond the sensing range, one beyond the default observation radius.
pub fn entry_behind_ego_m(scenario: &Scenario) -> f64 {
    scenario.sensing_range_m + 4.0 * scenario.traffic.car_length_m
}

/// `scenario`'s queue split into the cars SUMO holds at t = 0 and the feed of
/// the rest (`traffic::feed`).
pub fn placed_queue(scenario: &Scenario, queue: Vec<QueuedCar>) -> (Vec<QueuedCar>, Option<QueueFeed>) {
    if queue.is_empty() {
        return (queue, None);
    }
    QueueFeed::split(
        queue,
        EpisodeSetup::from_scenario(scenario).ego_start.x_m,
        entry_behind_ego_m(scenario),
        scenario.traffic.car_length_m,
        scenario.network.lane_chain(),
    )
}

/// The route file of `scenario` under `seed`: a vehicle type for every car of
/// the queue, a vehicle for those placed at t = 0.
pub fn routes_for(scenario: &Scenario, seed: u64) -> String {
    EpisodePlan::new(scenario, seed).routes
}

/// The route file of `scenario` for `queue`, of which `placed` are in at t = 0.
fn route_file(scenario: &Scenario, queue: &[QueuedCar], placed: &[QueuedCar]) -> String {
    let e = &scenario.ego;
    let on_route = !scenario.network.route.is_empty();
    let ego = EgoDeparture {
        depart_s: scenario.traffic.warmup_s,
        front_pos_m: match on_route {
            true => e.depart_pos_m.unwrap_or(e.length_m),
            false => e.start_offset_m + e.length_m,
        },
        speed_mps: match on_route {
            true => e.depart_speed_mps.unwrap_or(scenario.traffic.speed_mps),
            false => scenario.traffic.speed_mps,
        },
        length_m: scenario.ego.length_m,
        width_m: scenario.ego.width_m,
        sumo_driven: scenario
            .policy
            .sumo_lane_change_model()
            .map(|m| (m, scenario.sumo_lc, scenario.traffic.speed_mps)),
    };
    route_xml(&scenario.network, &scenario.traffic, queue, placed, &ego)
}

/// The scenario's own Rust policy (`None`: SUMO drives the ego).
pub fn make_policy(scenario: &Scenario) -> Option<Box<dyn EgoPolicy>> {
    make_policy_logging(scenario, Box::new(()))
}

/// The scenario's own Rust policy (`None`: SUMO drives the ego); a planner
/// records its decisions into `sink`.
pub fn make_policy_logging(scenario: &Scenario, sink: Box<dyn DecisionSink>) -> Option<Box<dyn EgoPolicy>> {
    Some(match scenario.policy {
        PolicyKind::SumoLc2013 | PolicyKind::SumoSl2015 => return None,
        PolicyKind::GapAcceptance => Box::new(
            GapAcceptance::new(scenario.gap_acceptance, scenario.ego.bicycle)
                .judging_followers_with(scenario.planner.prediction_idm),
        ),
        PolicyKind::GameTree => Box::new(GameTreePlanner::new(
            scenario.planner.clone(),
            scenario.depth,
            scenario.ego.bicycle,
            scenario.step_s,
            sink,
        )),
    })
}

/// The threshold model of `scenario` under `seed`, thresholds from each car's own stream.
pub fn threshold_traffic(scenario: &Scenario, seed: u64) -> ThresholdTraffic {
    threshold_traffic_of(scenario, seed, &traffic_queue(scenario, seed))
}

/// The threshold model of `scenario` under `seed` for its drawn `queue`.
fn threshold_traffic_of(scenario: &Scenario, seed: u64, queue: &[QueuedCar]) -> ThresholdTraffic {
    let source = ThresholdSource::PerCar {
        seed,
        params: scenario.threshold.clone(),
    };
    ThresholdTraffic::new(scenario.threshold.clone(), source, queue)
}

/// The scenario's own traffic model (the co-simulation safety guard over it
/// is one of the step's safety filters: [`make_filters`]).
pub fn make_traffic(scenario: &Scenario, seed: u64) -> Box<dyn TrafficModel> {
    traffic_for(scenario, seed, &traffic_queue(scenario, seed))
}

/// [`make_traffic`] for the episode `plan`.
pub fn make_planned_traffic(scenario: &Scenario, plan: &EpisodePlan) -> Box<dyn TrafficModel> {
    traffic_for(scenario, plan.seed, &plan.queue)
}

/// The step's safety filters of an episode of `scenario` under `seed`, the
/// guard included (no car SUMO drives moves into the ego's body; `traffic::guard`).
pub fn make_filters(scenario: &Scenario, seed: u64) -> SafetyFilters {
    filters_for(scenario, &traffic_queue(scenario, seed))
}

/// [`make_filters`] for the episode `plan`.
pub fn make_planned_filters(scenario: &Scenario, plan: &EpisodePlan) -> SafetyFilters {
    filters_for(scenario, &plan.queue)
}

fn own_idm_of(queue: &[QueuedCar]) -> BTreeMap<CarId, IdmParams> {
    queue.iter().map(|c| (c.id, c.idm)).collect()
}

fn filters_for(scenario: &Scenario, queue: &[QueuedCar]) -> SafetyFilters {
    SafetyFilters::new(Some(Guard::new(scenario.threshold.clone(), own_idm_of(queue))))
}

fn traffic_for(scenario: &Scenario, seed: u64, queue: &[QueuedCar]) -> Box<dyn TrafficModel> {
    match scenario.traffic.model {
        TrafficModelKind::Threshold => Box::new(threshold_traffic_of(scenario, seed, queue)),
        TrafficModelKind::Idm => Box::new(()),
        TrafficModelKind::CIdm => {
            let geometry = MergeGeometry {
                // The merging car's own lane starts where it departs: on a
                // route, at its approach's start (an on-ramp).
                ego_lane_start_s_m: scenario.network.ego_start_bound_s_m(),
                merge_point_s_m: scenario.network.ego_lane_end_s_m,
            };
            Box::new(CidmTraffic::new(scenario.cidm, geometry, seed, own_idm_of(queue)))
        }
    }
}

/// SUMO's options for an episode of `scenario` under `seed`.
pub fn sumo_options(scenario: &Scenario, seed: u64, opts: &RunOptions) -> SumoOptions {
    SumoOptions {
        sumocfg: scenario.sumocfg.clone(),
        step_s: scenario.step_s,
        seed: seeds::sumo_seed(seed),
        route_files: scenario.route_files.clone(),
        ego_depart_s: scenario.traffic.warmup_s,
        fcd_output: opts.fcd_output.clone(),
        tripinfo_output: opts.tripinfo_output.clone(),
        collision_output: opts.collision_output.clone(),
        observe_range_m: opts
            .observe_range_m
            .unwrap_or(scenario.sensing_range_m + 3.0 * scenario.traffic.car_length_m),
        ego_length_m: scenario.ego.length_m,
        ego_driven_by_sumo: scenario.policy.sumo_lane_change_model().is_some(),
        gui: opts.gui.clone(),
        warmup_cache: opts.warmup_cache.clone(),
        lateral_resolution_m: (scenario.policy == PolicyKind::SumoSl2015)
            .then_some(scenario.sumo_lc.lateral_resolution_m),
        lane_change_duration_s: (scenario.policy == PolicyKind::SumoLc2013
            && scenario.sumo_lc.lane_change_duration_s > 0.0)
            .then_some(scenario.sumo_lc.lane_change_duration_s),
        car_following: scenario.traffic.car_following,
    }
}

/// Starts SUMO for `scenario` under `seed` on the route file `routes`.
pub(crate) fn start_sumo(
    scenario: &Scenario,
    seed: u64,
    opts: &RunOptions,
    routes: &str,
) -> Result<LibsumoSimulator, SimError> {
    LibsumoSimulator::start(sumo_options(scenario, seed, opts), routes)
}

/// For a SUMO loop of the user's own (TraCI or libsumo): writes the episode's
/// route file of `scenario` under `seed` into `folder`, every car of the queue
/// in from t = 0 (no car is fed in later), and returns SUMO's command line
/// (`traci.start`/`libsumo.start` take it as it is).
pub fn sumo_command(scenario: &Scenario, seed: u64, folder: &std::path::Path) -> Result<Vec<String>, SimError> {
    let queue = traffic_queue(scenario, seed);
    let routes = route_file(scenario, &queue, &queue);
    let file = folder.join(format!("{}-seed{seed}.rou.xml", scenario.name()));
    std::fs::write(&file, routes).map_err(|e| SimError::setup(format!("cannot write {}: {e}", file.display())))?;
    crate::sumo::command_line(&sumo_options(scenario, seed, &RunOptions::default()), &file)
}

/// Asks SUMO whether it takes `scenario`: starts it on the scenario's files and
/// options (one insertion step), then closes it.
pub fn probe_sumo(scenario: &Scenario) -> Result<(), SimError> {
    start_sumo(
        scenario,
        scenario.seed,
        &RunOptions::default(),
        &routes_for(scenario, scenario.seed),
    )?
    .close()
}

/// Runs one episode of `scenario` with `seed` with its own policy and traffic
/// model; a planner records its decisions into `sink`.
pub fn run_scenario(
    scenario: &Scenario,
    seed: u64,
    opts: &RunOptions,
    sink: Box<dyn DecisionSink>,
    observer: &mut dyn StepObserver,
) -> Result<EpisodeReport, SimError> {
    let plan = EpisodePlan::new(scenario, seed);
    let mut traffic = make_planned_traffic(scenario, &plan);
    let filters = make_planned_filters(scenario, &plan);
    let mut policy = make_policy_logging(scenario, sink);
    let driver = match policy.as_mut() {
        Some(p) => EgoDriver::Rust(p.as_mut()),
        None => EgoDriver::Simulator,
    };
    run_planned(scenario, plan, opts, driver, traffic.as_mut(), filters, observer)
}

/// Runs one episode of `scenario` with `seed`, the ego driven by `driver`,
/// the traffic by `traffic` under `filters`.
pub fn run_in_sumo(
    scenario: &Scenario,
    seed: u64,
    opts: &RunOptions,
    driver: EgoDriver,
    traffic: &mut dyn TrafficModel,
    filters: SafetyFilters,
    observer: &mut dyn StepObserver,
) -> Result<EpisodeReport, SimError> {
    run_planned(
        scenario,
        EpisodePlan::new(scenario, seed),
        opts,
        driver,
        traffic,
        filters,
        observer,
    )
}

/// What the episode `plan` of `scenario` needs before its first tick: SUMO
/// started on its route file, and its setup.
pub(crate) fn start_planned(
    scenario: &Scenario,
    plan: EpisodePlan,
    opts: &RunOptions,
) -> Result<(LibsumoSimulator, EpisodeSetup), SimError> {
    let sim = start_sumo(scenario, plan.seed, opts, &plan.routes)?;
    let setup = EpisodeSetup {
        feed: plan.feed,
        ..EpisodeSetup::from_scenario(scenario)
    };
    Ok((sim, setup))
}

/// Runs the episode `plan` of `scenario`, the ego driven by `driver`.
pub fn run_planned(
    scenario: &Scenario,
    plan: EpisodePlan,
    opts: &RunOptions,
    driver: EgoDriver,
    traffic: &mut dyn TrafficModel,
    filters: SafetyFilters,
    observer: &mut dyn StepObserver,
) -> Result<EpisodeReport, SimError> {
    let started = Instant::now();
    let seed = plan.seed;
    let (mut sim, setup) = start_planned(scenario, plan, opts)?;
    let result = run_episode(&mut sim, driver, traffic, filters, &setup, observer)?;
    if opts.gui.is_some() {
        let text = match result.merge_time_s {
            Some(t) => format!("{} in {t:.1} s", result.outcome),
            None => result.outcome.to_string(),
        };
        sim.show_outcome(&text)?;
    }
    let sumo_version = sim.sumo_version().to_string();
    sim.close()?;
    Ok(EpisodeReport {
        result,
        sumo_version,
        seed,
        wall_s: started.elapsed().as_secs_f64(),
    })
}
