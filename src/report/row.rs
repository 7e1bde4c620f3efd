//! One CSV row per episode. Columns are documented in the README; wall-clock
//! columns are named `wall_*` and are the only ones that differ between two
//! runs of the same scenario and seed.

use crate::episode::median;
use crate::runner::EpisodeReport;
use crate::scenario::Scenario;
use serde::{Deserialize, Serialize};

/// A row of the episode CSV.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRow {
    /// Scenario name.
    pub scenario: String,
    /// Seed set of a batch (empty for a single run).
    pub seed_set: String,
    /// Master seed.
    pub seed: u64,
    /// Policy name.
    pub policy: String,
    /// Planner depth.
    pub depth: u32,
    /// Planner interaction mode: single, all-gaps, joint (recorded for every policy).
    pub interaction: String,
    /// Configured mean gap, m.
    pub gap_mean_m: f64,
    /// Configured gap noise half-width, m.
    pub gap_noise_m: f64,
    /// Traffic speed, m/s.
    pub traffic_speed_mps: f64,
    /// What drives the rear car: threshold | idm.
    pub traffic_model: String,
    /// Range of the reaction threshold ρ, m (`min:max`).
    pub reaction_range_m: String,
    /// Range of the yield threshold η, m (`min:max`).
    pub yield_range_m: String,
    /// Block-mode IDM `s0`, m / `T`, s / `a_max`, m/s² (`s0:T:a`).
    pub block_idm: String,
    /// merged | collision | timeout.
    pub outcome: String,
    /// Merge time, s (empty unless merged).
    pub merge_time_s: String,
    /// Smallest ego–car box distance, m (empty if no car was ever observed).
    pub min_distance_m: String,
    /// Own-check contacts.
    pub collisions_own: u32,
    /// SUMO-reported collisions involving the ego.
    pub collisions_sumo: u32,
    /// Steps simulated.
    pub sim_steps: u64,
    /// SUMO version.
    pub sumo_version: String,
    /// densemerge version.
    pub densemerge_version: String,
    /// Why the episode failed (outcome `error`); empty otherwise.
    pub error: String,
    /// Wall time of the episode including SUMO start-up, s.
    pub wall_episode_s: String,
    /// Median wall time of SUMO's step, µs.
    pub wall_sumo_step_us: String,
    /// Median wall time of the observation, µs.
    pub wall_observe_us: String,
    /// Median wall time of Rust control per step, µs.
    pub wall_control_us: String,
}

impl EpisodeRow {
    /// The columns that describe `scenario` and `seed`, with an empty result.
    fn describing(scenario: &Scenario, seed: u64) -> Self {
        let th = &scenario.threshold;
        Self {
            scenario: scenario.name.clone(),
            seed_set: String::new(),
            seed,
            policy: scenario.policy.name().to_string(),
            depth: scenario.depth,
            interaction: scenario.planner.interaction.name().to_string(),
            gap_mean_m: scenario.traffic.gap_mean_m,
            gap_noise_m: scenario.traffic.gap_noise_m,
            traffic_speed_mps: scenario.traffic.speed_mps,
            traffic_model: scenario.traffic.model.name().to_string(),
            reaction_range_m: format!("{}:{}", th.reaction_min_m, th.reaction_max_m),
            yield_range_m: format!("{}:{}", th.yield_min_m, th.yield_max_m),
            block_idm: format!(
                "{}:{}:{}",
                th.block_min_gap_m, th.block_time_headway_s, th.block_accel_mps2
            ),
            densemerge_version: env!("CARGO_PKG_VERSION").to_string(),
            ..Self::default()
        }
    }

    /// The row of `report` for `scenario`.
    pub fn new(scenario: &Scenario, report: &EpisodeReport) -> Self {
        let r = &report.result;
        Self {
            outcome: r.outcome.name().to_string(),
            merge_time_s: r.merge_time_s.map(|t| format!("{t:.1}")).unwrap_or_default(),
            min_distance_m: if r.min_distance_m.is_finite() {
                format!("{:.3}", r.min_distance_m)
            } else {
                String::new()
            },
            collisions_own: r.collisions_own,
            collisions_sumo: r.collisions_sim,
            sim_steps: r.sim_steps,
            sumo_version: report.sumo_version.clone(),
            wall_episode_s: format!("{:.3}", report.wall_s),
            wall_sumo_step_us: format!("{:.1}", median(&r.timings.sim_step_us)),
            wall_observe_us: format!("{:.1}", median(&r.timings.observe_us)),
            wall_control_us: format!("{:.1}", median(&r.timings.control_us)),
            ..Self::describing(scenario, report.seed)
        }
    }

    /// The row of an episode of `scenario` with `seed` that failed with `message`.
    pub fn failed(scenario: &Scenario, seed: u64, message: &str) -> Self {
        Self {
            outcome: "error".to_string(),
            error: message.replace(['\n', '\r'], " "),
            ..Self::describing(scenario, seed)
        }
    }

    /// Blanks the wall-clock columns (batch output is byte-identical across runs).
    pub fn without_wall_times(mut self) -> Self {
        self.wall_episode_s.clear();
        self.wall_sumo_step_us.clear();
        self.wall_observe_us.clear();
        self.wall_control_us.clear();
        self
    }

    /// The policy with its interaction mode where that matters: `game-tree`,
    /// `game-tree/all-gaps`, `game-tree/joint`, `gap-acceptance`, …
    pub fn variant(&self) -> String {
        policy_variant(&self.policy, &self.interaction)
    }

    /// One-line human summary.
    pub fn summary(&self) -> String {
        let time = if self.merge_time_s.is_empty() {
            String::new()
        } else {
            format!(" in {} s", self.merge_time_s)
        };
        format!(
            "{} seed {} [{}]: {}{time}; min distance {} m; collisions own {} / SUMO {}; {} steps in {} s (SUMO step {} µs, observe {} µs, control {} µs median)",
            self.scenario,
            self.seed,
            self.policy,
            self.outcome,
            if self.min_distance_m.is_empty() { "-" } else { &self.min_distance_m },
            self.collisions_own,
            self.collisions_sumo,
            self.sim_steps,
            self.wall_episode_s,
            self.wall_sumo_step_us,
            self.wall_observe_us,
            self.wall_control_us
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

/// `policy` with `/interaction` appended for the planner's non-default modes.
pub fn policy_variant(policy: &str, interaction: &str) -> String {
    if policy == "game-tree" && !interaction.is_empty() && interaction != "single" {
        format!("{policy}/{interaction}")
    } else {
        policy.to_string()
    }
}

/// The inverse of [`policy_variant`]: `(policy, interaction)`.
pub fn split_variant(variant: &str) -> (String, String) {
    match variant.split_once('/') {
        Some((p, m)) => (p.to_string(), m.to_string()),
        None => (variant.to_string(), String::new()),
    }
}
