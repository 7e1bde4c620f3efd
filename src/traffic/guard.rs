//! The co-simulation safety invariant: no car that SUMO drives moves into the
//! ego's body. SUMO does not see an ego that straddles the marking (it puts the
//! ego in the target lane only once its front point is over), so after the
//! traffic model has decided, the [`Guard`] takes the nearest target-lane car
//! behind the ego whose path the ego's box reaches into (or comes within
//! [`IN_PATH_MARGIN_M`] of) under Rust's control, whoever it is and whatever the
//! model decided for it: it keeps IDM's distance behind the ego. Once the ego
//! is clear of its path the car settles on its own IDM from Rust and then goes
//! back to SUMO, like a former rear car.

use super::rear_car::{ego_reach_towards_target_m, settle_or_release, settling_accel_mps2, TrafficStep};
use super::threshold::ThresholdParams;
use crate::geom::contact::in_path;
use crate::vehicle::idm::{self, EgoAhead, IdmParams, Leader};
use crate::world::{CarId, CarState, EgoState};
use std::collections::{BTreeMap, BTreeSet};

/// The strongest deceleration the guard commands, m/s² (SUMO's emergency
/// deceleration of a passenger car).
pub const GUARD_MAX_DECEL_MPS2: f64 = 9.0;

/// The guard takes a car this long before the ego's box would reach into its
/// path at the ego's present lateral speed, s: a car close behind needs the
/// time to brake before the ego is in its way.
pub const GUARD_ANTICIPATION_S: f64 = 0.5;

/// Index in `cars` (sorted by `s`) of the nearest car behind the ego's centre
/// whose path the ego's box reaches into, or comes within [`IN_PATH_MARGIN_M`]
/// of (`true`), or will within [`GUARD_ANTICIPATION_S`] at its present lateral
/// speed (`false`: the guard takes it only if the traffic model drives it and
/// it must brake hard for the ego).
pub fn threatened_car(ego: &EgoState, length_m: f64, width_m: f64, cars: &[CarState]) -> Option<(usize, bool)> {
    let behind = cars.iter().rposition(|c| c.s_m < ego.s_m)?;
    let c = &cars[behind];
    let reach = ego_reach_towards_target_m(ego, length_m, width_m);
    if in_path(reach, c.d_m, c.width_m) {
        return Some((behind, true));
    }
    let lateral_mps = (ego.speed_mps * ego.heading_rad.sin()).max(0.0);
    in_path(reach + lateral_mps * GUARD_ANTICIPATION_S, c.d_m, c.width_m).then_some((behind, false))
}

/// The two accelerations, m/s², the guard weighs for the car at `i`: its own
/// IDM on its leader, and IDM behind the ego's rear bumper (unbounded).
fn guard_terms(
    p: &ThresholdParams,
    own: &IdmParams,
    ego: &EgoState,
    ego_length_m: f64,
    cars: &[CarState],
    i: usize,
) -> (f64, f64) {
    let c = &cars[i];
    let leader = cars.get(i + 1).map(|l| Leader::car(l, c.front_s_m()));
    let behind_ego = IdmParams {
        min_gap_m: p.yield_min_gap_m.min(own.min_gap_m),
        ..*own
    };
    let ego_ahead = EgoAhead::new(ego.s_m, ego_length_m, ego.speed_mps, ego.heading_rad).leader_of(c.front_s_m());
    (
        idm::acceleration_mps2(own, c.speed_mps, leader),
        idm::acceleration_mps2(&behind_ego, c.speed_mps, Some(ego_ahead)),
    )
}

/// Acceleration, m/s², of a car at `speed_mps` kept behind the ego: the smaller
/// of its two [`guard_terms`], braking at most `max_decel_mps2` (positive) and
/// accelerating at most as its own IDM `own` does, never below a stop within the
/// step.
fn guard_accel_mps2(
    (on_leader, behind_ego): (f64, f64),
    own: &IdmParams,
    speed_mps: f64,
    max_decel_mps2: f64,
    dt_s: f64,
) -> f64 {
    let stop = -speed_mps / dt_s;
    on_leader
        .min(behind_ego)
        .clamp(-max_decel_mps2, own.max_accel_mps2.max(0.0))
        .max(stop.max(-max_decel_mps2))
}

/// The safety guard, applied to each step's traffic overrides after the
/// traffic model has decided (`episode::safety` runs it as one of the step's
/// safety filters).
#[derive(Debug, Clone)]
pub struct Guard {
    params: ThresholdParams,
    own_idm: BTreeMap<CarId, IdmParams>,
    guarded: Option<CarId>,
    handing_back: BTreeSet<CarId>,
}

impl Guard {
    /// A guard; `own_idm` gives each car's IDM (default IDM for others),
    /// `params` the yield gap and hand-back threshold.
    pub fn new(params: ThresholdParams, own_idm: BTreeMap<CarId, IdmParams>) -> Self {
        Self {
            params,
            own_idm,
            guarded: None,
            handing_back: BTreeSet::new(),
        }
    }

    /// Learns a car's own IDM as the simulator has it, unless one is known already.
    pub fn meet(&mut self, car: CarId, idm: IdmParams) {
        self.own_idm.entry(car).or_insert(idm);
    }

    /// `step`, the traffic model's overrides for the cars `cars` (sorted by
    /// `s`), made safe: the threatened car kept behind the ego, the cars let
    /// go settled and handed back.
    pub fn apply(
        &mut self,
        ego: &EgoState,
        ego_length_m: f64,
        ego_width_m: f64,
        cars: &[CarState],
        dt_s: f64,
        step: &mut TrafficStep,
    ) {
        self.guard(ego, ego_length_m, ego_width_m, cars, dt_s, step);
        self.hand_back(cars, dt_s, step);
    }

    fn own(&self, car: CarId) -> IdmParams {
        self.own_idm.get(&car).copied().unwrap_or_default()
    }

    /// Keeps the threatened car (if any) behind the ego, overriding the model.
    fn guard(
        &mut self,
        ego: &EgoState,
        length_m: f64,
        width_m: f64,
        cars: &[CarState],
        dt_s: f64,
        step: &mut TrafficStep,
    ) {
        // A car the ego is only about to reach is taken only if the model
        // drives it (SUMO's own cars see the ego once its front point is over,
        // and until the ego is in their path SUMO's traffic stays SUMO's) and
        // it must brake hard for the ego: IDM behind the ego below both the
        // model's command and its comfortable deceleration.
        let must_brake = |i: usize| {
            let own = self.own(cars[i].id);
            let (_, behind_ego) = guard_terms(&self.params, &own, ego, length_m, cars, i);
            step.accelerations
                .iter()
                .find(|(id, _)| *id == cars[i].id)
                .is_some_and(|cmd| behind_ego < cmd.1 && behind_ego < -own.comfort_decel_mps2)
        };
        let threat =
            threatened_car(ego, length_m, width_m, cars).filter(|&(i, in_its_path)| in_its_path || must_brake(i));
        let now = threat.map(|(i, in_its_path)| {
            let c = cars[i].id;
            // Before the ego is in its path the car brakes for it no harder
            // than the traffic model lets a car brake; in its path, up to
            // SUMO's emergency deceleration.
            let max_decel = if in_its_path {
                GUARD_MAX_DECEL_MPS2
            } else {
                self.params.max_decel_mps2.min(GUARD_MAX_DECEL_MPS2)
            };
            let own = self.own(c);
            let terms = guard_terms(&self.params, &own, ego, length_m, cars, i);
            let a = guard_accel_mps2(terms, &own, cars[i].speed_mps, max_decel, dt_s);
            match step.accelerations.iter_mut().find(|(id, _)| *id == c) {
                Some(cmd) => cmd.1 = cmd.1.min(a),
                None => step.accelerations.push((c, a)),
            }
            step.releases.retain(|id| *id != c);
            self.handing_back.remove(&c);
            c
        });
        if let Some(prev) = self.guarded {
            if now != Some(prev) {
                self.handing_back.insert(prev);
            }
        }
        self.guarded = now;
    }

    /// Cars the guard let go: their own IDM from Rust until settled, then SUMO
    /// (unless the model drives them now).
    fn hand_back(&mut self, cars: &[CarState], dt_s: f64, step: &mut TrafficStep) {
        let pending: Vec<CarId> = self.handing_back.iter().copied().collect();
        for car in pending {
            if step.accelerations.iter().any(|(id, _)| *id == car) {
                self.handing_back.remove(&car);
                continue;
            }
            let accel = cars
                .iter()
                .position(|c| c.id == car)
                .and_then(|i| settling_accel_mps2(&self.params, &self.own(car), cars, i, dt_s));
            step.releases.retain(|id| *id != car);
            if settle_or_release(&self.params, car, accel, step) {
                self.handing_back.remove(&car);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::car_at as car;
    use crate::traffic::rear_car::TrafficModel;

    /// `inner` with the guard applied after it, as an episode applies it.
    struct Guarded<M> {
        inner: M,
        guard: Guard,
    }

    impl<M: TrafficModel> Guarded<M> {
        fn new(inner: M, params: ThresholdParams, own_idm: BTreeMap<CarId, IdmParams>) -> Self {
            Self {
                inner,
                guard: Guard::new(params, own_idm),
            }
        }

        fn control(&mut self, ego: &EgoState, l: f64, w: f64, cars: &[CarState], dt_s: f64) -> TrafficStep {
            let mut step = self.inner.control(ego, l, w, cars, dt_s);
            self.guard.apply(ego, l, w, cars, dt_s, &mut step);
            step
        }
    }

    #[test]
    fn a_car_met_in_the_simulator_is_guarded_with_its_own_idm_unless_it_has_one() {
        let queue_idm = IdmParams {
            desired_speed_mps: 7.0,
            ..IdmParams::default()
        };
        let mut g = Guard::new(ThresholdParams::default(), BTreeMap::from([(CarId(1), queue_idm)]));
        let truck = IdmParams {
            desired_speed_mps: 5.5,
            time_headway_s: 0.8,
            ..IdmParams::default()
        };
        g.meet(CarId(1), truck);
        g.meet(CarId(9), truck);
        assert_eq!(g.own(CarId(1)), queue_idm, "the queue's own IDM stays");
        assert_eq!(g.own(CarId(9)), truck, "a route file's car drives its SUMO type");
        assert_eq!(g.own(CarId(5)), IdmParams::default(), "an unknown car: the default");
    }

    fn straddling(s_m: f64) -> EgoState {
        EgoState {
            s_m,
            d_m: -0.13,
            heading_rad: 0.05,
            speed_mps: 0.0,
            ..Default::default()
        }
    }

    #[test]
    fn the_threatened_car_is_the_nearest_behind_with_the_ego_in_its_path() {
        let cars = [car(3, 10.0), car(2, 20.0), car(1, 40.0)];
        assert_eq!(threatened_car(&straddling(30.0), 4.8, 1.9, &cars), Some((1, true)));
        assert_eq!(threatened_car(&straddling(5.0), 4.8, 1.9, &cars), None, "nobody behind");
        let in_lane = EgoState {
            d_m: -1.85,
            ..straddling(30.0)
        };
        assert_eq!(threatened_car(&in_lane, 4.8, 1.9, &cars), None, "ego in its own lane");
        // The margin: near side at 0.9 m; reach = d + 0.95 at zero yaw.
        let at = |d_m: f64| EgoState {
            d_m,
            heading_rad: 0.0,
            ..straddling(30.0)
        };
        assert_eq!(threatened_car(&at(-0.09), 4.8, 1.9, &cars), Some((1, true)));
        assert_eq!(threatened_car(&at(-0.11), 4.8, 1.9, &cars), None);
        assert_eq!(threatened_car(&at(-0.2), 4.8, 1.9, &cars), None, "probe keeps 0.15 m");
        // A car exactly alongside the ego's centre is not behind it.
        let alongside = [car(3, 10.0), car(2, 30.0), car(1, 40.0)];
        assert_eq!(threatened_car(&straddling(30.0), 4.8, 1.9, &alongside), Some((0, true)));
    }

    /// The guarded car's release by the model is withdrawn, and every other
    /// release stays.
    #[test]
    fn the_guard_withdraws_only_the_guarded_cars_release() {
        struct ReleasingAll;
        impl TrafficModel for ReleasingAll {
            fn control(&mut self, _: &EgoState, _: f64, _: f64, cars: &[CarState], _: f64) -> TrafficStep {
                TrafficStep {
                    releases: cars.iter().map(|c| c.id).collect(),
                    ..Default::default()
                }
            }
        }
        let mut g = Guarded::new(ReleasingAll, ThresholdParams::default(), BTreeMap::new());
        let cars = [car(2, 0.0), car(1, 20.0)];
        let s = g.control(&straddling(30.0), 4.8, 1.9, &cars, 0.1);
        assert_eq!(s.releases, vec![CarId(2)]);
        assert!(s.accelerations.iter().any(|(id, _)| *id == CarId(1)), "{s:?}");
    }

    /// A model driving every car at its acceleration, m/s².
    struct Commanding(f64);
    impl TrafficModel for Commanding {
        fn control(&mut self, _: &EgoState, _: f64, _: f64, cars: &[CarState], _: f64) -> TrafficStep {
            TrafficStep {
                accelerations: cars.iter().map(|c| (c.id, self.0)).collect(),
                ..Default::default()
            }
        }
    }

    /// The edges of "must brake hard": a car the ego is about to reach is
    /// taken only if IDM behind the ego is strictly below both the model's
    /// command and the car's comfortable deceleration (at equality, the model
    /// keeps it).
    #[test]
    fn a_car_about_to_be_reached_is_taken_only_strictly_below_the_command_and_its_comfort() {
        let p = ThresholdParams::default();
        let ego = EgoState {
            s_m: 30.0,
            d_m: -0.3,
            heading_rad: 0.05,
            speed_mps: 8.0,
            ..Default::default()
        };
        // The car at the ego's speed along the road, a standing car ahead of the ego.
        let mut c = car(1, 19.5);
        c.speed_mps = 8.0 * 0.05f64.cos();
        let mut standing = car(2, 40.0);
        standing.speed_mps = 0.0;
        let cars = [c, standing];
        assert_eq!(threatened_car(&ego, 4.8, 1.9, &cars), Some((0, false)));
        let command_of = |model: Commanding, own: IdmParams| {
            let mut g = Guarded::new(model, p.clone(), BTreeMap::from([(CarId(1), own)]));
            let s = g.control(&ego, 4.8, 1.9, &cars, 0.1);
            s.accelerations.iter().find(|(id, _)| *id == CarId(1)).map(|a| a.1)
        };
        let own = IdmParams::default();
        let (on_leader, behind_ego) = guard_terms(&p, &own, &ego, 4.8, &cars, 0);
        assert!(
            -p.max_decel_mps2 < on_leader && on_leader < behind_ego && behind_ego < -own.comfort_decel_mps2,
            "{on_leader} {behind_ego}"
        );
        // Commanded exactly IDM behind the ego: the model's command stands
        // (taken, the car would brake for the standing car instead).
        assert_eq!(command_of(Commanding(behind_ego), own), Some(behind_ego));
        assert!(command_of(Commanding(behind_ego + 1e-9), own).is_some_and(|a| a < behind_ego));
        // Its comfortable deceleration exactly IDM's braking behind the ego
        // (which does not depend on it at equal speeds).
        let exact = IdmParams {
            comfort_decel_mps2: -behind_ego,
            ..own
        };
        assert_eq!(guard_terms(&p, &exact, &ego, 4.8, &cars, 0).1, behind_ego);
        assert_eq!(command_of(Commanding(0.0), exact), Some(0.0));
        let gentler = IdmParams {
            comfort_decel_mps2: -behind_ego - 1e-9,
            ..own
        };
        assert!(command_of(Commanding(0.0), gentler).is_some_and(|a| a < 0.0));
    }

    /// A car the guard let go is handed back unless the model drives it
    /// again; handing it back leaves the model's other releases alone.
    #[test]
    fn a_car_let_go_is_the_models_again_if_it_drives_it_and_other_releases_stay() {
        /// Nothing on the first call, `then` on every later one.
        struct Then {
            calls: u32,
            then: TrafficStep,
        }
        impl TrafficModel for Then {
            fn control(&mut self, _: &EgoState, _: f64, _: f64, _: &[CarState], _: f64) -> TrafficStep {
                self.calls += 1;
                if self.calls == 1 {
                    TrafficStep::default()
                } else {
                    self.then.clone()
                }
            }
        }
        let mut c = car(1, 20.0);
        c.speed_mps = 5.0;
        let ego = straddling(20.0 + 2.4 + 6.0 + 2.4);
        let clear = EgoState {
            d_m: -1.85,
            heading_rad: 0.0,
            ..ego
        };
        let cars = [c, car(2, 60.0)];
        let two_steps = |then: TrafficStep| {
            let mut g = Guarded::new(Then { calls: 0, then }, ThresholdParams::default(), BTreeMap::new());
            let first = g.control(&ego, 4.8, 1.9, &cars, 0.1);
            assert!(
                first.accelerations.iter().any(|(id, _)| *id == CarId(1)),
                "guarded: {first:?}"
            );
            g.control(&clear, 4.8, 1.9, &cars, 0.1)
        };
        let driven = two_steps(TrafficStep {
            accelerations: vec![(CarId(1), 0.5)],
            ..Default::default()
        });
        assert_eq!(driven.accelerations, vec![(CarId(1), 0.5)]);
        assert!(
            driven.handing_back.is_empty() && driven.releases.is_empty(),
            "{driven:?}"
        );
        let releasing = two_steps(TrafficStep {
            releases: vec![CarId(2)],
            ..Default::default()
        });
        assert_eq!(releasing.handing_back, vec![CarId(1)], "{releasing:?}");
        assert_eq!(releasing.releases, vec![CarId(2)]);
    }

    /// Behind the ego a car keeps the yield's minimum gap where its own is
    /// longer (a yielding car closes up to the ego as it would in the queue).
    #[test]
    fn behind_the_ego_a_car_keeps_the_shorter_of_its_own_and_the_yield_gap() {
        let p = ThresholdParams::default();
        let own = IdmParams {
            min_gap_m: p.yield_min_gap_m + 3.0,
            ..IdmParams::default()
        };
        let c = car(1, 20.0);
        let ego = EgoState {
            speed_mps: 3.0,
            ..straddling(30.0)
        };
        let (_, behind_ego) = guard_terms(&p, &own, &ego, 4.8, &[c], 0);
        let ahead = EgoAhead::new(ego.s_m, 4.8, ego.speed_mps, ego.heading_rad).leader_of(c.front_s_m());
        let yield_gap = IdmParams {
            min_gap_m: p.yield_min_gap_m,
            ..own
        };
        assert_eq!(behind_ego, idm::acceleration_mps2(&yield_gap, c.speed_mps, Some(ahead)));
        assert!(behind_ego > idm::acceleration_mps2(&own, c.speed_mps, Some(ahead)));
    }

    /// A car the ego is only about to reach is not taken from the model
    /// when IDM behind the ego would brake it gently, even below the model's command.
    #[test]
    fn a_car_the_ego_is_about_to_reach_stays_the_models_unless_it_must_brake_hard() {
        struct Accelerating;
        impl TrafficModel for Accelerating {
            fn control(&mut self, _: &EgoState, _: f64, _: f64, cars: &[CarState], _: f64) -> TrafficStep {
                TrafficStep {
                    accelerations: cars.iter().map(|c| (c.id, 2.0)).collect(),
                    ..Default::default()
                }
            }
        }
        let p = ThresholdParams::default();
        let ego = EgoState {
            s_m: 30.0,
            d_m: -0.3,
            heading_rad: 0.05,
            speed_mps: 5.0,
            ..Default::default()
        };
        let far = car(1, -10.0);
        assert_eq!(threatened_car(&ego, 4.8, 1.9, &[far]), Some((0, false)));
        let (_, behind_ego) = guard_terms(&p, &IdmParams::default(), &ego, 4.8, &[far], 0);
        assert!(
            behind_ego < 2.0 && behind_ego > -IdmParams::default().comfort_decel_mps2,
            "{behind_ego}"
        );
        let mut g = Guarded::new(Accelerating, p, BTreeMap::new());
        let s = g.control(&ego, 4.8, 1.9, &[far], 0.1);
        assert_eq!(s.accelerations, vec![(CarId(1), 2.0)]);
    }

    /// Envelope network 1, every car blocks, 3.5 m/s, 9.6 m gaps, seed 60002:
    /// steering across at 17°, the ego's box reached the blocking car's path
    /// when that car's front was already past the ego's rear as SUMO sees it.
    #[test]
    fn a_car_is_guarded_before_an_ego_moving_across_reaches_its_path() {
        let cars = [car(3, 10.0), car(2, 20.0), car(1, 40.0)];
        // The near side's margin at 0.85 m.
        let moving = |speed_mps: f64, heading_rad: f64| EgoState {
            s_m: 30.0,
            d_m: -0.3,
            heading_rad,
            speed_mps,
            ..Default::default()
        };
        // At 0.05 rad the reach is 0.77 m; at 5 m/s across, 0.125 m more in 0.5 s.
        assert_eq!(threatened_car(&moving(0.0, 0.05), 4.8, 1.9, &cars), None, "standing");
        assert_eq!(
            threatened_car(&moving(5.0, 0.05), 4.8, 1.9, &cars),
            Some((1, false)),
            "moving across"
        );
        assert_eq!(
            threatened_car(&moving(5.0, -0.05), 4.8, 1.9, &cars),
            None,
            "moving away"
        );
        assert_eq!(
            threatened_car(&moving(1.0, 0.05), 4.8, 1.9, &cars),
            None,
            "slowly across"
        );
    }

    #[test]
    fn a_car_released_by_the_model_is_kept_behind_a_straddling_ego() {
        let mut g = Guarded::new((), ThresholdParams::default(), BTreeMap::new());
        // The car behind closes on a standing ego 6 m ahead of its front.
        let mut c = car(1, 20.0);
        c.speed_mps = 5.0;
        let cars = [c];
        let ego = straddling(20.0 + 2.4 + 6.0 + 2.4);
        let s = g.control(&ego, 4.8, 1.9, &cars, 0.1);
        let a = s.accelerations.iter().find(|(id, _)| *id == CarId(1)).map(|c| c.1);
        assert!(a.is_some_and(|a| a < -1.0), "{s:?}");
        assert!(s.releases.is_empty());
        // Ego clear: the car settles on its own IDM, then goes back to SUMO.
        let clear = EgoState {
            d_m: -1.85,
            heading_rad: 0.0,
            ..ego
        };
        let s = g.control(&clear, 4.8, 1.9, &[c, car(2, 60.0)], 0.1);
        assert_eq!(s.handing_back, vec![CarId(1)], "free road ahead: it accelerates first");
        // At the default IDM's equilibrium gap at 5 m/s it asks for nothing: released.
        let eq = (1.0 + 5.0 * 1.0) / (1.0f64 - (5.0f64 / 10.0).powi(4)).sqrt();
        let s = g.control(&clear, 4.8, 1.9, &[c, car(2, 20.0 + 4.8 + eq)], 0.1);
        assert_eq!(s.releases, vec![CarId(1)]);
        assert!(s.accelerations.is_empty());
    }

    /// Envelope network 1, every car yields, 5 m/s, 9.6 m gaps, seed 40002:
    /// taken half a second early, a yielding car 3 m behind an ego moving across
    /// braked at 9 m/s² for it, where the model's own yield brakes at most 4.5.
    #[test]
    fn a_car_taken_before_the_ego_is_in_its_path_brakes_no_harder_than_the_model_lets_it() {
        let p = ThresholdParams::default();
        let mut c = car(1, 24.0);
        c.speed_mps = 8.0;
        let ego_at = |d_m: f64| EgoState {
            s_m: 30.0,
            d_m,
            heading_rad: 0.05,
            speed_mps: 5.0,
            ..Default::default()
        };
        /// A model that drives every car on, ignoring the ego (as Block does).
        struct Closing;
        impl TrafficModel for Closing {
            fn control(&mut self, _: &EgoState, _: f64, _: f64, cars: &[CarState], _: f64) -> TrafficStep {
                TrafficStep {
                    accelerations: cars.iter().map(|c| (c.id, 1.0)).collect(),
                    ..Default::default()
                }
            }
        }
        fn accel_of<M: TrafficModel>(model: M, p: &ThresholdParams, c: CarState, ego: &EgoState) -> Option<f64> {
            let mut g = Guarded::new(model, p.clone(), BTreeMap::new());
            let s = g.control(ego, 4.8, 1.9, &[c], 0.1);
            s.accelerations.iter().find(|(id, _)| *id == CarId(1)).map(|a| a.1)
        }
        assert_eq!(threatened_car(&ego_at(-0.3), 4.8, 1.9, &[c]), Some((0, false)));
        assert_eq!(
            accel_of(Closing, &p, c, &ego_at(-0.3)),
            Some(-p.max_decel_mps2),
            "anticipated"
        );
        assert_eq!(
            accel_of((), &p, c, &ego_at(-0.3)),
            None,
            "a car SUMO drives is left to SUMO until the ego is in its path"
        );
        assert_eq!(threatened_car(&ego_at(-0.1), 4.8, 1.9, &[c]), Some((0, true)));
        assert_eq!(
            accel_of((), &p, c, &ego_at(-0.1)),
            Some(-GUARD_MAX_DECEL_MPS2),
            "in its path"
        );
    }

    #[test]
    fn the_guard_only_ever_lowers_the_model_s_command() {
        struct Floor;
        impl TrafficModel for Floor {
            fn control(&mut self, _: &EgoState, _: f64, _: f64, cars: &[CarState], _: f64) -> TrafficStep {
                TrafficStep {
                    accelerations: cars.iter().map(|c| (c.id, -3.0)).collect(),
                    ..Default::default()
                }
            }
        }
        let mut g = Guarded::new(Floor, ThresholdParams::default(), BTreeMap::new());
        let cars = [car(1, 0.0)];
        // Ego far ahead: the guard's IDM would accelerate; the model's −3 stays.
        let s = g.control(&straddling(60.0), 4.8, 1.9, &cars, 0.1);
        assert_eq!(s.accelerations, vec![(CarId(1), -3.0)]);
        // Ego just ahead: the guard brakes harder than the model.
        let s = g.control(&straddling(7.0), 4.8, 1.9, &cars, 0.1);
        assert!(s.accelerations[0].1 < -3.0, "{s:?}");
    }
}
