//! The scenario file as written: serde structs that refuse unknown keys. Every
//! field has the default from `shared/design/PLANNER.md`, so a scenario names
//! only what it changes. Ranges are checked later, in `validate`.

use crate::planner::params::PlannerParams;
use crate::policy::gap_acceptance::GapAcceptanceParams;
use crate::policy::PolicyKind;
use crate::traffic::queue::TrafficSpec;
use crate::traffic::threshold::ThresholdParams;
use crate::vehicle::bicycle::BicycleParams;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Top level of a scenario TOML file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RawScenario {
    /// Name written into every CSV row; defaults to the file stem.
    pub name: Option<String>,
    /// Master seed; split into named streams (traffic, cars, planner, SUMO).
    pub seed: u64,
    /// Ego policy.
    pub policy: PolicyKind,
    /// Planner tree depth (1..=3); recorded for every policy.
    pub depth: u32,
    /// Episode timeout, s.
    pub timeout_s: f64,
    /// Simulation and control step, s.
    pub step_s: f64,
    /// Range within which the ego sees target-lane cars, m (centre to centre along s).
    pub sensing_range_m: f64,
    /// Length of the merge zone the network must have, m.
    pub merge_zone_m: f64,
    /// `[network]`: the SUMO files and lanes.
    pub network: NetworkSpec,
    /// `[traffic]`: the target-lane queue.
    pub traffic: TrafficSpec,
    /// `[ego]`: body and bicycle limits.
    pub ego: EgoSpec,
    /// `[gap_acceptance]`: the baseline policy.
    pub gap_acceptance: GapAcceptanceParams,
    /// `[threshold]`: the stochastic threshold traffic model.
    pub threshold: ThresholdParams,
    /// `[planner]`: the game-tree planner.
    pub planner: PlannerParams,
    /// `[sumo_lc]`: the SUMO-driven ego of the `sumo-*` baselines.
    pub sumo_lc: SumoLcSpec,
}

impl Default for RawScenario {
    fn default() -> Self {
        Self {
            name: None,
            seed: 1,
            policy: PolicyKind::GapAcceptance,
            depth: 2,
            timeout_s: 120.0,
            step_s: 0.1,
            sensing_range_m: 50.0,
            merge_zone_m: 200.0,
            network: NetworkSpec::default(),
            traffic: TrafficSpec::default(),
            ego: EgoSpec::default(),
            gap_acceptance: GapAcceptanceParams::default(),
            threshold: ThresholdParams::default(),
            planner: PlannerParams::default(),
            sumo_lc: SumoLcSpec::default(),
        }
    }
}

/// `[network]`: which SUMO files and lanes make the merge.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct NetworkSpec {
    /// SUMO configuration naming the `.net.xml`, relative to the scenario file.
    pub sumocfg: PathBuf,
    /// Lane id of the ego lane (it must end at the end of the merge zone).
    pub ego_lane: String,
    /// Lane id of the target lane beside it (it must continue).
    pub target_lane: String,
}

impl Default for NetworkSpec {
    fn default() -> Self {
        Self {
            sumocfg: PathBuf::from("../sumo_nets/merge/merge.sumocfg"),
            ego_lane: "merge_0".into(),
            target_lane: "merge_1".into(),
        }
    }
}

/// `[ego]`: body and kinematic bicycle limits.
#[derive(Debug, Clone, Copy, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct EgoSpec {
    /// Body length, m.
    pub length_m: f64,
    /// Body width, m.
    pub width_m: f64,
    /// Centre of gravity to front axle, m.
    pub lf_m: f64,
    /// Centre of gravity to rear axle, m.
    pub lr_m: f64,
    /// Largest acceleration, m/s².
    pub max_accel_mps2: f64,
    /// Largest braking deceleration (positive), m/s².
    pub max_brake_mps2: f64,
    /// Largest front-wheel steering angle, rad.
    pub max_steer_rad: f64,
    /// Largest steering rate, rad/s.
    pub max_steer_rate_radps: f64,
    /// Largest speed, m/s.
    pub max_speed_mps: f64,
    /// Distance of the ego's rear bumper from the start of the merge zone at t = 0, m.
    pub start_offset_m: f64,
}

impl Default for EgoSpec {
    fn default() -> Self {
        Self {
            length_m: 4.8,
            width_m: 1.9,
            lf_m: 1.4,
            lr_m: 1.4,
            max_accel_mps2: 2.0,
            max_brake_mps2: 6.0,
            max_steer_rad: 0.5,
            max_steer_rate_radps: 0.8,
            max_speed_mps: 15.0,
            start_offset_m: 0.0,
        }
    }
}

impl EgoSpec {
    /// The kinematic bicycle limits of this ego.
    pub fn bicycle(&self) -> BicycleParams {
        BicycleParams {
            lf_m: self.lf_m,
            lr_m: self.lr_m,
            max_accel_mps2: self.max_accel_mps2,
            max_brake_mps2: self.max_brake_mps2,
            max_steer_rad: self.max_steer_rad,
            max_steer_rate_radps: self.max_steer_rate_radps,
            max_speed_mps: self.max_speed_mps,
        }
    }
}

/// `[sumo_lc]`: the SUMO-driven ego of the `sumo-lc2013` / `sumo-sl2015`
/// baselines, given to SUMO as vehicle-type attributes (SUMO's meanings).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct SumoLcSpec {
    /// `lcAssertive`: willingness to accept smaller gaps (> 0; larger is bolder).
    pub lc_assertive: f64,
    /// `lcCooperative`: willingness to cooperate (−1 … 1).
    pub lc_cooperative: f64,
    /// `lcImpatience`: how fast gap acceptance grows while standing (−1 … 1).
    pub lc_impatience: f64,
    /// `lcStrategic`: eagerness for strategic changes (−1 disables them).
    pub lc_strategic: f64,
    /// `lcSpeedGain`: eagerness for speed-gain changes.
    pub lc_speed_gain: f64,
    /// `--lateral-resolution` for `sumo-sl2015`, m (SL2015 needs the sublane model).
    pub lateral_resolution_m: f64,
}

impl Default for SumoLcSpec {
    fn default() -> Self {
        Self {
            lc_assertive: 1.0,
            lc_cooperative: 1.0,
            lc_impatience: 0.0,
            lc_strategic: 1.0,
            lc_speed_gain: 1.0,
            lateral_resolution_m: 0.25,
        }
    }
}
