//! Gaps between visible target-lane cars and the probability of merging into
//! each (PLANNER.md §4.1–4.2):
//! `p_i = min(1, P(m|y) · P(m|d) · P(m|g) / P(m))` with
//! `P(m|d) = exp(−(d_i − d0)² / σ²)`, `d_i = |Δ_i| + (penalty if Δ_i > 0)`
//! (`Δ_i` to the gap's centre, or in a long gap beside the ego to the nearest
//! place it fits: [`Gap::aim_s_m`]),
//! `P(m|g) = 1 / (1 + exp(−k (g_i − L_ego)))`, `P(m|y)` the follower's belief.

use super::params::PlannerParams;
use crate::world::{CarId, CarState};

/// A gap between two consecutive visible target-lane cars.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gap {
    /// Position in the gap list (rear first).
    pub index: usize,
    /// The car behind the gap.
    pub follower: CarId,
    /// The car ahead of the gap.
    pub leader: CarId,
    /// Bumper-to-bumper length, m.
    pub length_m: f64,
    /// Centre `s`, m.
    pub centre_s_m: f64,
}

/// Bumper-to-bumper length of the gap between `follower` and its `leader`, m.
pub fn length_between(follower: &CarState, leader: &CarState) -> f64 {
    leader.rear_s_m() - follower.front_s_m()
}

/// The gaps between consecutive cars of `cars` (sorted by `s`).
pub fn gaps(cars: &[CarState]) -> Vec<Gap> {
    cars.windows(2)
        .enumerate()
        .map(|(index, w)| Gap {
            index,
            follower: w[0].id,
            leader: w[1].id,
            length_m: length_between(&w[0], &w[1]),
            centre_s_m: (w[1].rear_s_m() + w[0].front_s_m()) / 2.0,
        })
        .collect()
}

impl Gap {
    /// Where the gap tree measures this gap from an ego `ego_length_m` long
    /// whose centre is at `from_s_m`: in a gap beside the ego (overlapping its
    /// body) the nearest place where it fits with `margin_m` to each car;
    /// otherwise, or if it does not fit so, the gap's centre, m.
    pub fn aim_s_m(&self, from_s_m: f64, ego_length_m: f64, margin_m: f64) -> f64 {
        let slack = ((self.length_m - ego_length_m) / 2.0 - margin_m).max(0.0);
        let beside = (from_s_m - self.centre_s_m).abs() < (self.length_m + ego_length_m) / 2.0;
        if beside {
            from_s_m.clamp(self.centre_s_m - slack, self.centre_s_m + slack)
        } else {
            self.centre_s_m
        }
    }
}

/// `P(m|d)` of a gap centred at `centre_s_m` seen from `reference_s_m`.
pub fn p_distance(p: &PlannerParams, centre_s_m: f64, reference_s_m: f64) -> f64 {
    let delta = centre_s_m - reference_s_m;
    let d = delta.abs() + if delta > 0.0 { p.ahead_penalty_m } else { 0.0 };
    (-(d - p.distance_offset_m).powi(2) / (p.distance_sigma_m * p.distance_sigma_m)).exp()
}

/// `P(m|g)` of a gap `length_m` long for an ego `ego_length_m` long.
pub fn p_gap(p: &PlannerParams, length_m: f64, ego_length_m: f64) -> f64 {
    1.0 / (1.0 + (-p.gap_steepness_per_m * (length_m - ego_length_m)).exp())
}

/// `p_i`, given the follower's yield belief `p_yield`.
pub fn p_merge(p: &PlannerParams, p_yield: f64, p_distance: f64, p_gap: f64) -> f64 {
    (p_yield * p_distance * p_gap / p.merge_prior).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn probabilities_match_hand_computed_values() {
        let p = PlannerParams::default();
        // Behind by 10 m: exp(-100/625) = 0.852144
        assert!((p_distance(&p, 90.0, 100.0) - (-100.0f64 / 625.0).exp()).abs() < 1e-12);
        assert!((p_distance(&p, 90.0, 100.0) - 0.852_143_789).abs() < 1e-6);
        // Ahead by 10 m: d = 16, exp(-256/625) = 0.663916
        assert!((p_distance(&p, 110.0, 100.0) - 0.663_915_8).abs() < 1e-6);
        // Gap of exactly the ego's length: 0.5; 2.4 m gap: 1/(1+e^0.72) = 0.327393; 9.6 m: 1/(1+e^-1.44) = 0.808455
        assert!((p_gap(&p, 4.8, 4.8) - 0.5).abs() < 1e-12);
        assert!((p_gap(&p, 2.4, 4.8) - 0.327_393_0).abs() < 1e-6);
        assert!((p_gap(&p, 9.6, 4.8) - 0.808_454_7).abs() < 1e-6);
        // p_i = 0.5 · 0.852144 · 0.327393 / 0.5
        let pi = p_merge(&p, 0.5, 0.852_143_789, 0.327_393_1);
        assert!((pi - 0.278_986).abs() < 1e-5);
        // Capped at one.
        assert_eq!(p_merge(&p, 1.0, 1.0, 0.9), 1.0);
    }

    #[test]
    fn a_long_gap_beside_the_ego_is_aimed_at_where_it_fits_and_others_at_their_centre() {
        let car = crate::test_support::car_at;
        // A 30 m gap (front 2.4 … rear 32.4): with 3 m margins a 4.8 m ego's
        // centre fits from 7.8 to 27.0 m.
        let long = gaps(&[car(1, 0.0), car(2, 34.8)])[0];
        assert!(
            (long.aim_s_m(10.0, 4.8, 3.0) - 10.0).abs() < 1e-12,
            "inside: where it is"
        );
        assert!(
            (long.aim_s_m(3.0, 4.8, 3.0) - 7.8).abs() < 1e-12,
            "beside its near end: there"
        );
        assert!(
            (long.aim_s_m(31.0, 4.8, 3.0) - 27.0).abs() < 1e-12,
            "beside its far end: there"
        );
        // Not beside it (no overlap with the ego's body): its centre, as the paper.
        assert!((long.aim_s_m(-20.0, 4.8, 3.0) - long.centre_s_m).abs() < 1e-12);
        assert!((long.aim_s_m(60.0, 4.8, 3.0) - long.centre_s_m).abs() < 1e-12);
        // A 9.6 m gap leaves no room for 3 m margins: its centre.
        let short = gaps(&[car(1, 0.0), car(2, 14.4)])[0];
        assert!((short.aim_s_m(3.0, 4.8, 3.0) - short.centre_s_m).abs() < 1e-12);
    }

    #[test]
    fn gaps_are_between_consecutive_cars() {
        let car = crate::test_support::car_at;
        let g = gaps(&[car(3, 0.0), car(2, 7.2), car(1, 19.2)]);
        assert_eq!(g.len(), 2);
        assert_eq!((g[0].follower, g[0].leader), (CarId(3), CarId(2)));
        assert!((g[0].length_m - 2.4).abs() < 1e-12 && (g[0].centre_s_m - 3.6).abs() < 1e-12);
        assert!((g[1].length_m - 7.2).abs() < 1e-12);
    }
}
