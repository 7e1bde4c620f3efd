//! The cooperative IDM (C-IDM) of Bouton et al. (ITSC 2019), as a second
//! traffic model beside the threshold model. Every target-lane car within
//! sight drives its own IDM; each has a cooperation level `c` ∈ [0, 1] (fixed,
//! or 1 with probability `cooperation_p`, drawn once from the car's own seeded
//! stream). The merging ego is ignored until it is `ignore_until_m` along its
//! lane. A car compares its time to the merge point with the ego's, both at
//! their current speeds: if it gets there first, has passed it, or the ego's
//! time is infinite, it ignores the ego (and a car ahead of the ego, which the
//! ego cannot lead, ignores it too); if the ego's time is below `c` times
//! its own, it also follows the ego projected onto its lane (the smaller of
//! the two IDM accelerations, braking at most `max_decel_mps2`); otherwise it
//! ignores the ego. A car that ignores the ego is SUMO's (its own IDM there);
//! a cooperating one is driven from Rust. The merge point of a lane drop is
//! the end of the ego lane.

use super::rear_car::{TrafficModel, TrafficStep};
use super::CarKind;
use crate::checks::{in_range, positive, ParamError};
use crate::seeds;
use crate::vehicle::idm::{self, IdmParams, Leader};
use crate::world::{CarId, CarState, EgoState};
use rand::Rng;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};

/// `[cidm]`: the cooperation of C-IDM.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct CidmParams {
    /// Probability that a car has `c = 1` (else 0), drawn per car.
    pub cooperation_p: f64,
    /// A fixed cooperation level for every car instead, 0–1.
    pub c: Option<f64>,
    /// The ego is ignored until it is this far along its own lane, m.
    pub ignore_until_m: f64,
    /// Strongest deceleration a cooperating car takes for the ego, m/s².
    pub max_decel_mps2: f64,
}

impl Default for CidmParams {
    fn default() -> Self {
        Self {
            cooperation_p: 0.5,
            c: None,
            ignore_until_m: 20.0,
            max_decel_mps2: 2.0,
        }
    }
}

impl CidmParams {
    /// Checks every key of `[cidm]`.
    pub fn validate(&self) -> Result<(), ParamError> {
        in_range("cooperation_p", self.cooperation_p, 0.0, 1.0)?;
        if let Some(c) = self.c {
            in_range("c", c, 0.0, 1.0)?;
        }
        in_range("ignore_until_m", self.ignore_until_m, 0.0, 10_000.0)?;
        positive("max_decel_mps2", self.max_decel_mps2)
    }
}

/// Where the merge happens along the road, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MergeGeometry {
    /// Start of the ego's lane.
    pub ego_lane_start_s_m: f64,
    /// The merge point (a lane drop: the end of the ego lane).
    pub merge_point_s_m: f64,
}

/// Time to reach `point_s_m` from `s_m` at `speed_mps`, s (infinite when not moving).
fn time_to(point_s_m: f64, s_m: f64, speed_mps: f64) -> f64 {
    if speed_mps > 0.0 {
        (point_s_m - s_m) / speed_mps
    } else {
        f64::INFINITY
    }
}

/// Whether a car at `car` with cooperation `c` yields to the ego (C-IDM's rule).
pub fn cooperates(p: &CidmParams, g: &MergeGeometry, ego: &EgoState, car: &CarState, c: f64) -> bool {
    // Projected onto the car's lane the ego must be ahead of it to be its
    // leader: a car ahead of the ego that "yielded" would stop in front of it.
    if ego.s_m - g.ego_lane_start_s_m <= p.ignore_until_m || car.s_m >= g.merge_point_s_m || car.s_m >= ego.s_m {
        return false;
    }
    let t_ego = time_to(g.merge_point_s_m, ego.s_m, ego.speed_mps);
    let t_car = time_to(g.merge_point_s_m, car.s_m, car.speed_mps);
    if !t_ego.is_finite() || t_car < t_ego {
        return false;
    }
    t_ego < c * t_car
}

/// A cooperating car's acceleration: the smaller of its IDM on its leader and
/// on the ego projected onto its lane (bumper gap behind the ego's rear), not
/// below `−max_decel_mps2`.
pub fn cooperating_accel_mps2(
    p: &CidmParams,
    own: &IdmParams,
    car: &CarState,
    leader: Option<&CarState>,
    ego: &EgoState,
    ego_length_m: f64,
) -> f64 {
    let on_leader = idm::acceleration_mps2(own, car.speed_mps, leader.map(|l| Leader::car(l, car.front_s_m())));
    let on_ego = idm::acceleration_mps2(
        own,
        car.speed_mps,
        Some(Leader::at(
            ego.s_m - ego_length_m / 2.0 - car.front_s_m(),
            ego.speed_mps,
        )),
    );
    on_leader.min(on_ego).max(-p.max_decel_mps2)
}

/// C-IDM over the cars in sight.
#[derive(Debug, Clone)]
pub struct CidmTraffic {
    params: CidmParams,
    geometry: MergeGeometry,
    seed: u64,
    own_idm: BTreeMap<CarId, IdmParams>,
    levels: BTreeMap<CarId, f64>,
    driven: BTreeSet<CarId>,
}

impl CidmTraffic {
    /// C-IDM with `params` on `geometry`, cooperation levels drawn under `seed`;
    /// `own_idm` gives the queue's cars their IDM (cars met later bring theirs).
    pub fn new(params: CidmParams, geometry: MergeGeometry, seed: u64, own_idm: BTreeMap<CarId, IdmParams>) -> Self {
        Self {
            params,
            geometry,
            seed,
            own_idm,
            levels: BTreeMap::new(),
            driven: BTreeSet::new(),
        }
    }

    /// Car `car`'s cooperation level (a pure function of the seed and the car).
    pub fn level_of(&mut self, car: CarId) -> f64 {
        let (p, seed) = (self.params, self.seed);
        *self.levels.entry(car).or_insert_with(|| {
            p.c.unwrap_or_else(|| {
                let draw: f64 = seeds::stream(seed, &format!("cidm/{}", car.0)).random();
                if draw < p.cooperation_p {
                    1.0
                } else {
                    0.0
                }
            })
        })
    }
}

impl TrafficModel for CidmTraffic {
    fn meet(&mut self, car: CarId, kind: &CarKind) {
        self.own_idm.entry(car).or_insert(kind.idm);
    }

    fn control(&mut self, ego: &EgoState, ego_length_m: f64, _: f64, cars: &[CarState], _: f64) -> TrafficStep {
        let mut step = TrafficStep::default();
        let mut now = BTreeSet::new();
        for (i, car) in cars.iter().enumerate() {
            let c = self.level_of(car.id);
            if !cooperates(&self.params, &self.geometry, ego, car, c) {
                continue;
            }
            let own = self.own_idm.get(&car.id).copied().unwrap_or_default();
            let a = cooperating_accel_mps2(&self.params, &own, car, cars.get(i + 1), ego, ego_length_m);
            step.accelerations.push((car.id, a));
            now.insert(car.id);
        }
        step.releases = self.driven.difference(&now).copied().collect();
        self.driven = now;
        step
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::car_at;

    fn geometry() -> MergeGeometry {
        MergeGeometry {
            ego_lane_start_s_m: 0.0,
            merge_point_s_m: 200.0,
        }
    }

    fn ego(s_m: f64, speed_mps: f64) -> EgoState {
        EgoState {
            s_m,
            d_m: -1.85,
            speed_mps,
            ..EgoState::default()
        }
    }

    fn car(s_m: f64, speed_mps: f64) -> CarState {
        CarState {
            speed_mps,
            ..car_at(1, s_m)
        }
    }

    #[test]
    fn each_branch_of_the_cooperation_rule() {
        let (p, g) = (CidmParams::default(), geometry());
        // Ego at 100 m, 5 m/s: 20 s to the merge point.
        let e = ego(100.0, 5.0);
        // A car 2 m behind at 4 m/s needs 25.5 s: later than the ego, 20 < 1 · 25.5.
        assert!(cooperates(&p, &g, &e, &car(98.0, 4.0), 1.0), "c = 1 yields");
        assert!(!cooperates(&p, &g, &e, &car(98.0, 4.0), 0.0), "c = 0 never does");
        assert!(!cooperates(&p, &g, &e, &car(98.0, 4.0), 0.7), "20 ≥ 0.7 · 25.5 = 17.85");
        assert!(cooperates(&p, &g, &e, &car(98.0, 4.0), 0.8), "20 < 0.8 · 25.5 = 20.4");
        // A car that gets there first (10 m back at 10 m/s: 19 s < 20 s) ignores it.
        assert!(!cooperates(&p, &g, &e, &car(10.0, 10.0), 1.0));
        // A car past the merge point ignores it.
        assert!(!cooperates(&p, &g, &e, &car(210.0, 4.0), 1.0));
        // A car ahead of the ego, however slow, is not behind it to yield
        // (gap acceptance drove into such a car, stopped for an ego behind it).
        assert!(!cooperates(&p, &g, &e, &car(105.0, 0.5), 1.0));
        // A standing ego (infinite time) is ignored.
        assert!(!cooperates(&p, &g, &ego(100.0, 0.0), &car(50.0, 4.0), 1.0));
        // An ego only 20 m along its lane is ignored; at 20.1 m it counts.
        assert!(!cooperates(&p, &g, &ego(20.0, 5.0), &car(0.0, 3.0), 1.0));
        assert!(cooperates(&p, &g, &ego(20.1, 5.0), &car(0.0, 3.0), 1.0));
    }

    #[test]
    fn a_cooperating_car_takes_the_smaller_acceleration_braking_at_most_the_limit() {
        let p = CidmParams::default();
        let own = IdmParams::default();
        let e = ego(100.0, 5.0);
        // The ego 10 m ahead (bumper gap 100 − 2.4 − 92.4 = 5.2 m) is closer than
        // the leader 40 m ahead: the ego decides.
        let c = car(90.0, 5.0);
        let leader = car(130.0, 5.0);
        let a = cooperating_accel_mps2(&p, &own, &c, Some(&leader), &e, 4.8);
        let on_ego = idm::acceleration_mps2(&own, 5.0, Some(Leader::at(5.2, 5.0)));
        assert!((a - on_ego.max(-2.0)).abs() < 1e-9, "{a} {on_ego}");
        assert!(on_ego < idm::acceleration_mps2(&own, 5.0, Some(Leader::at(40.0 - 4.8, 5.0))));
        // An ego beside the car (negative gap) brakes it at the limit only.
        assert_eq!(cooperating_accel_mps2(&p, &own, &car(99.0, 5.0), None, &e, 4.8), -2.0);
    }

    #[test]
    fn levels_are_drawn_per_car_with_the_probability_and_fixed_levels_hold() {
        let mut m = CidmTraffic::new(CidmParams::default(), geometry(), 7, BTreeMap::new());
        let ones = (0..2000).filter(|&i| m.level_of(CarId(i)) == 1.0).count();
        assert!((900..1100).contains(&ones), "{ones} of 2000 with p = 0.5");
        assert_eq!(m.level_of(CarId(3)), m.level_of(CarId(3)));
        let mut fixed = CidmTraffic::new(
            CidmParams {
                c: Some(0.3),
                ..CidmParams::default()
            },
            geometry(),
            7,
            BTreeMap::new(),
        );
        assert_eq!(fixed.level_of(CarId(9)), 0.3);
    }

    #[test]
    fn a_car_that_stops_cooperating_goes_back_to_sumo() {
        let mut m = CidmTraffic::new(
            CidmParams {
                c: Some(1.0),
                ..CidmParams::default()
            },
            geometry(),
            1,
            BTreeMap::new(),
        );
        let cars = [car(98.0, 4.0)];
        let first = m.control(&ego(100.0, 5.0), 4.8, 1.9, &cars, 0.1);
        assert_eq!(first.accelerations.len(), 1);
        // The ego stops: its time is infinite, the car ignores it and is released.
        let second = m.control(&ego(100.0, 0.0), 4.8, 1.9, &cars, 0.1);
        assert!(second.accelerations.is_empty());
        assert_eq!(second.releases, vec![CarId(1)]);
    }
}
