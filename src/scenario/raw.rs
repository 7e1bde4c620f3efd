//! The scenario file as written: serde structs that refuse unknown keys. Every
//! field has the default from `shared/design/PLANNER.md`, so a scenario names
//! only what it changes. Ranges are checked later, in `validate`.

use crate::checks::{in_range, in_range_above, positive, ParamError};
use crate::planner::params::PlannerParams;
use crate::policy::gap_acceptance::GapAcceptanceParams;
use crate::scenario::sensing::SensingRange;
use crate::scenario::PolicyKind;
use crate::traffic::cidm::CidmParams;
use crate::traffic::queue::TrafficSpec;
use crate::traffic::threshold::ThresholdParams;

fn is_default_cidm(p: &CidmParams) -> bool {
    *p == CidmParams::default()
}
use crate::vehicle::bicycle::BicycleParams;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Top level of a scenario TOML file.
#[derive(Debug, Clone, Deserialize, Serialize)]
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
    /// Range within which the ego sees target-lane cars, m (centre to centre
    /// along s), or `auto` (`scenario::sensing`).
    pub sensing_range_m: SensingRange,
    /// Length of the merge zone the network must have, m (absent: the
    /// network's, to 0.1 m).
    pub merge_zone_m: Option<f64>,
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
    /// `[planner]`: the game-tree planner (in the fingerprint as one flat
    /// table: `planner::params::fingerprint`).
    #[serde(serialize_with = "crate::planner::params::fingerprint::serialize_flat")]
    pub planner: PlannerParams,
    /// `[sumo_lc]`: the SUMO-driven ego of the `sumo-*` baselines.
    pub sumo_lc: SumoLcSpec,
    /// `[cidm]`: the cooperation of C-IDM (`traffic.model = "c-idm"`); left out
    /// of the fingerprint at its defaults.
    #[serde(skip_serializing_if = "is_default_cidm")]
    pub cidm: CidmParams,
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
            sensing_range_m: SensingRange::Auto,
            merge_zone_m: None,
            network: NetworkSpec::default(),
            traffic: TrafficSpec::default(),
            ego: EgoSpec::default(),
            gap_acceptance: GapAcceptanceParams::default(),
            threshold: ThresholdParams::default(),
            planner: PlannerParams::default(),
            sumo_lc: SumoLcSpec::default(),
            cidm: CidmParams::default(),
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
    /// Without it: found on `ego.route`, else `merge_0`.
    pub ego_lane: Option<String>,
    /// Lane id of the target lane beside it (it must continue). Without it:
    /// found on `ego.route`, else `merge_1`.
    pub target_lane: Option<String>,
}

/// The ego lane without `network.ego_lane` or `ego.route`.
pub const DEFAULT_EGO_LANE: &str = "merge_0";
/// The target lane without `network.target_lane` or `ego.route`.
pub const DEFAULT_TARGET_LANE: &str = "merge_1";

impl Default for NetworkSpec {
    fn default() -> Self {
        Self {
            sumocfg: PathBuf::from("../sumo_nets/merge/merge.sumocfg"),
            ego_lane: None,
            target_lane: None,
        }
    }
}

/// `[ego]`: body, start and kinematic bicycle limits (the bicycle's keys sit
/// in the same table).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct EgoSpec {
    /// Body length, m.
    pub length_m: f64,
    /// Body width, m.
    pub width_m: f64,
    /// Distance of the ego's rear bumper from the start of the merge zone at t = 0, m.
    pub start_offset_m: f64,
    /// Edges the ego drives, from where it departs (e.g. an on-ramp) into the
    /// merge (empty: it starts on the ego lane, `start_offset_m` into the zone).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub route: Vec<String>,
    /// With `route`: the ego's front bumper on the route's first lane at t = 0,
    /// m from that lane's start (SUMO's `departPos`; default: the ego's length).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub depart_pos_m: Option<f64>,
    /// With `route`: the ego's speed at t = 0, m/s (default: `traffic.speed_mps`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub depart_speed_mps: Option<f64>,
    /// Geometry and input limits of the kinematic bicycle.
    #[serde(flatten)]
    pub bicycle: BicycleParams,
}

impl Default for EgoSpec {
    fn default() -> Self {
        Self {
            length_m: 4.8,
            width_m: 1.9,
            start_offset_m: 0.0,
            route: Vec::new(),
            depart_pos_m: None,
            depart_speed_mps: None,
            bicycle: BicycleParams::default(),
        }
    }
}

impl EgoSpec {
    /// Checks every key of `[ego]` but the start offset, which depends on the zone.
    pub fn validate(&self) -> Result<(), ParamError> {
        in_range("length_m", self.length_m, 1.0, 20.0)?;
        in_range("width_m", self.width_m, 0.5, 3.5)?;
        self.bicycle.validate()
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
    /// `--lanechange.duration` for `sumo-lc2013`, s: how long its lane change
    /// takes (SUMO's continuous lane change). 0 is SUMO's default, a change
    /// within one step. Left out of the fingerprint at 0, so that the
    /// scenarios from before the key keep their `config`.
    #[serde(skip_serializing_if = "is_zero")]
    pub lane_change_duration_s: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

impl SumoLcSpec {
    /// Checks every key of `[sumo_lc]`.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("lc_assertive", self.lc_assertive)?;
        in_range("lc_cooperative", self.lc_cooperative, -1.0, 1.0)?;
        in_range("lc_impatience", self.lc_impatience, -1.0, 1.0)?;
        in_range("lc_strategic", self.lc_strategic, -1.0, 100.0)?;
        in_range("lc_speed_gain", self.lc_speed_gain, 0.0, 100.0)?;
        in_range_above("lateral_resolution_m", self.lateral_resolution_m, 0.0, 3.7)?;
        in_range("lane_change_duration_s", self.lane_change_duration_s, 0.0, 20.0)
    }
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
            lane_change_duration_s: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ego_table_holds_the_bicycle_keys_and_refuses_unknown_ones() {
        let raw: RawScenario = toml::from_str("[ego]\nlength_m = 4.0\nlf_m = 1.1\n").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((raw.ego.length_m, raw.ego.bicycle.lf_m), (4.0, 1.1));
        assert_eq!(raw.ego.bicycle.lr_m, BicycleParams::default().lr_m);
        let bad = toml::from_str::<RawScenario>("[ego]\nlength_m = 4.0\nwheels = 3\n");
        assert!(bad.is_err_and(|e| e.to_string().contains("wheels")));
    }

    #[test]
    fn a_lane_change_in_one_step_is_left_out_of_the_fingerprints_keys() {
        let keys = |s: &SumoLcSpec| serde_json::to_string(s).unwrap_or_default();
        let default = SumoLcSpec::default();
        assert!(!keys(&default).contains("lane_change_duration_s"));
        let over_2_s = SumoLcSpec {
            lane_change_duration_s: 2.0,
            ..default
        };
        assert!(keys(&over_2_s).contains("\"lane_change_duration_s\":2.0"));
        assert_eq!(serde_json::from_str::<SumoLcSpec>(&keys(&default)).ok(), Some(default));
    }
}
