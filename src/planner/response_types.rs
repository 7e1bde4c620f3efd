//! How each car responds to the ego (issue #39), beside the paper's yield
//! belief: a posterior per car over three response types, each of which
//! predicts the car's acceleration from the ego's state.
//!
//! - [`ResponseType::Offset`], the paper's: the car reacts to the ego's
//!   lateral offset, yielding with the car's yield belief `P(m|y)` once the ego
//!   is over towards it (the threshold model).
//! - [`ResponseType::ArrivalOrder`]: the car yields while the ego would reach
//!   the merge point (the end of the ego lane) first, both at their current
//!   speeds, whatever the ego's offset (C-IDM's rule, c = 1).
//! - [`ResponseType::Ignores`]: plain car following; it never yields.
//!
//! After each replan, the car the ego probed (the one its yield belief
//! observes, PLANNER.md §4.8) updates its posterior from the same observation:
//! yielded, or closed (or ignored an ego well over towards it), from its
//! acceleration and its gap, with what its leader explains being no evidence.
//! Each type yields with `cued_yield` when the ego gave the cue it responds to
//! at the probe ([`Cues`]: over towards it, first to the merge point) and with
//! `uncued_yield` when not; the posterior is multiplied by that likelihood,
//! normalised, and mixed back towards the prior by `forgetting`, so that no
//! type is ever ruled out for good. A car first seen starts from what the cars
//! observed so far say of this traffic (`pooled_prior_cars`): the mean of
//! their posteriors, weighed against the prior counted as that many cars, so
//! that in traffic where every car cooperates by arrival order the next car is
//! expected to as well. The game plays the agent's response types as cells of
//! their own ([`super::prediction::AgentIntention`]).

use super::params::PlannerParams;
use super::prediction::fitted_idm;
use crate::checks::{in_range, in_range_above, ParamError};
use crate::vehicle::idm::{self, EgoAhead, IdmParams, Leader};
use crate::world::{CarId, CarState, EgoState, WorldView};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A way a car may respond to the merging ego.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResponseType {
    /// Reacts to the ego's lateral offset (the paper's threshold model).
    Offset,
    /// Yields while the ego would reach the merge point first (C-IDM).
    ArrivalOrder,
    /// Never yields: plain car following.
    Ignores,
}

impl ResponseType {
    /// The three, in the order of a posterior's entries.
    pub const ALL: [ResponseType; 3] = [Self::Offset, Self::ArrivalOrder, Self::Ignores];
}

/// `[planner.response_types]`: the posterior over response types. Absent: the
/// paper's planner (every car of the offset type).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ResponseTypeParams {
    /// Prior of (offset, arrival order, ignores) of a car first seen; any
    /// non-negative weights, normalised.
    pub prior: [f64; 3],
    /// A car first seen starts from the mean posterior of the cars observed
    /// so far, with the prior counted as this many cars (0: the prior only,
    /// every car learnt on its own), cars.
    pub pooled_prior_cars: f64,
    /// The chance that a car yields when the ego gives the cue its type
    /// responds to ([`Cues`]).
    pub cued_yield: f64,
    /// … and when it does not.
    pub uncued_yield: f64,
    /// Share of the prior mixed back into the posterior after each update.
    pub forgetting: f64,
    /// The ego counts as over towards a car of the offset type once its centre
    /// is this far from its lane centre towards the marking, m.
    pub over_from_m: f64,
    /// The gap tree counts on an arrival-order follower's yield when the ego
    /// could reach the merge point first speeding up at this acceleration
    /// (up to the speed limit), m/s².
    pub arrival_accel_mps2: f64,
    /// The gap tree keeps the previous replan's target gap unless another
    /// gap's value exceeds its value by more than this share of it (0: the
    /// paper's argmax every replan), a share.
    pub keep_target_margin: f64,
    /// … and while its own chance of success from the ego is at least this
    /// share of the best gap's, a share.
    pub keep_target_min_chance: f64,
}

impl Default for ResponseTypeParams {
    fn default() -> Self {
        Self {
            prior: [0.8, 0.1, 0.1],
            pooled_prior_cars: 1.0,
            cued_yield: 0.8,
            uncued_yield: 0.1,
            forgetting: 0.05,
            over_from_m: 0.5,
            arrival_accel_mps2: 1.0,
            keep_target_margin: 0.0,
            keep_target_min_chance: 0.25,
        }
    }
}

impl ResponseTypeParams {
    /// Checks every key of `[planner.response_types]`.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (i, w) in self.prior.iter().enumerate() {
            in_range(&format!("prior[{i}]"), *w, 0.0, 1000.0)?;
        }
        if self.prior.iter().sum::<f64>() <= 0.0 {
            return Err(ParamError::new("prior", "expected at least one positive weight"));
        }
        in_range("pooled_prior_cars", self.pooled_prior_cars, 0.0, 1000.0)?;
        in_range_above("cued_yield", self.cued_yield, 0.0, 1.0)?;
        in_range("uncued_yield", self.uncued_yield, 0.0, self.cued_yield)?;
        in_range_above("forgetting", self.forgetting, 0.0, 1.0)?;
        in_range("over_from_m", self.over_from_m, 0.0, 10.0)?;
        in_range_above("arrival_accel_mps2", self.arrival_accel_mps2, 0.0, 10.0)?;
        in_range("keep_target_margin", self.keep_target_margin, 0.0, 10.0)?;
        in_range_above("keep_target_min_chance", self.keep_target_min_chance, 0.0, 1.0)
    }

    /// The prior, normalised.
    pub fn normalised_prior(&self) -> [f64; 3] {
        let total: f64 = self.prior.iter().sum();
        self.prior.map(|w| w / total)
    }
}

/// Whether the ego at `ego_s_m` moving at `ego_speed_mps` (along the road)
/// reaches `merge_s_m` before a car behind it at `car_s_m`, `car_speed_mps`
/// does (C-IDM's comparison, both at their current speeds; a standing car
/// never gets there, a standing ego neither). A car at or ahead of the ego, or
/// past the merge point, does not take it as its leader.
pub fn arrives_first(
    merge_s_m: f64,
    (ego_s_m, ego_speed_mps): (f64, f64),
    (car_s_m, car_speed_mps): (f64, f64),
) -> bool {
    if car_s_m >= ego_s_m || car_s_m >= merge_s_m || ego_speed_mps <= 0.0 {
        return false;
    }
    let t_ego = (merge_s_m - ego_s_m) / ego_speed_mps;
    car_speed_mps <= 0.0 || t_ego < (merge_s_m - car_s_m) / car_speed_mps
}

/// The time to cover `distance_m` from `speed_mps`, accelerating at
/// `accel_mps2` up to `top_mps` and holding it (at or above it: at the
/// speed held), s; infinite when neither moves it.
pub fn time_to_cover_s(distance_m: f64, speed_mps: f64, accel_mps2: f64, top_mps: f64) -> f64 {
    if distance_m <= 0.0 {
        return 0.0;
    }
    if speed_mps >= top_mps {
        return if speed_mps > 0.0 {
            distance_m / speed_mps
        } else {
            f64::INFINITY
        };
    }
    let ramp_m = (top_mps * top_mps - speed_mps * speed_mps) / (2.0 * accel_mps2);
    if distance_m <= ramp_m {
        ((speed_mps * speed_mps + 2.0 * accel_mps2 * distance_m).sqrt() - speed_mps) / accel_mps2
    } else {
        (top_mps - speed_mps) / accel_mps2 + (distance_m - ramp_m) / top_mps
    }
}

/// Whether the ego at `ego_s_m`, `ego_speed_mps`, speeding up at
/// `arrival_accel_mps2` to `top_mps` (the speed limit), could reach `merge_s_m`
/// before a car at `car_s_m`, `car_speed_mps` holding its speed; a car past
/// the merge point never takes it as its leader.
pub fn could_arrive_first(
    rt: &ResponseTypeParams,
    merge_s_m: f64,
    (ego_s_m, ego_speed_mps): (f64, f64),
    (car_s_m, car_speed_mps): (f64, f64),
    top: f64,
) -> bool {
    if car_s_m >= merge_s_m {
        return false;
    }
    let t_ego = time_to_cover_s(merge_s_m - ego_s_m, ego_speed_mps.max(0.0), rt.arrival_accel_mps2, top);
    car_speed_mps <= 0.0 || t_ego < (merge_s_m - car_s_m) / car_speed_mps
}

/// What the ego is doing to a car: whether its centre is over towards the
/// car (what the offset type responds to) and whether it would reach the
/// merge point first (what the arrival type responds to).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cues {
    /// The ego's centre at least `over_from_m` from its lane centre towards the marking.
    pub over: bool,
    /// [`arrives_first`] at the speeds of now.
    pub first: bool,
}

impl Cues {
    /// The cues the ego gives `car` in `view`.
    pub fn of(rt: &ResponseTypeParams, view: &WorldView, car: &CarState) -> Self {
        let ego = &view.ego;
        Self {
            over: ego.d_m - view.road.ego_lane_d_m >= rt.over_from_m,
            first: arrives_first(
                view.road.ego_lane_end_s_m,
                (ego.s_m, along_road_mps(ego)),
                (car.s_m, car.speed_mps),
            ),
        }
    }
}

/// The ego's speed along the road, m/s.
pub fn along_road_mps(ego: &EgoState) -> f64 {
    ego.speed_mps * ego.heading_rad.cos()
}

/// Whether the ego of `view` could get to the merge point before the
/// follower of the gap between `follower` and `leader`: for a gap not behind
/// it, speeding up to `top_mps` ([`could_arrive_first`]); for a gap behind
/// it, from where it would be there — `slot_margin_m` ahead of the
/// follower's front — no faster than it is or the follower goes.
pub fn gap_winnable(
    rt: &ResponseTypeParams,
    view: &WorldView,
    (follower, leader): (&CarState, &CarState),
    slot_margin_m: f64,
    top_mps: f64,
) -> bool {
    let (ego, merge) = (&view.ego, view.road.ego_lane_end_s_m);
    let along = along_road_mps(ego);
    let car = (follower.s_m, follower.speed_mps);
    if leader.s_m >= ego.s_m {
        could_arrive_first(rt, merge, (ego.s_m, along), car, top_mps)
    } else {
        let at = follower.front_s_m() + slot_margin_m + view.ego_length_m / 2.0;
        arrives_first(merge, (at, along.min(follower.speed_mps)), car)
    }
}

/// Whether `car` (behind `leader`, driving IDM `own`) takes the ego ahead of
/// it as its leader now: IDM behind the ego's rear (its braking taken at most
/// at IDM's comfortable deceleration) and IDM on its own leader predict two
/// accelerations; `Some(true)` when the car's is nearer the first (by half of
/// `observe_accel_mps2` past their midpoint), `Some(false)` when nearer the
/// second; `None` when the two differ by no more than twice that, when its
/// acceleration is about their midpoint, or when the ego is not ahead.
pub fn takes_ego_as_leader(
    p: &PlannerParams,
    own: &IdmParams,
    car: &CarState,
    leader: Option<&CarState>,
    ego: &EgoState,
    ego_length_m: f64,
) -> Option<bool> {
    if car.s_m >= ego.s_m {
        return None;
    }
    let tol = p.observe_accel_mps2;
    let follow = idm::acceleration_mps2(own, car.speed_mps, leader.map(|l| Leader::car(l, car.front_s_m())));
    let ego_leader = EgoAhead::new(ego.s_m, ego_length_m, ego.speed_mps, ego.heading_rad).leader_of(car.front_s_m());
    let behind_ego = idm::acceleration_mps2(own, car.speed_mps, Some(ego_leader)).max(-own.comfort_decel_mps2);
    if follow - behind_ego <= 2.0 * tol {
        return None;
    }
    let between = (follow + behind_ego) / 2.0;
    if car.accel_mps2 <= between - tol / 2.0 {
        Some(true)
    } else if car.accel_mps2 >= between + tol / 2.0 {
        Some(false)
    } else {
        None
    }
}

/// The likelihood under each type that a car took the ego as its leader
/// (`yielded`) or not, given the cues it had: a type yields with
/// `cued_yield` when given the cue it responds to and `uncued_yield` when not
/// (the ignoring type never has its cue).
pub fn likelihoods(rt: &ResponseTypeParams, yielded: bool, cues: Cues) -> [f64; 3] {
    let chance = |cued: bool| if cued { rt.cued_yield } else { rt.uncued_yield };
    [chance(cues.over), chance(cues.first), chance(false)].map(|c| if yielded { c } else { 1.0 - c })
}

/// The prediction IDM fitted to the visible car that follows its leader at
/// the shortest time headway: what a car of this traffic may keep behind a
/// leader (a car that made room for the ego has a gap that is not its own,
/// so its own gap would say it keeps more).
pub fn closest_following_idm(p: &PlannerParams, cars: &[CarState]) -> IdmParams {
    cars.windows(2)
        .map(|w| fitted_idm(p, w[0].speed_mps, Some(w[1].rear_s_m() - w[0].front_s_m())))
        .min_by(|a, b| a.time_headway_s.total_cmp(&b.time_headway_s))
        .unwrap_or(p.prediction_idm)
}

/// The posteriors of every car seen so far.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TypePosteriors {
    values: BTreeMap<CarId, [f64; 3]>,
    /// The sum of `values` over its cars.
    total: [f64; 3],
}

impl TypePosteriors {
    /// Car `car`'s posterior over (offset, arrival order, ignores): where it
    /// was never updated, [`Self::first_seen`].
    pub fn get(&self, rt: &ResponseTypeParams, car: CarId) -> [f64; 3] {
        self.values.get(&car).copied().unwrap_or_else(|| self.first_seen(rt))
    }

    /// The posterior a car first seen starts from: the normalised prior with
    /// `pooled_prior_cars` = 0 or before any car was observed, else the mean
    /// of the observed cars' posteriors with the prior counted as
    /// `pooled_prior_cars` cars.
    pub fn first_seen(&self, rt: &ResponseTypeParams) -> [f64; 3] {
        let prior = rt.normalised_prior();
        let seen = self.values.len() as f64;
        if rt.pooled_prior_cars <= 0.0 || seen == 0.0 {
            return prior;
        }
        let weight = rt.pooled_prior_cars;
        std::array::from_fn(|k| (weight * prior[k] + self.total[k]) / (weight + seen))
    }

    /// Applies one observation of `car` with likelihoods `likelihood` per type.
    pub fn update(&mut self, rt: &ResponseTypeParams, car: CarId, likelihood: [f64; 3]) {
        let prior = rt.normalised_prior();
        let before = self.get(rt, car);
        let post: [f64; 3] = std::array::from_fn(|k| before[k] * likelihood[k]);
        let total: f64 = post.iter().sum();
        if total <= 0.0 {
            return;
        }
        let post = post.map(|x| x / total);
        let mixed: [f64; 3] = std::array::from_fn(|k| (1.0 - rt.forgetting) * post[k] + rt.forgetting * prior[k]);
        self.values.insert(car, mixed);
        // Summed afresh in the map's order: the same history, the same bits.
        self.total = self
            .values
            .values()
            .fold([0.0; 3], |acc, v| std::array::from_fn(|k| acc[k] + v[k]));
    }

    /// Observes the car behind the ego's centre nearest it (the probed car)
    /// in `view`: whether it takes the ego as its leader
    /// ([`takes_ego_as_leader`]), under the cues the ego gives it now, the
    /// ego's follower predicted with `own` (the traffic's closest follower,
    /// [`closest_following_idm`]).
    pub fn observe(&mut self, p: &PlannerParams, rt: &ResponseTypeParams, view: &WorldView, own: &IdmParams) {
        let Some(i) = view.cars.iter().rposition(|c| c.s_m < view.ego.s_m) else {
            return;
        };
        let (car, leader) = (&view.cars[i], view.cars.get(i + 1));
        let Some(leader) = leader else {
            return;
        };
        if leader.accel_mps2.abs() >= p.observe_accel_mps2 {
            // What its leader does explains what it does.
            return;
        }
        if let Some(yielded) = takes_ego_as_leader(p, own, car, Some(leader), &view.ego, view.ego_length_m) {
            self.update(rt, car.id, likelihoods(rt, yielded, Cues::of(rt, view, car)));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::car_at;
    use crate::world::EgoState;

    #[test]
    fn arrival_order_compares_the_times_to_the_merge_point() {
        // The ego 2 m ahead of the car, both at 5 m/s, 40 m before the merge point: first.
        assert!(arrives_first(100.0, (60.0, 5.0), (58.0, 5.0)));
        // Slower by a fifth: 40/4 = 10 s against 42/5 = 8.4 s.
        assert!(!arrives_first(100.0, (60.0, 4.0), (58.0, 5.0)));
        // A standing ego never gets there; a standing car never does either.
        assert!(!arrives_first(100.0, (60.0, 0.0), (58.0, 5.0)));
        assert!(arrives_first(100.0, (60.0, 1.0), (58.0, 0.0)));
        // A car ahead of the ego, or past the merge point, never takes it as leader.
        assert!(!arrives_first(100.0, (60.0, 5.0), (61.0, 1.0)));
        assert!(!arrives_first(50.0, (60.0, 5.0), (55.0, 1.0)));
    }

    /// The cue patterns of a scripted probe, in turn: over and first, over
    /// only, first only, neither.
    const CUES: [Cues; 4] = [
        Cues {
            over: true,
            first: true,
        },
        Cues {
            over: true,
            first: false,
        },
        Cues {
            over: false,
            first: true,
        },
        Cues {
            over: false,
            first: false,
        },
    ];

    #[test]
    fn the_posterior_moves_towards_the_true_type_on_scripted_observations() {
        let rt = ResponseTypeParams::default();
        for (k, truth) in ResponseType::ALL.into_iter().enumerate() {
            let mut post = TypePosteriors::default();
            for step in 0..12 {
                let cues = CUES[step % 4];
                let yielded = match truth {
                    ResponseType::Offset => cues.over,
                    ResponseType::ArrivalOrder => cues.first,
                    ResponseType::Ignores => false,
                };
                post.update(&rt, CarId(1), likelihoods(&rt, yielded, cues));
            }
            let got = post.get(&rt, CarId(1));
            assert!(got[k] > 0.8, "{truth:?}: {got:?}");
        }
        // A car that yields whenever both cues are given tells nothing of which it follows.
        let mut post = TypePosteriors::default();
        for _ in 0..12 {
            post.update(&rt, CarId(2), likelihoods(&rt, true, CUES[0]));
        }
        let got = post.get(&rt, CarId(2));
        assert!((got[0] / got[1] - 8.0).abs() < 1e-9, "the prior's 8 : 1 kept: {got:?}");
        assert!(got[2] < 0.02, "but it is not ignoring the ego: {got:?}");
    }

    /// The ego 1.5 m ahead of `car`'s front, and the car's own leader 20 m on.
    fn behind_the_ego(accel_mps2: f64, leader_accel_mps2: f64) -> (CarState, CarState, EgoState) {
        let car = CarState {
            accel_mps2,
            ..car_at(1, 50.0)
        };
        let leader = CarState {
            accel_mps2: leader_accel_mps2,
            ..car_at(2, 75.0)
        };
        let ego = EgoState {
            s_m: 50.0 + 2.4 + 1.5 + 2.4,
            d_m: -0.2,
            speed_mps: 5.0,
            ..EgoState::default()
        };
        (car, leader, ego)
    }

    #[test]
    fn a_car_braking_behind_the_ego_takes_it_as_its_leader_one_closing_on_it_does_not() {
        let p = PlannerParams::default();
        let own = fitted_idm(&p, 5.0, Some(2.4));
        let take = |a: f64| {
            let (car, leader, ego) = behind_the_ego(a, 0.0);
            takes_ego_as_leader(&p, &own, &car, Some(&leader), &ego, 4.8)
        };
        assert_eq!(take(-1.5), Some(true), "brakes for the ego");
        assert_eq!(take(1.0), Some(false), "closes on it as its far leader asks");
        // The ego far ahead asks nothing of it.
        let (car, leader, mut ego) = behind_the_ego(1.0, 0.0);
        ego.s_m = 120.0;
        assert_eq!(takes_ego_as_leader(&p, &own, &car, Some(&leader), &ego, 4.8), None);
        // A car ahead of the ego is not asked.
        ego.s_m = 40.0;
        assert_eq!(takes_ego_as_leader(&p, &own, &car, Some(&leader), &ego, 4.8), None);
    }

    #[test]
    fn what_the_cars_leader_explains_is_no_evidence() {
        let p = PlannerParams::default();
        let rt = ResponseTypeParams::default();
        let road = crate::test_support::road();
        let observe = |leader_accel_mps2: f64| {
            let (car, leader, ego) = behind_the_ego(-1.5, leader_accel_mps2);
            let cars = [car, leader];
            let view = WorldView {
                time_s: 0.0,
                ego,
                ego_length_m: 4.8,
                ego_width_m: 1.9,
                cars: &cars,
                road,
            };
            let mut post = TypePosteriors::default();
            post.observe(&p, &rt, &view, &closest_following_idm(&p, view.cars));
            post.get(&rt, CarId(1))
        };
        assert_eq!(observe(-1.0), rt.normalised_prior(), "its leader brakes too");
        let moved = observe(0.0);
        assert!(
            moved[2] < rt.normalised_prior()[2],
            "it yields: not the ignoring type, {moved:?}"
        );
    }

    #[test]
    fn the_time_to_cover_a_distance_ramps_then_holds() {
        // 0 → 4 m/s at 1 m/s²: 8 m in 4 s, then 12 m more at 4 m/s: 3 s.
        assert!((time_to_cover_s(20.0, 0.0, 1.0, 4.0) - 7.0).abs() < 1e-12);
        // Within the ramp: ½ t² = 2 → t = 2.
        assert!((time_to_cover_s(2.0, 0.0, 1.0, 4.0) - 2.0).abs() < 1e-12);
        // At or above the top speed: the speed held.
        assert!((time_to_cover_s(10.0, 5.0, 1.0, 4.0) - 2.0).abs() < 1e-12);
        assert_eq!(time_to_cover_s(10.0, 0.0, 1.0, 0.0), f64::INFINITY);
        let rt = ResponseTypeParams::default();
        // 2 m behind the car at 4 m/s against its 5: at 1 m/s² to 6 m/s the
        // ego covers 40 m in 7 s (10 m in 2 s, then 30 m in 5 s), the car its
        // 38 m in 7.6 s (a car that it would pass on the way); 34 m in 6.8 s.
        assert!(could_arrive_first(&rt, 100.0, (60.0, 4.0), (62.0, 5.0), 6.0));
        assert!(
            !arrives_first(100.0, (60.0, 4.0), (62.0, 5.0)),
            "not at the speeds of now"
        );
        assert!(!could_arrive_first(&rt, 100.0, (60.0, 4.0), (66.0, 5.0), 6.0));
        assert!(
            !could_arrive_first(&rt, 100.0, (60.0, 4.0), (62.0, 5.0), 5.0),
            "capped at 5 m/s: 8.1 s"
        );
    }

    #[test]
    fn the_update_is_bayes_rule_mixed_back_towards_the_prior() {
        let rt = ResponseTypeParams {
            prior: [1.0, 1.0, 1.0],
            ..ResponseTypeParams::default()
        };
        let mut post = TypePosteriors::default();
        assert_eq!(post.get(&rt, CarId(1)), [1.0 / 3.0; 3]);
        // Likelihoods 2 : 1 : 1.
        post.update(&rt, CarId(1), [0.2, 0.1, 0.1]);
        let got = post.get(&rt, CarId(1));
        let expect = [0.5, 0.25, 0.25].map(|x| 0.95 * x + 0.05 / 3.0);
        for k in 0..3 {
            assert!((got[k] - expect[k]).abs() < 1e-12, "{got:?}");
        }
        // Nothing likely under any type: the posterior stays.
        post.update(&rt, CarId(1), [0.0; 3]);
        assert_eq!(post.get(&rt, CarId(1)), got);
    }

    #[test]
    fn a_car_first_seen_starts_from_what_the_cars_before_it_showed() {
        let pooled = ResponseTypeParams::default();
        let alone = ResponseTypeParams {
            pooled_prior_cars: 0.0,
            ..ResponseTypeParams::default()
        };
        for rt in [&pooled, &alone] {
            let mut post = TypePosteriors::default();
            assert_eq!(post.get(rt, CarId(9)), rt.normalised_prior(), "no car seen yet");
            // Four cars, each yielding when the ego would arrive first and
            // only then: arrival-order cars.
            for car in 1..=4 {
                for step in 0..12 {
                    let cues = CUES[step % 4];
                    post.update(rt, CarId(car), likelihoods(rt, cues.first, cues));
                }
            }
            let next = post.get(rt, CarId(9));
            if rt.pooled_prior_cars > 0.0 {
                assert!(
                    next[1] > 0.5,
                    "the next car is expected to cooperate by arrival: {next:?}"
                );
                assert!(
                    next[1] < post.get(rt, CarId(1))[1],
                    "but less surely than one observed: {next:?}"
                );
                let sum: f64 = next.iter().sum();
                assert!((sum - 1.0).abs() < 1e-12, "a distribution: {next:?}");
            } else {
                assert_eq!(next, rt.normalised_prior(), "every car learnt on its own");
            }
        }
    }
}
