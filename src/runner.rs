//! One episode of a scenario, end to end with the real SUMO: draw the queue,
//! write the route file, start libsumo, build the policy, run the loop.

use crate::episode::{run_episode, EpisodeResult, EpisodeSetup, StepObserver};
use crate::planner::decisions::DecisionSink;
use crate::planner::GameTreePlanner;
use crate::policy::gap_acceptance::GapAcceptance;
use crate::policy::EgoPolicy;
use crate::scenario::{PolicyKind, Scenario, TrafficModelKind};
use crate::seeds;
use crate::simulator::SimError;
use crate::sumo::routes::{route_xml, EgoDeparture};
use crate::sumo::{LibsumoSimulator, SumoOptions};
use crate::traffic::queue::{build_queue, QueuedCar};
use crate::traffic::rear_car::{ThresholdSource, ThresholdTraffic, TrafficModel};
use std::path::PathBuf;
use std::time::Instant;

/// Per-run options that are not part of the scenario.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Where SUMO writes FCD output.
    pub fcd_output: Option<PathBuf>,
    /// Radius of the observation around the ego, m (default: sensing range + 3 car lengths).
    pub observe_range_m: Option<f64>,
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

/// The initial target-lane queue of `scenario` under `seed`.
pub fn traffic_queue(scenario: &Scenario, seed: u64) -> Vec<QueuedCar> {
    let net = &scenario.network;
    let t = &scenario.traffic;
    let margin = scenario.sensing_range_m + 2.0 * t.car_length_m;
    let front = net.ego_lane_end_s_m + margin;
    let back = net.ego_lane_start_s_m - t.speed_mps * scenario.timeout_s - margin;
    build_queue(t, front, back, &mut seeds::stream(seed, "traffic"))
}

/// The route file of `scenario` under `seed`.
pub fn routes_for(scenario: &Scenario, seed: u64) -> String {
    let ego = EgoDeparture {
        front_pos_m: scenario.ego.start_offset_m + scenario.ego.length_m,
        speed_mps: scenario.traffic.speed_mps,
        length_m: scenario.ego.length_m,
        width_m: scenario.ego.width_m,
    };
    route_xml(
        &scenario.network,
        &scenario.traffic,
        &traffic_queue(scenario, seed),
        &ego,
    )
}

/// The scenario's own policy.
pub fn make_policy(scenario: &Scenario) -> Box<dyn EgoPolicy> {
    make_policy_logging(scenario, Box::new(()))
}

/// The scenario's own policy; a planner records its decisions into `sink`.
pub fn make_policy_logging(scenario: &Scenario, sink: Box<dyn DecisionSink>) -> Box<dyn EgoPolicy> {
    match scenario.policy {
        PolicyKind::GapAcceptance => Box::new(GapAcceptance::new(scenario.gap_acceptance, scenario.ego.bicycle())),
        PolicyKind::GameTree => Box::new(GameTreePlanner::new(
            scenario.planner.clone(),
            scenario.depth,
            scenario.ego.bicycle(),
            scenario.step_s,
            sink,
        )),
    }
}

/// The threshold model of `scenario` under `seed`, thresholds from each car's own stream.
pub fn threshold_traffic(scenario: &Scenario, seed: u64) -> ThresholdTraffic {
    let source = ThresholdSource::PerCar {
        seed,
        params: scenario.threshold,
    };
    ThresholdTraffic::new(scenario.threshold, source, &traffic_queue(scenario, seed))
}

/// The scenario's own traffic model.
pub fn make_traffic(scenario: &Scenario, seed: u64) -> Box<dyn TrafficModel> {
    match scenario.traffic.model {
        TrafficModelKind::Threshold => Box::new(threshold_traffic(scenario, seed)),
        TrafficModelKind::Idm => Box::new(()),
    }
}

/// Starts SUMO for `scenario` under `seed`.
pub fn start_sumo(scenario: &Scenario, seed: u64, opts: &RunOptions) -> Result<LibsumoSimulator, SimError> {
    LibsumoSimulator::start(
        SumoOptions {
            sumocfg: scenario.sumocfg.clone(),
            step_s: scenario.step_s,
            seed: seeds::sumo_seed(seed),
            fcd_output: opts.fcd_output.clone(),
            observe_range_m: opts
                .observe_range_m
                .unwrap_or(scenario.sensing_range_m + 3.0 * scenario.traffic.car_length_m),
            ego_length_m: scenario.ego.length_m,
            car_length_m: scenario.traffic.car_length_m,
        },
        &routes_for(scenario, seed),
    )
}

/// Runs one episode of `scenario` with `seed`, driven by `policy`.
pub fn run_in_sumo(
    scenario: &Scenario,
    seed: u64,
    opts: &RunOptions,
    policy: &mut dyn EgoPolicy,
    traffic: &mut dyn TrafficModel,
    observer: &mut dyn StepObserver,
) -> Result<EpisodeReport, SimError> {
    let started = Instant::now();
    let mut sim = start_sumo(scenario, seed, opts)?;
    let setup = EpisodeSetup::from_scenario(scenario);
    let result = run_episode(&mut sim, policy, traffic, &setup, observer)?;
    let sumo_version = sim.sumo_version().to_string();
    sim.close()?;
    Ok(EpisodeReport {
        result,
        sumo_version,
        seed,
        wall_s: started.elapsed().as_secs_f64(),
    })
}
