//! Scenario files: TOML → validated [`Scenario`], in two phases. `parse` turns
//! text into the raw structs (unknown keys refused); `validate` checks ranges,
//! resolves paths relative to the file and loads the network it names.

mod error;
mod raw;

pub use crate::policy::variant::PolicyKind;
use crate::policy::variant::PolicyVariant;
pub use crate::traffic::queue::TrafficSpec;
pub use crate::traffic::TrafficModelKind;
pub use error::ScenarioError;
pub use raw::{EgoSpec, NetworkSpec, RawScenario, SumoLcSpec};

use crate::network::{net_file_of_config, MergeNetwork};
use crate::planner::params::PlannerParams;
use crate::policy::gap_acceptance::GapAcceptanceParams;
use crate::traffic::queue::traffic_idm;
use crate::traffic::threshold::ThresholdParams;
use crate::vehicle::idm;
use std::path::{Path, PathBuf};

/// A validated scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file it came from.
    pub file: PathBuf,
    /// Name (the file stem unless given).
    pub name: String,
    /// Master seed.
    pub seed: u64,
    /// Ego policy.
    pub policy: PolicyKind,
    /// Planner depth (recorded for every policy).
    pub depth: u32,
    /// Timeout, s.
    pub timeout_s: f64,
    /// Step, s.
    pub step_s: f64,
    /// Sensing range, m.
    pub sensing_range_m: f64,
    /// Merge zone length, m (equal to the network's).
    pub merge_zone_m: f64,
    /// The SUMO configuration, resolved.
    pub sumocfg: PathBuf,
    /// The checked network.
    pub network: MergeNetwork,
    /// Target-lane traffic.
    pub traffic: TrafficSpec,
    /// The ego.
    pub ego: EgoSpec,
    /// Gap-acceptance parameters.
    pub gap_acceptance: GapAcceptanceParams,
    /// Threshold traffic model parameters.
    pub threshold: ThresholdParams,
    /// Planner parameters.
    pub planner: PlannerParams,
    /// SUMO's own lane changing, for the `sumo-*` policies.
    pub sumo_lc: SumoLcSpec,
}

impl Scenario {
    /// This scenario with the policy, interaction mode and depth of a batch job
    /// (the interaction mode only for the planner), checked again.
    pub fn with_variant(&self, variant: PolicyVariant, depth: u32) -> Result<Scenario, ScenarioError> {
        if !(1..=3).contains(&depth) {
            return Err(ScenarioError::Invalid {
                file: self.file.clone(),
                key: "depth".into(),
                expected: format!("expected 1, 2 or 3, got {depth}"),
            });
        }
        let mut sc = self.clone();
        sc.policy = variant.policy;
        if variant.policy.is_planner() {
            sc.planner.interaction = variant.interaction;
        }
        sc.depth = depth;
        Ok(sc)
    }
}

/// Phase one: text → raw structs. Unknown keys and wrong types are refused.
pub fn parse(file: &Path, text: &str) -> Result<RawScenario, ScenarioError> {
    toml::from_str(text).map_err(|e| ScenarioError::from_toml(file.to_path_buf(), text, &e))
}

/// Reads, parses and validates a scenario file.
pub fn load(file: &Path) -> Result<Scenario, ScenarioError> {
    let text = std::fs::read_to_string(file).map_err(|source| ScenarioError::Unreadable {
        file: file.to_path_buf(),
        source,
    })?;
    validate(file, parse(file, &text)?)
}

struct Checker<'a> {
    file: &'a Path,
}

impl Checker<'_> {
    fn fail(&self, key: &str, expected: String) -> ScenarioError {
        ScenarioError::Invalid {
            file: self.file.to_path_buf(),
            key: key.to_string(),
            expected,
        }
    }

    /// `lo < v <= hi` (with `lo` exclusive when `open_lo`).
    fn range(&self, key: &str, v: f64, lo: f64, hi: f64, open_lo: bool) -> Result<(), ScenarioError> {
        let ok = v.is_finite() && (if open_lo { v > lo } else { v >= lo }) && v <= hi;
        if ok {
            Ok(())
        } else {
            let bracket = if open_lo { "(" } else { "[" };
            Err(self.fail(key, format!("expected a value in {bracket}{lo}, {hi}], got {v}")))
        }
    }

    fn positive(&self, key: &str, v: f64) -> Result<(), ScenarioError> {
        self.range(key, v, 0.0, f64::MAX, true)
    }
}

/// Phase two: ranges, paths relative to `file`, and the network.
pub fn validate(file: &Path, raw: RawScenario) -> Result<Scenario, ScenarioError> {
    let c = Checker { file };
    let policy = raw.policy;
    if !(1..=3).contains(&raw.depth) {
        return Err(c.fail("depth", format!("expected 1, 2 or 3, got {}", raw.depth)));
    }
    c.positive("timeout_s", raw.timeout_s)?;
    c.range("step_s", raw.step_s, 0.0, 1.0, true)?;
    if raw.timeout_s < raw.step_s {
        return Err(c.fail(
            "timeout_s",
            format!("expected at least one step ({} s), got {}", raw.step_s, raw.timeout_s),
        ));
    }
    c.range("sensing_range_m", raw.sensing_range_m, 5.0, 500.0, false)?;
    c.positive("merge_zone_m", raw.merge_zone_m)?;

    let t = &raw.traffic;
    c.positive("traffic.gap_mean_m", t.gap_mean_m)?;
    c.range("traffic.gap_noise_m", t.gap_noise_m, 0.0, f64::MAX, false)?;
    if t.gap_noise_m >= t.gap_mean_m {
        return Err(c.fail(
            "traffic.gap_noise_m",
            format!(
                "expected noise below the mean gap {} m, got {}",
                t.gap_mean_m, t.gap_noise_m
            ),
        ));
    }
    c.positive("traffic.speed_mps", t.speed_mps)?;
    if t.desired_speed_mps <= t.speed_mps {
        return Err(c.fail(
            "traffic.desired_speed_mps",
            format!(
                "expected more than traffic.speed_mps = {}, got {}",
                t.speed_mps, t.desired_speed_mps
            ),
        ));
    }
    c.range("traffic.car_length_m", t.car_length_m, 1.0, 20.0, false)?;
    c.range("traffic.car_width_m", t.car_width_m, 0.5, 3.5, false)?;
    c.range("traffic.idm_min_gap_m", t.idm_min_gap_m, 0.0, 10.0, false)?;
    c.positive("traffic.idm_accel_mps2", t.idm_accel_mps2)?;
    c.positive("traffic.idm_decel_mps2", t.idm_decel_mps2)?;
    c.range("traffic.idm_delta", t.idm_delta, 1.0, 10.0, false)?;
    let smallest_gap = t.gap_mean_m - t.gap_noise_m;
    if idm::equilibrium_headway_s(&traffic_idm(t, t.desired_speed_mps, 1.0), t.speed_mps, smallest_gap).is_none() {
        return Err(c.fail(
            "traffic.idm_min_gap_m",
            format!(
                "expected a minimum gap the smallest traffic gap ({smallest_gap} m) can hold at {} m/s, got {}",
                t.speed_mps, t.idm_min_gap_m
            ),
        ));
    }

    let e = &raw.ego;
    c.range("ego.length_m", e.length_m, 1.0, 20.0, false)?;
    c.range("ego.width_m", e.width_m, 0.5, 3.5, false)?;
    c.positive("ego.lf_m", e.lf_m)?;
    c.positive("ego.lr_m", e.lr_m)?;
    c.positive("ego.max_accel_mps2", e.max_accel_mps2)?;
    c.positive("ego.max_brake_mps2", e.max_brake_mps2)?;
    c.range("ego.max_steer_rad", e.max_steer_rad, 0.0, 1.2, true)?;
    c.positive("ego.max_steer_rate_radps", e.max_steer_rate_radps)?;
    if e.max_speed_mps < t.speed_mps {
        return Err(c.fail(
            "ego.max_speed_mps",
            format!(
                "expected at least traffic.speed_mps = {}, got {}",
                t.speed_mps, e.max_speed_mps
            ),
        ));
    }
    c.range(
        "ego.start_offset_m",
        e.start_offset_m,
        0.0,
        raw.merge_zone_m / 2.0,
        false,
    )?;

    let g = &raw.gap_acceptance;
    c.range("gap_acceptance.front_margin_m", g.front_margin_m, 0.0, 50.0, false)?;
    c.range("gap_acceptance.rear_margin_m", g.rear_margin_m, 0.0, 50.0, false)?;
    c.range("gap_acceptance.stop_margin_m", g.stop_margin_m, 0.0, 50.0, false)?;

    let th = &raw.threshold;
    for (lo_key, lo, hi_key, hi) in [
        (
            "threshold.reaction_min_m",
            th.reaction_min_m,
            "threshold.reaction_max_m",
            th.reaction_max_m,
        ),
        (
            "threshold.yield_min_m",
            th.yield_min_m,
            "threshold.yield_max_m",
            th.yield_max_m,
        ),
    ] {
        c.range(lo_key, lo, -3.7, 3.7, false)?;
        c.range(hi_key, hi, -3.7, 3.7, false)?;
        if lo > hi {
            return Err(c.fail(lo_key, format!("expected at most {hi_key} = {hi}, got {lo}")));
        }
    }
    c.range("threshold.block_min_gap_m", th.block_min_gap_m, 0.0, 10.0, false)?;
    c.positive("threshold.block_time_headway_s", th.block_time_headway_s)?;
    c.positive("threshold.block_accel_mps2", th.block_accel_mps2)?;
    c.range("threshold.yield_min_gap_m", th.yield_min_gap_m, 0.0, 10.0, false)?;
    c.positive("threshold.max_decel_mps2", th.max_decel_mps2)?;

    validate_planner(&c, &raw.planner, raw.step_s)?;
    let lc = &raw.sumo_lc;
    c.positive("sumo_lc.lc_assertive", lc.lc_assertive)?;
    c.range("sumo_lc.lc_cooperative", lc.lc_cooperative, -1.0, 1.0, false)?;
    c.range("sumo_lc.lc_impatience", lc.lc_impatience, -1.0, 1.0, false)?;
    c.range("sumo_lc.lc_strategic", lc.lc_strategic, -1.0, 100.0, false)?;
    c.range("sumo_lc.lc_speed_gain", lc.lc_speed_gain, 0.0, 100.0, false)?;
    c.range("sumo_lc.lateral_resolution_m", lc.lateral_resolution_m, 0.0, 3.7, true)?;

    let base = file.parent().unwrap_or(Path::new("."));
    let sumocfg = base.join(&raw.network.sumocfg);
    let net_err = |source| ScenarioError::Network {
        file: file.to_path_buf(),
        source,
    };
    let net_file = net_file_of_config(&sumocfg).map_err(net_err)?;
    let network = MergeNetwork::load(&net_file, &raw.network.ego_lane, &raw.network.target_lane).map_err(net_err)?;
    if (network.merge_zone_m() - raw.merge_zone_m).abs() > 0.5 {
        return Err(c.fail(
            "merge_zone_m",
            format!(
                "expected the network's merge zone of {:.1} m ({}), got {}",
                network.merge_zone_m(),
                net_file.display(),
                raw.merge_zone_m
            ),
        ));
    }
    // Traffic must cover the zone for the whole episode: the network must be long
    // enough upstream and downstream for the queue to travel for timeout_s.
    let travel = t.speed_mps * raw.timeout_s;
    let need_up = travel + raw.sensing_range_m + 2.0 * t.car_length_m - network.ego_lane_start_s_m;
    let have_up = -network.frame.start_s_m();
    if have_up < need_up {
        return Err(c.fail(
            "timeout_s",
            format!(
                "expected the network to hold traffic for the whole episode: {} needs {need_up:.0} m of target lane upstream of the zone at traffic.speed_mps = {}, has {have_up:.0} m",
                net_file.display(), t.speed_mps
            ),
        ));
    }
    let need_down = travel + raw.sensing_range_m + 2.0 * t.car_length_m;
    let have_down = network.frame.end_s_m() - network.ego_lane_end_s_m;
    if have_down < need_down {
        return Err(c.fail(
            "timeout_s",
            format!(
                "expected the network to hold traffic for the whole episode: {} needs {need_down:.0} m of target lane after the zone at traffic.speed_mps = {}, has {have_down:.0} m",
                net_file.display(), t.speed_mps
            ),
        ));
    }

    let name = raw.name.clone().unwrap_or_else(|| {
        file.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    });
    Ok(Scenario {
        file: file.to_path_buf(),
        name,
        seed: raw.seed,
        policy,
        depth: raw.depth,
        timeout_s: raw.timeout_s,
        step_s: raw.step_s,
        sensing_range_m: raw.sensing_range_m,
        merge_zone_m: raw.merge_zone_m,
        sumocfg,
        network,
        traffic: raw.traffic,
        ego: raw.ego,
        gap_acceptance: raw.gap_acceptance,
        threshold: raw.threshold,
        planner: raw.planner,
        sumo_lc: raw.sumo_lc,
    })
}

fn validate_planner(c: &Checker, p: &PlannerParams, step_s: f64) -> Result<(), ScenarioError> {
    c.range("planner.replan_period_s", p.replan_period_s, step_s, 10.0, false)?;
    c.range("planner.horizon_s", p.horizon_s, step_s, 10.0, false)?;
    c.range(
        "planner.time_to_reaction_s",
        p.time_to_reaction_s,
        0.0,
        p.horizon_s,
        false,
    )?;
    c.positive("planner.distance_sigma_m", p.distance_sigma_m)?;
    c.range("planner.ahead_penalty_m", p.ahead_penalty_m, 0.0, 100.0, false)?;
    c.positive("planner.gap_steepness_per_m", p.gap_steepness_per_m)?;
    c.range("planner.merge_prior", p.merge_prior, 0.0, 1.0, true)?;
    c.range("planner.initial_belief", p.initial_belief, 0.0, 1.0, false)?;
    c.positive("planner.success_reward", p.success_reward)?;
    c.range("planner.discount", p.discount, 0.0, 1.0, false)?;
    c.positive("planner.continuity_scale_mps2", p.continuity_scale_mps2)?;
    c.range(
        "planner.min_intention_probability",
        p.min_intention_probability,
        0.0,
        1.0,
        false,
    )?;
    c.range("planner.belief_alpha", p.belief_alpha, 0.0, 1.0, false)?;
    c.range("planner.observe_accel_mps2", p.observe_accel_mps2, 0.0, 10.0, false)?;
    c.range("planner.observe_gap_m", p.observe_gap_m, 0.0, 10.0, false)?;
    if p.intentions.is_empty() {
        return Err(c.fail("planner.intentions", "expected at least one ego intention".into()));
    }
    for (i, e) in p.intentions.iter().enumerate() {
        c.range(
            &format!("planner.intentions[{i}].lateral_d_m"),
            e.lateral_d_m,
            -5.0,
            5.0,
            false,
        )?;
        c.range(
            &format!("planner.intentions[{i}].position_gain_per_s2"),
            e.position_gain_per_s2,
            0.0,
            10.0,
            false,
        )?;
        c.range(
            &format!("planner.intentions[{i}].speed_gain_per_s"),
            e.speed_gain_per_s,
            0.0,
            10.0,
            false,
        )?;
    }
    c.positive("planner.fallback_decel_mps2", p.fallback_decel_mps2)?;
    c.range("planner.safety_margin_m", p.safety_margin_m, 0.0, 5.0, false)?;
    c.positive("planner.risk_scale_m", p.risk_scale_m)?;
    for (i, w) in p.weights.iter().enumerate() {
        c.range(&format!("planner.weights[{i}]"), *w, 0.0, 100.0, false)?;
    }
    c.range("planner.stop_margin_m", p.stop_margin_m, 0.0, 100.0, false)?;
    let idm = &p.prediction_idm;
    c.positive("planner.prediction_idm.desired_speed_mps", idm.desired_speed_mps)?;
    c.positive("planner.prediction_idm.time_headway_s", idm.time_headway_s)?;
    c.range("planner.prediction_idm.min_gap_m", idm.min_gap_m, 0.0, 10.0, false)?;
    c.positive("planner.prediction_idm.max_accel_mps2", idm.max_accel_mps2)?;
    c.positive("planner.prediction_idm.comfort_decel_mps2", idm.comfort_decel_mps2)?;
    c.range("planner.prediction_idm.delta", idm.delta, 1.0, 10.0, false)?;
    Ok(())
}
