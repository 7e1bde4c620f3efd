//! Prediction (PLANNER.md §4.4): the interactive agent — the follower of the
//! target gap — has two intentions, Maintain (IDM on its own leader, ignoring
//! the ego) and Yield (IDM with the ego as leader), with
//! `P(a) ∝ P_cont(a) · P_infl(a) / P_prior(a)`; every other car is level-0 IDM
//! on its own leader. With response types on (`response_types`), a third:
//! YieldIfFirst, the arrival-order type's yield while the ego gets to the
//! merge point first, with the probabilities mixed over the agent's types. The planner does not know a car's IDM parameters: it
//! fits each car's headway to its current gap (the car's equilibrium).

use super::params::PlannerParams;
use crate::vehicle::idm::{equilibrium_headway_s, IdmParams};

/// What the interactive agent may do.
#[derive(Debug, Clone, Copy, PartialEq, Eq, strum::Display, strum::IntoStaticStr)]
#[strum(serialize_all = "kebab-case")]
pub enum AgentIntention {
    /// IDM on its own leader, ignoring the ego.
    Maintain,
    /// IDM with the ego as its leader.
    Yield,
    /// IDM with the ego as its leader while the ego would reach the merge point
    /// first, both at their current speeds (`response_types::arrives_first`);
    /// else Maintain.
    YieldIfFirst,
}

impl AgentIntention {
    /// All three, in a fixed order (the order of [`response_probabilities`]).
    pub const ALL: [AgentIntention; 3] = [
        AgentIntention::Maintain,
        AgentIntention::Yield,
        AgentIntention::YieldIfFirst,
    ];
}

/// `[P(Maintain), P(Yield), P(YieldIfFirst)]` of an agent accelerating at
/// `accel_mps2` with yield belief `belief` and posterior `types` over
/// (offset, arrival order, ignores) (None: every car of the offset type, the
/// paper's two responses): the belief says whether the car yields at all
/// ([`intention_probabilities`]), the types how — the offset type's yield is
/// the paper's Yield, the arrival type's a yield while the ego is first —
/// and the ignoring type maintains.
pub fn response_probabilities(p: &PlannerParams, accel_mps2: f64, belief: f64, types: Option<[f64; 3]>) -> [f64; 3] {
    let [m, y] = intention_probabilities(p, accel_mps2, belief);
    match types {
        None => [m, y, 0.0],
        Some([offset, arrival, ignores]) => [(offset + arrival) * m + ignores, offset * y, arrival * y],
    }
}

/// `[P(Maintain), P(Yield)]` of an agent accelerating at `accel_mps2` whose
/// yield belief is `belief`.
pub fn intention_probabilities(p: &PlannerParams, accel_mps2: f64, belief: f64) -> [f64; 2] {
    let cont_yield = 1.0 / (1.0 + (accel_mps2 / p.continuity_scale_mps2).exp());
    let prior = 0.5;
    let y = cont_yield * belief / prior;
    let m = (1.0 - cont_yield) * (1.0 - belief) / prior;
    let total = y + m;
    if total <= 0.0 {
        [0.5, 0.5]
    } else {
        [m / total, y / total]
    }
}

/// The prediction IDM of a car at `speed_mps` whose gap to its leader is
/// `gap_m` (`None`: no leader seen): the nominal parameters with the headway
/// that makes the current gap an equilibrium, or — for a car without a leader —
/// a desired speed equal to its current speed. A car closer to its leader than
/// the nominal minimum gap (a queue compressed in a wave, a blocking car that
/// closed up) is at its own standstill equilibrium: its minimum gap is fitted
/// so that it holds that gap and starts only once its leader pulls away.
pub fn fitted_idm(p: &PlannerParams, speed_mps: f64, gap_m: Option<f64>) -> IdmParams {
    let nominal = p.prediction_idm;
    match gap_m {
        Some(gap) => {
            let desired = nominal.desired_speed_mps.max(speed_mps * 1.2 + 0.1);
            let base = IdmParams {
                desired_speed_mps: desired,
                ..nominal
            };
            let headway = equilibrium_headway_s(&base, speed_mps, gap)
                .unwrap_or(0.05)
                .clamp(0.05, 3.0);
            let min_gap_m = if gap < base.min_gap_m {
                (gap - speed_mps * headway).max(0.0)
            } else {
                base.min_gap_m.min(gap * 0.5)
            };
            IdmParams {
                time_headway_s: headway,
                min_gap_m,
                ..base
            }
        }
        None => IdmParams {
            desired_speed_mps: speed_mps.max(0.1),
            ..nominal
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::idm::{acceleration_mps2, Leader};

    #[test]
    fn intention_probabilities_combine_continuity_and_belief() {
        let p = PlannerParams::default();
        // No acceleration, neutral belief: even.
        let [m, y] = intention_probabilities(&p, 0.0, 0.5);
        assert!((m - 0.5).abs() < 1e-12 && (y - 0.5).abs() < 1e-12);
        // Braking at 1 m/s²: sigmoid(1) = 0.731; belief 0.5 → P(yield) = 0.731.
        let [_, y] = intention_probabilities(&p, -1.0, 0.5);
        assert!((y - 0.731_058_6).abs() < 1e-6);
        // Belief 0.8, no acceleration: 0.8.
        let [_, y] = intention_probabilities(&p, 0.0, 0.8);
        assert!((y - 0.8).abs() < 1e-12);
        // Both: 0.731·0.8 / (0.731·0.8 + 0.269·0.2) = 0.915
        let [m, y] = intention_probabilities(&p, -1.0, 0.8);
        assert!((y - 0.915_7).abs() < 1e-3 && (m + y - 1.0).abs() < 1e-12);
    }

    #[test]
    fn fitted_idm_holds_the_observed_gap() {
        let p = PlannerParams::default();
        for gap in [2.0, 2.4, 4.8, 9.6] {
            let idm = fitted_idm(&p, 5.0, Some(gap));
            let a = acceleration_mps2(&idm, 5.0, Some(Leader::at(gap, 5.0)));
            assert!(a.abs() < 1e-6, "gap {gap}: a = {a}");
        }
        let free = fitted_idm(&p, 5.0, None);
        assert!(acceleration_mps2(&free, 5.0, None).abs() < 1e-12);
    }

    #[test]
    fn a_standing_car_closer_than_its_minimum_gap_holds_it_until_its_leader_leaves() {
        let p = PlannerParams::default();
        let gap = 0.75;
        assert!(gap < p.prediction_idm.min_gap_m);
        let idm = fitted_idm(&p, 0.0, Some(gap));
        let standing = |g: f64, v: f64| acceleration_mps2(&idm, 0.0, Some(Leader::at(g, v)));
        assert!(
            standing(gap, 0.0).abs() < 1e-9,
            "it holds its gap: {}",
            standing(gap, 0.0)
        );
        assert!(
            standing(gap + 0.5, 1.0) > 0.1,
            "it starts once its leader has pulled away"
        );
    }
}
