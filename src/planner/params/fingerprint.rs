//! The planner's keys as the configuration fingerprint sees them: one flat
//! table in a fixed order (the order `[planner]` had before its keys were
//! grouped), so that grouping keys never changes a fingerprint, and the
//! journal of a batch begun before still resumes.

use super::{is_false, IntentionSpec, InteractionMode, PlannerParams, PredictionHeadway};
use crate::planner::response_types::ResponseTypeParams;
use crate::vehicle::idm::IdmParams;
use serde::{Serialize, Serializer};

/// Every planner key, flat, in the fingerprint's order.
#[derive(Serialize)]
struct FlatKeys<'a> {
    interaction: InteractionMode,
    replan_period_s: f64,
    horizon_s: f64,
    horizon_distance_m: f64,
    max_horizon_s: f64,
    time_to_reaction_s: f64,
    distance_sigma_m: f64,
    distance_offset_m: f64,
    ahead_penalty_m: f64,
    gap_steepness_per_m: f64,
    merge_prior: f64,
    initial_belief: f64,
    success_reward: f64,
    discount: f64,
    continuity_scale_mps2: f64,
    min_intention_probability: f64,
    belief_alpha: f64,
    observe_accel_mps2: f64,
    observe_gap_m: f64,
    observe_following_as_neither: bool,
    observe_leader_explained: bool,
    unresponsive_from_d_m: f64,
    intentions: &'a [IntentionSpec],
    roll_share: f64,
    roll_until_m: f64,
    slot_margin_m: f64,
    fallback_decel_mps2: f64,
    fallback_roll_mps: f64,
    steer_lookahead_min_m: f64,
    open_road_m: f64,
    safety_margin_m: f64,
    risk_scale_m: f64,
    weights: [f64; 3],
    stop_margin_m: f64,
    in_path_decel_mps2: f64,
    braking_persists_s: f64,
    prediction_idm: &'a IdmParams,
    monitor: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    b_safe_mps2: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    response_types: Option<ResponseTypeParams>,
    #[serde(skip_serializing_if = "PredictionHeadway::is_auto")]
    prediction_headway: PredictionHeadway,
    #[serde(skip_serializing_if = "is_false")]
    prediction_from_demand: bool,
}

impl<'a> FlatKeys<'a> {
    fn of(p: &'a PlannerParams) -> Self {
        let (r, a) = (&p.robustness, &p.ablation);
        Self {
            interaction: a.interaction,
            replan_period_s: p.replan_period_s,
            horizon_s: p.horizon_s,
            horizon_distance_m: r.horizon_distance_m,
            max_horizon_s: r.max_horizon_s,
            time_to_reaction_s: p.time_to_reaction_s,
            distance_sigma_m: p.distance_sigma_m,
            distance_offset_m: p.distance_offset_m,
            ahead_penalty_m: p.ahead_penalty_m,
            gap_steepness_per_m: p.gap_steepness_per_m,
            merge_prior: p.merge_prior,
            initial_belief: p.initial_belief,
            success_reward: p.success_reward,
            discount: p.discount,
            continuity_scale_mps2: p.continuity_scale_mps2,
            min_intention_probability: p.min_intention_probability,
            belief_alpha: p.belief_alpha,
            observe_accel_mps2: p.observe_accel_mps2,
            observe_gap_m: p.observe_gap_m,
            observe_following_as_neither: a.observe_following_as_neither,
            observe_leader_explained: a.observe_leader_explained,
            unresponsive_from_d_m: r.unresponsive_from_d_m,
            intentions: &p.intentions,
            roll_share: r.roll_share,
            roll_until_m: r.roll_until_m,
            slot_margin_m: r.slot_margin_m,
            fallback_decel_mps2: p.fallback_decel_mps2,
            fallback_roll_mps: r.fallback_roll_mps,
            steer_lookahead_min_m: r.steer_lookahead_min_m,
            open_road_m: p.open_road_m,
            safety_margin_m: p.safety_margin_m,
            risk_scale_m: p.risk_scale_m,
            weights: p.weights,
            stop_margin_m: r.stop_margin_m,
            in_path_decel_mps2: r.in_path_decel_mps2,
            braking_persists_s: r.braking_persists_s,
            prediction_idm: &p.prediction_idm,
            monitor: a.monitor,
            b_safe_mps2: p.b_safe_mps2,
            response_types: p.response_types,
            prediction_headway: p.prediction_headway,
            prediction_from_demand: p.prediction_from_demand,
        }
    }
}

/// Serializes `p` as the fingerprint's flat table (`#[serde(serialize_with)]`
/// on the scenario's `planner`).
pub fn serialize_flat<S: Serializer>(p: &PlannerParams, s: S) -> Result<S::Ok, S::Error> {
    FlatKeys::of(p).serialize(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn the_flat_table_holds_every_grouped_key_once() {
        let p = PlannerParams {
            b_safe_mps2: Some(4.0),
            response_types: Some(ResponseTypeParams::default()),
            prediction_headway: PredictionHeadway::ClosestFollower,
            prediction_from_demand: true,
            ..PlannerParams::default()
        };
        let grouped = serde_json::to_value(&p).unwrap();
        let mut grouped_keys = Vec::new();
        for (k, v) in grouped.as_object().unwrap() {
            match k.as_str() {
                "robustness" | "ablation" => grouped_keys.extend(v.as_object().unwrap().keys().cloned()),
                _ => grouped_keys.push(k.clone()),
            }
        }
        grouped_keys.push("open_road_m".into()); // derived, not a key
        let flat = serde_json::to_value(FlatKeys::of(&p)).unwrap();
        let mut flat_keys: Vec<String> = flat.as_object().unwrap().keys().cloned().collect();
        grouped_keys.sort();
        flat_keys.sort();
        assert_eq!(flat_keys, grouped_keys);
    }
}
