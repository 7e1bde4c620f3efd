//! Every constant of the planner (scenario table `[planner]`), grouped by
//! where it comes from: the paper's, each with the section of
//! `docs/PLANNER.md` it comes from, at its defaults; the extensions beyond
//! the paper (off unless given); the robustness rules
//! (`[planner.robustness]`, [`robustness`]); the switches for ablations
//! (`[planner.ablation]`, [`ablation`]). The open road is derived from the
//! scenario's sensing range. A key that moved is refused with its new place
//! ([`moved_keys`]).

pub mod ablation;
pub mod fingerprint;
pub mod moved_keys;
pub mod robustness;

pub use ablation::AblationSwitches;
pub use robustness::RobustnessParams;

use super::response_types::ResponseTypeParams;
use crate::checks::{in_range, in_range_above, positive, ParamError};
use crate::vehicle::idm::IdmParams;
use serde::{Deserialize, Serialize};

/// One ego intention: a lateral target and how hard the ego tracks the gap centre.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct IntentionSpec {
    /// Name in decision records.
    pub name: String,
    /// Lateral target: centre offset from the marking, m.
    pub lateral_d_m: f64,
    /// Gain on the distance to the target gap's centre, 1/s².
    pub position_gain_per_s2: f64,
    /// Gain on the speed difference to the target gap, 1/s.
    pub speed_gain_per_s: f64,
    /// Leads the gap's follower instead of tracking the gap's centre: the
    /// ego's rear kept [`LEAD_MARGIN_M`] ahead of the follower's front (or the
    /// centre, if that is further on), at the faster of the gap's and the
    /// follower's speeds — what an arrival-order car rewards (issue #39).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub leads: bool,
}

/// How far ahead of the follower's front a leading intention keeps the ego's rear, m.
pub const LEAD_MARGIN_M: f64 = 1.0;

impl IntentionSpec {
    fn new(name: &str, lateral_d_m: f64, position_gain_per_s2: f64, speed_gain_per_s: f64) -> Self {
        Self {
            name: name.to_string(),
            lateral_d_m,
            position_gain_per_s2,
            speed_gain_per_s,
            leads: false,
        }
    }

    /// A leading intention named `name` at the offset and with the gains of `like`.
    pub fn leading(name: &str, like: &IntentionSpec) -> Self {
        Self {
            name: name.to_string(),
            leads: true,
            ..like.clone()
        }
    }
}

/// Which traffic participants the planner treats as interactive.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    PartialOrd,
    Ord,
    Hash,
    Default,
    Deserialize,
    Serialize,
    strum::Display,
    strum::EnumString,
    strum::IntoStaticStr,
    strum::VariantNames,
    strum::VariantArray,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum InteractionMode {
    /// The paper's pipeline: the gap tree picks a gap, its follower is the one
    /// interactive agent (matrix game of ego × 2 intentions).
    #[default]
    Single,
    /// No gap selection: the matrix game for every visible gap, the best overall.
    AllGaps,
    /// Every visible target-lane car has maintain / yield intentions; the ego's
    /// intentions for the tree's gap are evaluated against all joint outcomes.
    Joint,
}

/// How the prediction sets each car's time headway (`planner.prediction_headway`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PredictionHeadway {
    /// `closest-follower` with `b_safe_mps2` or response types on, else `fitted`.
    #[default]
    Auto,
    /// Every car's headway fitted to its current gap, its equilibrium (§4.4,
    /// the paper's).
    Fitted,
    /// Fitted, but no longer than the traffic's closest follower's
    /// (`response_types::closest_following_idm`): a car whose gap is wider
    /// than that has made room, or drives free, and would follow as closely
    /// as the others once the ego is its leader.
    ClosestFollower,
}

impl PredictionHeadway {
    /// The default, `auto` (left out of serialised keys and fingerprints).
    pub fn is_auto(&self) -> bool {
        *self == Self::Auto
    }
}

/// Serde's skip test for a switch that is off by default.
pub(super) fn is_false(b: &bool) -> bool {
    !*b
}

/// Planner parameters.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerParams {
    // ---- The paper's (PLANNER.md §4) ----
    /// Time between replans, s (§4.6: the time-to-reaction window is "until
    /// the next replan").
    pub replan_period_s: f64,
    /// Length of an intention and of the forward simulation, s (§4.5, §4.6;
    /// at least: see `robustness.horizon_distance_m`).
    pub horizon_s: f64,
    /// Time-to-reaction: the window that must be contact-free under every
    /// likely response, s (§4.6).
    pub time_to_reaction_s: f64,
    /// σ of `P(m|d)`, m (§4.2).
    pub distance_sigma_m: f64,
    /// `d0` of `P(m|d)`, m (§4.2).
    pub distance_offset_m: f64,
    /// Added to the distance of gaps ahead of the ego, m (§4.2).
    pub ahead_penalty_m: f64,
    /// Steepness `k` of `P(m|g)`, 1/m (§4.2).
    pub gap_steepness_per_m: f64,
    /// Prior `P(m)` (§4.2).
    pub merge_prior: f64,
    /// Initial yield belief `P(m|y)` of every car (§4.2).
    pub initial_belief: f64,
    /// Reward `R` of a successful merge in the gap tree (§4.3).
    pub success_reward: f64,
    /// Discount γ of the gap tree (§4.3).
    pub discount: f64,
    /// Scale of the continuity term `sigmoid(−a_F / scale)`, m/s² (§4.4).
    pub continuity_scale_mps2: f64,
    /// Traffic intentions less likely than this need not be safe, probability (§4.6).
    pub min_intention_probability: f64,
    /// Belief update rate α (§4.8).
    pub belief_alpha: f64,
    /// Deceleration that counts as yielding (and acceleration as closing), m/s² (§4.8).
    pub observe_accel_mps2: f64,
    /// Gap growth that counts as yielding (and shrinkage as closing), m (§4.8).
    pub observe_gap_m: f64,
    /// The ego's intentions (N_e of them; §4.5).
    pub intentions: Vec<IntentionSpec>,
    /// Fallback: braking deceleration while returning to the ego lane centre, m/s² (§4.5).
    pub fallback_decel_mps2: f64,
    /// A box distance below this counts as contact in the forward simulation, m (§4.6).
    pub safety_margin_m: f64,
    /// Box distance at which the risk reward reaches 1, m (§4.7). Below the
    /// probes' clearance to the cars beside (0.15 m in the bundled and
    /// generated lanes), so that waiting at the probe costs no risk.
    pub risk_scale_m: f64,
    /// Weights of (risk, success, comfort) in the L1 selection (§4.7).
    #[serde(deserialize_with = "three_weights")]
    pub weights: [f64; 3],
    /// IDM the planner predicts traffic with (§4.4, §2); each car's headway is
    /// fitted to its current gap (its equilibrium; capped by
    /// `prediction_headway`), the other parameters are these.
    pub prediction_idm: IdmParams,

    // ---- Extensions beyond the paper, off unless given ----
    /// MOBIL's safety criterion `b_safe`, m/s² (positive): an intention is
    /// admissible only if, under every likely response, no car whose path the
    /// ego's body enters is made to brake harder than this for it (its own
    /// car-following model with the ego as leader, against the same model on
    /// its own leader), or harder than some car already must at the replan;
    /// and the braking imposed lowers the risk reward (issue #38). Absent:
    /// off (the paper's planner).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub b_safe_mps2: Option<f64>,
    /// A posterior per car over how it responds to the ego — to its offset
    /// (the paper's), by arrival order at the merge point (C-IDM's), not at
    /// all — learnt from its accelerations, and played in the game
    /// (`planner::response_types`; issue #39). Absent: off, every car of the
    /// paper's offset type.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub response_types: Option<ResponseTypeParams>,
    /// How the prediction sets each car's time headway: fitted to its gap, or
    /// at most the traffic's closest follower's; `auto` caps it where the
    /// braking a merge imposes is judged (`b_safe_mps2`) or response types are
    /// on (issue #38).
    #[serde(skip_serializing_if = "PredictionHeadway::is_auto")]
    pub prediction_headway: PredictionHeadway,
    /// With SUMO's own demand: predict its cars with the minimum gap,
    /// acceleration and deceleration of its route files' `vType`s where
    /// `prediction_idm` leaves all three at their defaults
    /// (`scenario::demand_types`; issue #38). False (the default): the keys
    /// as written.
    #[serde(skip_serializing_if = "is_false")]
    pub prediction_from_demand: bool,

    // ---- Groups ----
    /// `[planner.robustness]`: the rules soaking added to the paper's.
    pub robustness: RobustnessParams,
    /// `[planner.ablation]`: switches for ablation studies.
    pub ablation: AblationSwitches,

    // ---- Derived ----
    /// The open road: where the planner assumes a car may be beyond what it
    /// sees, m ahead of and behind the ego; an open stretch between there and
    /// the nearest visible car is a gap of its own (`open_road`). Not a key:
    /// the scenario's `sensing_range_m` (set when it is validated).
    #[serde(skip)]
    pub open_road_m: f64,
}

/// `weights`: exactly three numbers (serde's arrays take the first three of more).
fn three_weights<'de, D: serde::Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    let v: Vec<f64> = Vec::deserialize(d)?;
    let n = v.len();
    v.try_into()
        .map_err(|_| serde::de::Error::invalid_length(n, &"3 weights: [risk, success, comfort]"))
}

/// How close to its deepest waiting offset the ego counts as probing, m.
pub const UNRESPONSIVE_TOLERANCE_M: f64 = 0.05;

impl PlannerParams {
    /// The offset from which an agent that neither yields nor closes counts as
    /// not yielding, m: `robustness.unresponsive_from_d_m`, capped at the marking's side
    /// by the deepest waiting intention's offset less
    /// [`UNRESPONSIVE_TOLERANCE_M`].
    pub fn unresponsive_threshold_d_m(&self) -> f64 {
        let deepest_wait = self
            .intentions
            .iter()
            .map(|i| i.lateral_d_m)
            .filter(|&d| d <= 0.0)
            .fold(f64::NEG_INFINITY, f64::max);
        let from = self.robustness.unresponsive_from_d_m;
        if from <= 0.0 && deepest_wait.is_finite() {
            from.min(deepest_wait - UNRESPONSIVE_TOLERANCE_M)
        } else {
            from
        }
    }

    /// Whether the prediction caps every car's headway at the traffic's
    /// closest follower's ([`PredictionHeadway`]).
    pub fn caps_headway(&self) -> bool {
        match self.prediction_headway {
            PredictionHeadway::Auto => self.b_safe_mps2.is_some() || self.response_types.is_some(),
            PredictionHeadway::Fitted => false,
            PredictionHeadway::ClosestFollower => true,
        }
    }

    /// The intentions the planner plays: `intentions`, and — with response
    /// types on and no leading intention among them — a leading one, `lead`,
    /// at the offset and with the gains of the waiting intention nearest the
    /// marking (the probe).
    pub fn played_intentions(&self) -> Vec<IntentionSpec> {
        let mut all = self.intentions.clone();
        if self.response_types.is_some() && !all.iter().any(|i| i.leads) {
            let probe = all
                .iter()
                .filter(|i| i.lateral_d_m <= 0.0)
                .max_by(|a, b| a.lateral_d_m.total_cmp(&b.lateral_d_m));
            if let Some(probe) = probe {
                all.push(IntentionSpec::leading("lead", probe));
            }
        }
        all
    }

    /// Checks every key of `[planner]` and its groups, for a control step of
    /// `step_s` seconds.
    pub fn validate(&self, step_s: f64) -> Result<(), ParamError> {
        in_range("replan_period_s", self.replan_period_s, step_s, 10.0)?;
        in_range("horizon_s", self.horizon_s, step_s, 10.0)?;
        in_range("time_to_reaction_s", self.time_to_reaction_s, 0.0, self.horizon_s)?;
        positive("distance_sigma_m", self.distance_sigma_m)?;
        in_range("distance_offset_m", self.distance_offset_m, -100.0, 100.0)?;
        in_range("ahead_penalty_m", self.ahead_penalty_m, 0.0, 100.0)?;
        positive("gap_steepness_per_m", self.gap_steepness_per_m)?;
        in_range_above("merge_prior", self.merge_prior, 0.0, 1.0)?;
        in_range("initial_belief", self.initial_belief, 0.0, 1.0)?;
        positive("success_reward", self.success_reward)?;
        in_range("discount", self.discount, 0.0, 1.0)?;
        positive("continuity_scale_mps2", self.continuity_scale_mps2)?;
        in_range("min_intention_probability", self.min_intention_probability, 0.0, 1.0)?;
        in_range("belief_alpha", self.belief_alpha, 0.0, 1.0)?;
        in_range("observe_accel_mps2", self.observe_accel_mps2, 0.0, 10.0)?;
        in_range("observe_gap_m", self.observe_gap_m, 0.0, 10.0)?;
        if self.intentions.is_empty() {
            return Err(ParamError::new("intentions", "expected at least one ego intention"));
        }
        for (i, e) in self.intentions.iter().enumerate() {
            e.validate().map_err(|err| err.within(&format!("intentions[{i}]")))?;
        }
        positive("fallback_decel_mps2", self.fallback_decel_mps2)?;
        in_range("safety_margin_m", self.safety_margin_m, 0.0, 5.0)?;
        positive("risk_scale_m", self.risk_scale_m)?;
        for (i, w) in self.weights.iter().enumerate() {
            in_range(&format!("weights[{i}]"), *w, 0.0, 100.0)?;
        }
        if let Some(b) = self.b_safe_mps2 {
            in_range_above("b_safe_mps2", b, 0.0, 9.0)?;
        }
        if let Some(rt) = &self.response_types {
            rt.validate().map_err(|e| e.within("response_types"))?;
        }
        self.robustness
            .validate(self.horizon_s)
            .map_err(|e| e.within("robustness"))?;
        if self.prediction_idm.coolness != 0.0 {
            return Err(ParamError::new(
                "prediction_idm.coolness",
                "expected no such key: the prediction's coolness follows traffic.car_following",
            ));
        }
        self.prediction_idm.validate().map_err(|e| e.within("prediction_idm"))
    }
}

impl IntentionSpec {
    /// Checks one ego intention.
    fn validate(&self) -> Result<(), ParamError> {
        in_range("lateral_d_m", self.lateral_d_m, -5.0, 5.0)?;
        in_range("position_gain_per_s2", self.position_gain_per_s2, 0.0, 10.0)?;
        in_range("speed_gain_per_s", self.speed_gain_per_s, 0.0, 10.0)
    }
}

impl Default for PlannerParams {
    fn default() -> Self {
        Self {
            replan_period_s: 1.0,
            horizon_s: 2.0,
            time_to_reaction_s: 1.0,
            distance_sigma_m: 25.0,
            distance_offset_m: 0.0,
            ahead_penalty_m: 6.0,
            gap_steepness_per_m: 0.3,
            merge_prior: 0.5,
            initial_belief: 0.5,
            success_reward: 1.0,
            discount: 0.9,
            continuity_scale_mps2: 1.0,
            min_intention_probability: 0.05,
            belief_alpha: 0.7,
            observe_accel_mps2: 0.3,
            observe_gap_m: 0.3,
            intentions: vec![
                IntentionSpec::new("hold", -1.85, 0.15, 0.6),
                IntentionSpec::new("nudge", -0.9, 0.25, 0.8),
                IntentionSpec::new("probe", -0.2, 0.35, 1.0),
                IntentionSpec::new("commit", 1.85, 0.5, 1.2),
            ],
            fallback_decel_mps2: 2.0,
            safety_margin_m: 0.1,
            risk_scale_m: 0.1,
            weights: [1.0, 1.0, 1.0],
            prediction_idm: IdmParams::default(),
            b_safe_mps2: None,
            response_types: None,
            prediction_headway: PredictionHeadway::Auto,
            prediction_from_demand: false,
            robustness: RobustnessParams::default(),
            ablation: AblationSwitches::default(),
            open_road_m: 50.0,
        }
    }
}
