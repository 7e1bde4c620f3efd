//! One CSV row per episode. Columns are documented in docs/reference.md; wall-clock
//! columns are named `wall_*` and are the only ones that differ between two
//! runs of the same scenario and seed.

use crate::episode::{median, Outcome};
use crate::planner::params::InteractionMode;
use crate::runner::EpisodeReport;
use crate::scenario::Scenario;
use crate::scenario::{PolicyKind, PolicyVariant};
use crate::stats::percentile;
use crate::traffic::TrafficModelKind;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// An episode's name in file names: scenario, case, policy, depth and seed,
/// with anything but letters, digits, '.', '-' and '=' made '_'
/// (`env1-regime=paper_speed=1.0-game-tree_joint-d2-seed40001`).
pub fn episode_stem(scenario: &str, case: &str, policy: PolicyVariant, depth: u32, seed: u64) -> String {
    let case = if case.is_empty() {
        String::new()
    } else {
        format!("-{case}")
    };
    format!("{scenario}{case}-{policy}-d{depth}-seed{seed}")
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || ".-=".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// What a batch writes into an episode's row beside what the episode gives:
/// its `[[vary]]` case, seed set and configuration fingerprint.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BatchLabel {
    /// The case label (`regime=paper speed=1`).
    pub case: String,
    /// The seed set.
    pub seed_set: String,
    /// The job's configuration fingerprint.
    pub config: String,
}

/// A row of the episode CSV.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRow {
    /// Scenario name.
    pub scenario: String,
    /// The batch's `[[vary]]` case (`speed=1 regime=yield`; empty otherwise).
    #[serde(default)]
    pub case: String,
    /// Seed set of a batch (empty for a single run).
    pub seed_set: String,
    /// Master seed.
    pub seed: u64,
    /// Policy.
    pub policy: PolicyKind,
    /// Planner depth.
    pub depth: u32,
    /// Planner interaction mode: single, all-gaps, joint (recorded for every policy).
    #[serde(deserialize_with = "interaction_or_single")]
    pub interaction: InteractionMode,
    /// Configured mean gap of the built-in queue, m (empty with SUMO's own
    /// demand, `traffic.source = "routes"`, where the queue does not exist).
    #[serde(default)]
    pub gap_mean_m: Option<f64>,
    /// Configured gap noise half-width of the built-in queue, m (empty like `gap_mean_m`).
    #[serde(default)]
    pub gap_noise_m: Option<f64>,
    /// Traffic speed, m/s.
    pub traffic_speed_mps: f64,
    /// What drives the rear car: threshold | idm.
    pub traffic_model: TrafficModelKind,
    /// Range of the reaction threshold ρ, m (`min:max`).
    pub reaction_range_m: String,
    /// Range of the yield threshold η, m (`min:max`).
    pub yield_range_m: String,
    /// Block-mode IDM `s0`, m / `T`, s / `a_max`, m/s² (`s0:T:a`).
    pub block_idm: String,
    /// merged | collision | off_road | timeout | error.
    pub outcome: Outcome,
    /// Merge time, s (empty unless merged; written to 0.1 s, the step).
    #[serde(with = "decimals_1")]
    pub merge_time_s: Option<f64>,
    /// Smallest ego–car box distance, m (empty if no car was ever observed; written to 1 mm).
    #[serde(with = "decimals_3")]
    pub min_distance_m: Option<f64>,
    /// Own-check contacts.
    pub collisions_own: u32,
    /// SUMO-reported collisions involving the ego.
    pub collisions_sumo: u32,
    /// Steps simulated.
    pub sim_steps: u64,
    /// Longest stall, s: the ego standing still across the marking while its
    /// policy falls back with nothing admissible (written to 0.1 s).
    #[serde(with = "decimals_1", default)]
    pub straddle_stall_s: Option<f64>,
    /// Longest stand across the marking, s: the ego standing still with its
    /// body over the marking whatever its policy is doing (written to 0.1 s).
    #[serde(with = "decimals_1", default)]
    pub straddle_stand_s: Option<f64>,
    /// The largest distance of the ego's centre from its route's lanes while
    /// it followed its approach (`ego.route`), m (empty without one; written to 1 mm).
    #[serde(with = "decimals_3", default)]
    pub approach_max_dev_m: Option<f64>,
    /// Minimum time-to-collision between the ego and the nearest target-lane car
    /// ahead or behind once the ego's body reaches over the marking, s (closing
    /// only; empty if never closing). Written to 1 ms like the metrics below.
    #[serde(with = "decimals_3", default)]
    pub min_ttc_s: Option<f64>,
    /// Minimum time headway over the same cars and steps (gap / follower's speed), s.
    #[serde(with = "decimals_3", default)]
    pub min_headway_s: Option<f64>,
    /// Smallest time headway between the ego and the cars ahead and behind it
    /// once its whole body is in the target lane, s.
    #[serde(with = "decimals_3", default)]
    pub merged_headway_s: Option<f64>,
    /// Strongest deceleration of the rear car while the ego merges, m/s².
    #[serde(with = "decimals_3", default)]
    pub rear_max_decel_mps2: Option<f64>,
    /// Strongest deceleration of any target-lane car within the sensing range while the ego merges, m/s².
    #[serde(with = "decimals_3", default)]
    pub traffic_max_decel_mps2: Option<f64>,
    /// Strongest braking the ego imposed on a target-lane car over the episode,
    /// m/s²: its deceleration minus the deceleration its own car-following
    /// model commands in the same state without the ego (0: no car braked for it).
    #[serde(with = "decimals_3", default)]
    pub imposed_max_decel_mps2: Option<f64>,
    /// Seconds the target-lane cars within the sensing range lost against the
    /// traffic's speed without the ego, summed, s (empty where that speed is not
    /// known: a varying queue leader, SUMO's own demand).
    #[serde(with = "decimals_3", default)]
    pub traffic_delay_s: Option<f64>,
    /// Distinct cars that yielded to the ego (the threshold model's Yield).
    #[serde(default)]
    pub cars_yielded: u32,
    /// The ego's largest |jerk|, m/s³.
    #[serde(with = "decimals_3", default)]
    pub ego_max_jerk_mps3: Option<f64>,
    /// The ego's largest |lateral acceleration| (speed × yaw rate), m/s².
    #[serde(with = "decimals_3", default)]
    pub ego_max_lat_accel_mps2: Option<f64>,
    /// SUMO version.
    pub sumo_version: String,
    /// densemerge version.
    pub densemerge_version: String,
    /// Fingerprint of the configuration the row was made with (`Scenario::fingerprint`:
    /// every key, the network and the SUMO configuration); `--resume` keeps only
    /// rows whose fingerprint is the job's.
    pub config: String,
    /// Why the episode failed (outcome `error`); empty otherwise.
    pub error: String,
    /// Wall time of the episode including SUMO start-up, s.
    #[serde(with = "decimals_3")]
    pub wall_episode_s: Option<f64>,
    /// Median wall time of SUMO's step, µs.
    #[serde(with = "decimals_1")]
    pub wall_sumo_step_us: Option<f64>,
    /// Median wall time of the observation, µs.
    #[serde(with = "decimals_1")]
    pub wall_observe_us: Option<f64>,
    /// Median wall time of Rust control per step, µs.
    #[serde(with = "decimals_1")]
    pub wall_control_us: Option<f64>,
    /// The planner's replan time, median and 99th percentile over the episode's replans, µs.
    #[serde(with = "decimals_1", default)]
    pub wall_replan_p50_us: Option<f64>,
    /// See `wall_replan_p50_us`.
    #[serde(with = "decimals_1", default)]
    pub wall_replan_p99_us: Option<f64>,
}

impl EpisodeRow {
    /// Writes the batch's `label` into the row.
    pub fn label_as(&mut self, label: &BatchLabel) {
        self.case = label.case.clone();
        self.seed_set = label.seed_set.clone();
        self.config = label.config.clone();
    }

    /// The episode's name in file names and in `run SPEC --job`: scenario, case,
    /// policy, depth and seed ([`episode_stem`]).
    pub fn stem(&self) -> String {
        episode_stem(&self.scenario, &self.case, self.variant(), self.depth, self.seed)
    }

    /// The name of the cell the row belongs to: the scenario, then its
    /// `[[vary]]` case in brackets if it has one.
    pub fn cell_name(&self) -> String {
        if self.case.is_empty() {
            self.scenario.clone()
        } else {
            format!("{} [{}]", self.scenario, self.case)
        }
    }

    /// The columns that describe `scenario` and `seed`, with an empty result.
    fn describing(scenario: &Scenario, seed: u64) -> Self {
        let th = &scenario.threshold;
        let queue = !scenario.traffic.from_routes();
        Self {
            scenario: scenario.name.clone(),
            seed_set: String::new(),
            seed,
            policy: scenario.policy,
            depth: scenario.depth,
            interaction: scenario.planner.ablation.interaction,
            gap_mean_m: queue.then_some(scenario.traffic.gap_mean_m),
            gap_noise_m: queue.then_some(scenario.traffic.gap_noise_m),
            traffic_speed_mps: scenario.traffic.speed_mps,
            traffic_model: scenario.traffic.model,
            reaction_range_m: format!("{}:{}", th.reaction_min_m, th.reaction_max_m),
            yield_range_m: format!("{}:{}", th.yield_min_m, th.yield_max_m),
            block_idm: format!(
                "{}:{}:{}",
                th.block_min_gap_m, th.block_time_headway_s, th.block_accel_mps2
            ),
            densemerge_version: env!("CARGO_PKG_VERSION").to_string(),
            config: scenario.fingerprint(),
            ..Self::default()
        }
    }

    /// The row of `report` for `scenario`.
    pub fn new(scenario: &Scenario, report: &EpisodeReport) -> Self {
        let r = &report.result;
        Self {
            outcome: r.outcome,
            merge_time_s: r.merge_time_s,
            min_distance_m: r.min_distance_m.is_finite().then_some(r.min_distance_m),
            collisions_own: r.collisions_own,
            collisions_sumo: r.collisions_sim,
            sim_steps: r.sim_steps,
            straddle_stall_s: Some(r.straddle_stall_s),
            straddle_stand_s: Some(r.straddle_stand_s),
            approach_max_dev_m: r.approach_max_dev_m,
            min_ttc_s: r.metrics.min_ttc_s,
            min_headway_s: r.metrics.min_headway_s,
            merged_headway_s: r.metrics.merged_headway_s,
            rear_max_decel_mps2: r.metrics.rear_max_decel_mps2,
            traffic_max_decel_mps2: r.metrics.traffic_max_decel_mps2,
            imposed_max_decel_mps2: r.metrics.imposed_max_decel_mps2,
            traffic_delay_s: r.metrics.traffic_delay_s,
            cars_yielded: r.metrics.cars_yielded,
            ego_max_jerk_mps3: r.metrics.ego_max_jerk_mps3,
            ego_max_lat_accel_mps2: r.metrics.ego_max_lat_accel_mps2,
            sumo_version: report.sumo_version.clone(),
            wall_episode_s: Some(report.wall_s),
            wall_sumo_step_us: Some(median(&r.timings.sim_step_us)),
            wall_observe_us: Some(median(&r.timings.observe_us)),
            wall_control_us: Some(median(&r.timings.control_us)),
            wall_replan_p50_us: percentile(&r.timings.replan_us, 0.5),
            wall_replan_p99_us: percentile(&r.timings.replan_us, 0.99),
            ..Self::describing(scenario, report.seed)
        }
    }

    /// The row of an episode of `scenario` with `seed` that failed with `message`.
    pub fn failed(scenario: &Scenario, seed: u64, message: &str) -> Self {
        Self {
            outcome: Outcome::Error,
            error: message.replace(['\n', '\r'], " "),
            ..Self::describing(scenario, seed)
        }
    }

    /// Whether `other` describes the same job: scenario, case, seed and seed
    /// set, policy, depth, interaction, the traffic's and the threshold
    /// model's configured values, the version and the configuration's
    /// fingerprint (the result columns aside).
    pub fn describes_the_same(&self, other: &EpisodeRow) -> bool {
        fn describe(r: &EpisodeRow) -> String {
            format!(
                "{:?}",
                (
                    (
                        &r.scenario,
                        &r.case,
                        r.seed,
                        &r.seed_set,
                        r.policy,
                        r.depth,
                        r.interaction
                    ),
                    (
                        r.gap_mean_m.map(f64::to_bits),
                        r.gap_noise_m.map(f64::to_bits),
                        r.traffic_speed_mps.to_bits(),
                        r.traffic_model
                    ),
                    (
                        &r.reaction_range_m,
                        &r.yield_range_m,
                        &r.block_idm,
                        &r.densemerge_version,
                        &r.config
                    ),
                )
            )
        }
        describe(self) == describe(other)
    }

    /// The first number column that is not finite (NaN or infinite), with its value.
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        [
            ("gap_mean_m", self.gap_mean_m),
            ("gap_noise_m", self.gap_noise_m),
            ("traffic_speed_mps", Some(self.traffic_speed_mps)),
            ("merge_time_s", self.merge_time_s),
            ("min_distance_m", self.min_distance_m),
            ("wall_episode_s", self.wall_episode_s),
            ("wall_sumo_step_us", self.wall_sumo_step_us),
            ("wall_observe_us", self.wall_observe_us),
            ("wall_control_us", self.wall_control_us),
            ("wall_replan_p50_us", self.wall_replan_p50_us),
            ("wall_replan_p99_us", self.wall_replan_p99_us),
            ("approach_max_dev_m", self.approach_max_dev_m),
            ("min_ttc_s", self.min_ttc_s),
            ("min_headway_s", self.min_headway_s),
            ("rear_max_decel_mps2", self.rear_max_decel_mps2),
            ("traffic_max_decel_mps2", self.traffic_max_decel_mps2),
            ("traffic_delay_s", self.traffic_delay_s),
            ("ego_max_jerk_mps3", self.ego_max_jerk_mps3),
            ("ego_max_lat_accel_mps2", self.ego_max_lat_accel_mps2),
        ]
        .into_iter()
        .find_map(|(column, v)| v.filter(|v| !v.is_finite()).map(|v| (column, v)))
    }

    /// The per-episode metrics, by column name (the report summarises each).
    pub fn metrics(&self) -> [(&'static str, Option<f64>); 10] {
        [
            ("min_ttc_s", self.min_ttc_s),
            ("min_headway_s", self.min_headway_s),
            ("merged_headway_s", self.merged_headway_s),
            ("rear_max_decel_mps2", self.rear_max_decel_mps2),
            ("traffic_max_decel_mps2", self.traffic_max_decel_mps2),
            ("imposed_max_decel_mps2", self.imposed_max_decel_mps2),
            ("traffic_delay_s", self.traffic_delay_s),
            (
                "cars_yielded",
                (self.outcome != Outcome::Error).then_some(f64::from(self.cars_yielded)),
            ),
            ("ego_max_jerk_mps3", self.ego_max_jerk_mps3),
            ("ego_max_lat_accel_mps2", self.ego_max_lat_accel_mps2),
        ]
    }

    /// Blanks the wall-clock columns (batch output is byte-identical across runs).
    pub fn without_wall_times(mut self) -> Self {
        self.wall_episode_s = None;
        self.wall_sumo_step_us = None;
        self.wall_observe_us = None;
        self.wall_control_us = None;
        self.wall_replan_p50_us = None;
        self.wall_replan_p99_us = None;
        self
    }

    /// The policy with its interaction mode where that matters: `game-tree`,
    /// `game-tree/all-gaps`, `game-tree/joint`, `gap-acceptance`, …
    pub fn variant(&self) -> PolicyVariant {
        PolicyVariant::new(self.policy, self.interaction)
    }

    /// Sets the policy and interaction columns to those of `variant`.
    pub fn set_variant(&mut self, variant: PolicyVariant) {
        self.policy = variant.policy;
        self.interaction = variant.interaction;
    }

    /// One-line human summary.
    pub fn summary(&self) -> String {
        let time = self.merge_time_s.map_or(String::new(), |t| format!(" in {t:.1} s"));
        let opt = |v: Option<f64>, decimals: usize| v.map_or("-".to_string(), |v| format!("{v:.decimals$}"));
        format!(
            "{} seed {} [{}]: {}{time}; min distance {} m; collisions own {} / SUMO {}; {} steps in {} s (SUMO step {} µs, observe {} µs, control {} µs median)",
            self.scenario,
            self.seed,
            self.policy,
            self.outcome,
            opt(self.min_distance_m, 3),
            self.collisions_own,
            self.collisions_sumo,
            self.sim_steps,
            opt(self.wall_episode_s, 3),
            opt(self.wall_sumo_step_us, 1),
            opt(self.wall_observe_us, 1),
            opt(self.wall_control_us, 1)
        )
    }
}

/// CSV bytes of `rows` with a header line.
pub fn to_csv(rows: &[EpisodeRow]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}

/// The header line of the row CSV.
pub fn header_line() -> Result<Vec<u8>, csv::Error> {
    let sample = EpisodeRow::default();
    let bytes = to_csv(&[sample])?;
    let end = bytes.iter().position(|&b| b == b'\n').map_or(bytes.len(), |i| i + 1);
    Ok(bytes[..end].to_vec())
}

/// An interaction column as written: empty (rows of older versions) reads as `single`.
fn interaction_or_single<'de, D: Deserializer<'de>>(d: D) -> Result<InteractionMode, D::Error> {
    let text = String::deserialize(d)?;
    if text.is_empty() {
        return Ok(InteractionMode::Single);
    }
    text.parse().map_err(serde::de::Error::custom)
}

/// Every number column with a fixed precision is written here: `Some(v)` with
/// `decimals` digits, `None` as an empty field; reading accepts any number.
fn write_fixed<S: Serializer>(v: &Option<f64>, decimals: usize, s: S) -> Result<S::Ok, S::Error> {
    match v {
        Some(v) => s.collect_str(&format_args!("{v:.decimals$}")),
        None => s.serialize_str(""),
    }
}

fn read_fixed<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    let text = String::deserialize(d)?;
    if text.is_empty() {
        return Ok(None);
    }
    text.parse()
        .map(Some)
        .map_err(|_| serde::de::Error::custom(format!("expected a number or nothing, got {text:?}")))
}

macro_rules! fixed_precision {
    ($name:ident, $decimals:expr) => {
        mod $name {
            use serde::{Deserializer, Serializer};
            pub fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
                super::write_fixed(v, $decimals, s)
            }
            pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
                super::read_fixed(d)
            }
        }
    };
}
fixed_precision!(decimals_1, 1);
fixed_precision!(decimals_3, 3);

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn scenario(file: &str) -> Scenario {
        crate::scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(file)).unwrap()
    }

    fn cells_of(row: &EpisodeRow, columns: &[&str]) -> Vec<String> {
        let bytes = to_csv(std::slice::from_ref(row)).unwrap();
        let mut reader = csv::Reader::from_reader(bytes.as_slice());
        let header = reader.headers().unwrap().clone();
        let record = reader.records().next().unwrap().unwrap();
        columns
            .iter()
            .map(|c| record[header.iter().position(|h| h == *c).unwrap()].to_string())
            .collect()
    }

    #[test]
    fn sumo_demand_rows_leave_the_queue_gap_columns_empty_and_queue_rows_fill_them() {
        let routes = EpisodeRow::failed(&scenario("onramp.toml"), 1, "x");
        assert_eq!((routes.gap_mean_m, routes.gap_noise_m), (None, None));
        assert_eq!(cells_of(&routes, &["gap_mean_m", "gap_noise_m"]), ["", ""]);
        let queue = EpisodeRow::failed(&scenario("gap-4.8.toml"), 1, "x");
        assert_eq!(cells_of(&queue, &["gap_mean_m", "gap_noise_m"]), ["4.8", "0.8"]);
        let back: EpisodeRow = csv::Reader::from_reader(to_csv(std::slice::from_ref(&routes)).unwrap().as_slice())
            .deserialize()
            .next()
            .unwrap()
            .unwrap();
        assert_eq!(back, routes, "an empty gap reads back as no gap");
    }
}
