//! Every constant of the planner, with the defaults of PLANNER.md §4
//! (scenario table `[planner]`).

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

/// Planner parameters.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerParams {
    /// Which traffic participants are interactive.
    pub interaction: InteractionMode,
    /// Time between replans, s.
    pub replan_period_s: f64,
    /// Length of an intention and of the forward simulation, s (at least; see
    /// `horizon_distance_m`).
    pub horizon_s: f64,
    /// The horizon also spans this distance at the speed of the ego or of its
    /// target gap (the faster), so that a lane change fits in it at any speed, m.
    pub horizon_distance_m: f64,
    /// The longest horizon the distance may ask for (slow and standing traffic), s.
    pub max_horizon_s: f64,
    /// Time-to-reaction: the window that must be contact-free under every likely response, s.
    pub time_to_reaction_s: f64,
    /// σ of `P(m|d)`, m.
    pub distance_sigma_m: f64,
    /// `d0` of `P(m|d)`, m.
    pub distance_offset_m: f64,
    /// Added to the distance of gaps ahead of the ego, m.
    pub ahead_penalty_m: f64,
    /// Steepness `k` of `P(m|g)`, 1/m.
    pub gap_steepness_per_m: f64,
    /// Prior `P(m)`.
    pub merge_prior: f64,
    /// Initial yield belief `P(m|y)` of every car.
    pub initial_belief: f64,
    /// Reward `R` of a successful merge in the gap tree.
    pub success_reward: f64,
    /// Discount γ of the gap tree.
    pub discount: f64,
    /// Scale of the continuity term `sigmoid(−a_F / scale)`, m/s².
    pub continuity_scale_mps2: f64,
    /// Traffic intentions less likely than this need not be safe, probability.
    pub min_intention_probability: f64,
    /// Belief update rate α.
    pub belief_alpha: f64,
    /// Deceleration that counts as yielding (and acceleration as closing), m/s².
    pub observe_accel_mps2: f64,
    /// Gap growth that counts as yielding (and shrinkage as closing), m.
    pub observe_gap_m: f64,
    /// Braking while the gap shrinks, or speeding up while it grows, counts as
    /// neither yielding nor closing: a car following its leader (false: the
    /// paper's rule, either signal alone counts; `docs/readings.md`).
    pub observe_following_as_neither: bool,
    /// What the car's own leader explains is no response to the ego: braking
    /// while its leader brakes, or a gap that grew while its leader sped up,
    /// is not yielding, and speeding up while its leader speeds up, or a gap
    /// that shrank while its leader braked, is not closing (a car following
    /// its leader through a stop-and-go wave; false: the paper's rule,
    /// `docs/readings.md`).
    pub observe_leader_explained: bool,
    /// An agent that neither yields nor closes while the ego's centre is at
    /// least this far over (offset from the marking, m) counts as not yielding
    /// (`o = 0`); set it above the target lane centre to never count so. At or
    /// below the marking it is capped at the deepest waiting offset less
    /// [`UNRESPONSIVE_TOLERANCE_M`], so that an ego probing at −0.51 m in a
    /// narrow lane still counts a car that ignores it.
    pub unresponsive_from_d_m: f64,
    /// The ego's intentions (N_e of them).
    pub intentions: Vec<IntentionSpec>,
    /// While an intention waits for a gap behind, the ego keeps at least this
    /// share of the gap's speed (it rolls and can steer, rather than standing
    /// while the gap catches up); 0: it may stop.
    pub roll_share: f64,
    /// The roll is for steering: it fades out as the ego's lateral error to
    /// the intention's offset falls below this, so that an ego already at its
    /// offset waits standing and lets the traffic pass, m; 0: it always rolls.
    pub roll_until_m: f64,
    /// The gap tree measures a gap beside the ego that is longer than it from
    /// the nearest place where the ego fits in it with this much room to each
    /// of its cars, not from its centre (a gap it does not fit so, or not
    /// beside it: from its centre), m.
    pub slot_margin_m: f64,
    /// Fallback: braking deceleration while returning to the ego lane centre, m/s².
    pub fallback_decel_mps2: f64,
    /// Fallback with any of the body over the marking: below this speed it
    /// rolls at it while steering home (a standing car cannot steer), m/s; 0: it stands.
    pub fallback_roll_mps: f64,
    /// The shortest pure-pursuit look-ahead of the ego's intentions and
    /// fallback, m (above it, 1.5 s of travel): at low speed a lateral move
    /// takes about this scale of distance, whatever the speed. 6 m, the
    /// tracking controllers' own; shorter merges faster in slow traffic
    /// (`docs/readings.md`).
    pub steer_lookahead_min_m: f64,
    /// The open road: where the planner assumes a car may be beyond what it
    /// sees, m ahead of and behind the ego (the sensing range); an open stretch
    /// between there and the nearest visible car is a gap of its own (`open_road`).
    pub open_road_m: f64,
    /// A box distance below this counts as contact in the forward simulation, m.
    pub safety_margin_m: f64,
    /// Box distance at which the risk reward reaches 1, m. Below the probes'
    /// clearance to the cars beside (0.15 m in the bundled and generated
    /// lanes), so that waiting at the probe costs no risk.
    pub risk_scale_m: f64,
    /// Weights of (risk, success, comfort) in the L1 selection.
    #[serde(deserialize_with = "three_weights")]
    pub weights: [f64; 3],
    /// The ego's front stops this far before the end of its lane while any of it is in it, m.
    pub stop_margin_m: f64,
    /// A car behind the ego whose path the ego's box reaches into (within
    /// `geom::contact::IN_PATH_MARGIN_M`) is predicted to keep IDM's distance
    /// behind the ego whatever its intention, braking at most this, m/s²
    /// (nobody drives into a car in front of it); 0: it is predicted to ignore the ego.
    pub in_path_decel_mps2: f64,
    /// A car ahead of the interactive agent that is braking at the replan is
    /// predicted to keep braking at least as hard for this long, s (in a wave,
    /// what it brakes for may be beyond the sensing range); 0: IDM alone.
    pub braking_persists_s: f64,
    /// IDM the planner predicts traffic with; each car's headway is fitted to its
    /// current gap (its equilibrium), the other parameters are these.
    pub prediction_idm: IdmParams,
    /// Between replans, switch to the fallback when the current intention is
    /// predicted to make contact within the time-to-reaction.
    pub monitor: bool,
    /// MOBIL's safety criterion `b_safe`, m/s² (positive): an intention is
    /// admissible only if, under every likely response, no car whose path the
    /// ego's body enters is made to brake harder than this for it (its own
    /// car-following model with the ego as leader, against the same model on
    /// its own leader), or harder than some car already must at the replan;
    /// and the braking imposed lowers the risk reward. Absent: off (the paper's planner).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub b_safe_mps2: Option<f64>,
    /// A posterior per car over how it responds to the ego — to its offset
    /// (the paper's), by arrival order at the merge point (C-IDM's), not at
    /// all — learnt from its accelerations, and played in the game
    /// (`planner::response_types`; issue #39). Absent: off, every car of the
    /// paper's offset type.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub response_types: Option<ResponseTypeParams>,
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
    /// not yielding, m: `unresponsive_from_d_m`, capped at the marking's side
    /// by the deepest waiting intention's offset less
    /// [`UNRESPONSIVE_TOLERANCE_M`].
    pub fn unresponsive_threshold_d_m(&self) -> f64 {
        let deepest_wait = self
            .intentions
            .iter()
            .map(|i| i.lateral_d_m)
            .filter(|&d| d <= 0.0)
            .fold(f64::NEG_INFINITY, f64::max);
        if self.unresponsive_from_d_m <= 0.0 && deepest_wait.is_finite() {
            self.unresponsive_from_d_m.min(deepest_wait - UNRESPONSIVE_TOLERANCE_M)
        } else {
            self.unresponsive_from_d_m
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

    /// Checks every key of `[planner]`, for a control step of `step_s` seconds.
    pub fn validate(&self, step_s: f64) -> Result<(), ParamError> {
        in_range("replan_period_s", self.replan_period_s, step_s, 10.0)?;
        in_range("horizon_s", self.horizon_s, step_s, 10.0)?;
        in_range("horizon_distance_m", self.horizon_distance_m, 0.0, 1000.0)?;
        in_range("max_horizon_s", self.max_horizon_s, self.horizon_s, 60.0)?;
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
        in_range("unresponsive_from_d_m", self.unresponsive_from_d_m, -10.0, 10.0)?;
        if self.intentions.is_empty() {
            return Err(ParamError::new("intentions", "expected at least one ego intention"));
        }
        for (i, e) in self.intentions.iter().enumerate() {
            e.validate().map_err(|err| err.within(&format!("intentions[{i}]")))?;
        }
        in_range("roll_share", self.roll_share, 0.0, 1.0)?;
        in_range("roll_until_m", self.roll_until_m, 0.0, 10.0)?;
        in_range("slot_margin_m", self.slot_margin_m, 0.0, 1000.0)?;
        positive("fallback_decel_mps2", self.fallback_decel_mps2)?;
        in_range("fallback_roll_mps", self.fallback_roll_mps, 0.0, 5.0)?;
        in_range("steer_lookahead_min_m", self.steer_lookahead_min_m, 0.5, 50.0)?;
        in_range("open_road_m", self.open_road_m, 5.0, 500.0)?;
        in_range("safety_margin_m", self.safety_margin_m, 0.0, 5.0)?;
        positive("risk_scale_m", self.risk_scale_m)?;
        for (i, w) in self.weights.iter().enumerate() {
            in_range(&format!("weights[{i}]"), *w, 0.0, 100.0)?;
        }
        in_range("stop_margin_m", self.stop_margin_m, 0.0, 100.0)?;
        in_range("in_path_decel_mps2", self.in_path_decel_mps2, 0.0, 9.0)?;
        in_range("braking_persists_s", self.braking_persists_s, 0.0, 60.0)?;
        if let Some(b) = self.b_safe_mps2 {
            in_range_above("b_safe_mps2", b, 0.0, 9.0)?;
        }
        if let Some(rt) = &self.response_types {
            rt.validate().map_err(|e| e.within("response_types"))?;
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
            interaction: InteractionMode::Single,
            replan_period_s: 1.0,
            horizon_s: 2.0,
            horizon_distance_m: 10.0,
            max_horizon_s: 10.0,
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
            observe_following_as_neither: false,
            observe_leader_explained: true,
            unresponsive_from_d_m: -0.5,
            intentions: vec![
                IntentionSpec::new("hold", -1.85, 0.15, 0.6),
                IntentionSpec::new("nudge", -0.9, 0.25, 0.8),
                IntentionSpec::new("probe", -0.2, 0.35, 1.0),
                IntentionSpec::new("commit", 1.85, 0.5, 1.2),
            ],
            roll_share: 0.3,
            roll_until_m: 0.2,
            slot_margin_m: 3.0,
            fallback_decel_mps2: 2.0,
            fallback_roll_mps: 1.0,
            steer_lookahead_min_m: 6.0,
            open_road_m: 50.0,
            safety_margin_m: 0.1,
            risk_scale_m: 0.1,
            weights: [1.0, 1.0, 1.0],
            stop_margin_m: 12.0,
            in_path_decel_mps2: 3.0,
            braking_persists_s: 1.0,
            prediction_idm: IdmParams::default(),
            monitor: true,
            b_safe_mps2: None,
            response_types: None,
        }
    }
}
