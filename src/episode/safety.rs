//! The step's safety filters, behind one interface. Whatever the policy and
//! the traffic model decided, each filter makes the step's commands safe in
//! the co-simulation, in a fixed order:
//! - [`UnseenCarAhead`]: a Rust-driven ego keeps behind a car ahead in its
//!   path that its policy does not see (`unseen_ahead`);
//! - the [`Guard`]: no car SUMO drives moves into the ego's body
//!   (`traffic::guard`);
//! - [`LaneChangeHold`]: no car SUMO drives changes lanes onto an ego
//!   crossing the marking (`lane_change_hold`).
//!
//! A filter acts at one or more of three points of the tick: on the ego's
//! acceleration before it is integrated, on the traffic's overrides, and on
//! the lane changes SUMO may make with the ego where the step puts it.

use super::lane_change_hold::cars_to_hold;
use super::unseen_ahead::keep_behind_unseen_car_ahead;
use crate::traffic::guard::Guard;
use crate::traffic::rear_car::TrafficStep;
use crate::traffic::CarKind;
use crate::world::{CarId, CarState, EgoState};

/// What a filter sees: the ego, its size, every car the simulator has, and
/// the ones the policy and the traffic model see (road frame, sorted by `s`).
#[derive(Debug, Clone, Copy)]
pub struct StepWorld<'a> {
    /// The ego.
    pub ego: EgoState,
    /// Its body length, m.
    pub ego_length_m: f64,
    /// Its body width, m.
    pub ego_width_m: f64,
    /// Every car.
    pub cars: &'a [CarState],
    /// The target-lane cars within the sensing range: what the policy and
    /// the traffic model see.
    pub visible: &'a [CarState],
    /// The step, s.
    pub dt_s: f64,
}

/// One safety rule on the step's commands; each point it does not act at
/// leaves the commands as they are.
pub trait SafetyFilter {
    /// Its name, as the trace's and decision record's `binding_limit` gives it
    /// where it set the ego's acceleration.
    fn name(&self) -> &'static str;

    /// Learns what a car is as the simulator has it (first seen).
    fn meet(&mut self, _car: CarId, _kind: &CarKind) {}

    /// The ego's acceleration, m/s², made safe.
    fn ego_accel(&mut self, _world: &StepWorld, accel_mps2: f64) -> f64 {
        accel_mps2
    }

    /// The traffic model's overrides made safe.
    fn traffic(&mut self, _world: &StepWorld, _step: &mut TrafficStep) {}

    /// Cars that may not change lanes this step, with the ego where the step puts it (`world.ego`).
    fn lane_holds(&self, _world: &StepWorld) -> Vec<CarId> {
        Vec::new()
    }
}

/// The ego keeps behind a car ahead in its path that its policy does not see.
#[derive(Debug, Clone, Copy, Default)]
pub struct UnseenCarAhead;

impl SafetyFilter for UnseenCarAhead {
    fn name(&self) -> &'static str {
        super::UNSEEN_CAR_AHEAD
    }

    fn ego_accel(&mut self, w: &StepWorld, accel_mps2: f64) -> f64 {
        let seen: Vec<CarId> = w.visible.iter().map(|c| c.id).collect();
        keep_behind_unseen_car_ahead(&w.ego, w.ego_length_m, w.ego_width_m, w.cars, &seen, accel_mps2)
    }
}

/// No car changes lanes onto an ego crossing the marking.
#[derive(Debug, Clone, Copy, Default)]
pub struct LaneChangeHold;

impl SafetyFilter for LaneChangeHold {
    fn name(&self) -> &'static str {
        "lane_change_hold"
    }

    fn lane_holds(&self, w: &StepWorld) -> Vec<CarId> {
        cars_to_hold(&w.ego, w.ego_length_m, w.ego_width_m, w.cars)
    }
}

impl SafetyFilter for Guard {
    fn name(&self) -> &'static str {
        "guard"
    }

    fn meet(&mut self, car: CarId, kind: &CarKind) {
        Guard::meet(self, car, kind.idm);
    }

    fn traffic(&mut self, w: &StepWorld, step: &mut TrafficStep) {
        self.apply(&w.ego, w.ego_length_m, w.ego_width_m, w.visible, w.dt_s, step);
    }
}

/// The filters of an episode, in the order they apply.
pub struct SafetyFilters(Vec<Box<dyn SafetyFilter>>);

impl SafetyFilters {
    /// The ego's filters and, given one, the guard over the traffic (without
    /// it, SUMO's cars and the model's commands are left as they are).
    pub fn new(guard: Option<Guard>) -> Self {
        let mut all: Vec<Box<dyn SafetyFilter>> = vec![Box::new(UnseenCarAhead)];
        if let Some(g) = guard {
            all.push(Box::new(g));
        }
        all.push(Box::new(LaneChangeHold));
        Self(all)
    }

    /// Their names, in order.
    pub fn names(&self) -> Vec<&'static str> {
        self.0.iter().map(|f| f.name()).collect()
    }

    /// Tells every filter what a car is.
    pub fn meet(&mut self, car: CarId, kind: &CarKind) {
        self.0.iter_mut().for_each(|f| f.meet(car, kind));
    }

    /// The ego's acceleration through every filter, m/s², and the name of the
    /// last that changed it.
    pub fn ego_accel(&mut self, w: &StepWorld, accel_mps2: f64) -> (f64, Option<&'static str>) {
        let mut bound = None;
        let mut a = accel_mps2;
        for f in &mut self.0 {
            let next = f.ego_accel(w, a);
            if next != a {
                bound = Some(f.name());
            }
            a = next;
        }
        (a, bound)
    }

    /// The traffic's overrides through every filter.
    pub fn traffic(&mut self, w: &StepWorld, step: &mut TrafficStep) {
        self.0.iter_mut().for_each(|f| f.traffic(w, step));
    }

    /// Every filter's lane holds.
    pub fn lane_holds(&self, w: &StepWorld) -> Vec<CarId> {
        self.0.iter().flat_map(|f| f.lane_holds(w)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::car_at;
    use crate::traffic::threshold::ThresholdParams;
    use crate::vehicle::idm::IdmParams;
    use std::collections::BTreeMap;

    fn world<'a>(ego: EgoState, cars: &'a [CarState], visible: &'a [CarState]) -> StepWorld<'a> {
        StepWorld {
            ego,
            ego_length_m: 4.8,
            ego_width_m: 1.9,
            cars,
            visible,
            dt_s: 0.1,
        }
    }

    #[test]
    fn the_filters_apply_in_their_order_with_the_guard_only_when_given() {
        assert_eq!(
            SafetyFilters::new(None).names(),
            ["unseen_car_ahead", "lane_change_hold"]
        );
        let guard = Guard::new(ThresholdParams::default(), BTreeMap::new());
        assert_eq!(
            SafetyFilters::new(Some(guard)).names(),
            ["unseen_car_ahead", "guard", "lane_change_hold"]
        );
    }

    #[test]
    fn an_unseen_car_ahead_binds_the_ego_and_is_named() {
        let ego = EgoState {
            s_m: 10.0,
            d_m: -1.85,
            speed_mps: 8.0,
            ..Default::default()
        };
        let mut ahead = car_at(7, 20.0);
        ahead.d_m = -1.85;
        ahead.speed_mps = 0.0;
        let cars = [ahead];
        let mut filters = SafetyFilters::new(None);
        let (a, bound) = filters.ego_accel(&world(ego, &cars, &[]), 1.0);
        assert!(a < -1.0, "{a}");
        assert_eq!(bound, Some("unseen_car_ahead"));
        let (a, bound) = filters.ego_accel(&world(ego, &cars, &cars), 1.0);
        assert_eq!((a, bound), (1.0, None), "a car the policy sees is left to it");
    }

    /// An ego at 30 m with its body over the marking, yawed towards it, standing.
    fn straddling_at_30_m() -> EgoState {
        EgoState {
            s_m: 30.0,
            d_m: -0.13,
            heading_rad: 0.05,
            ..Default::default()
        }
    }

    #[test]
    fn the_guard_keeps_a_car_behind_a_straddling_ego_and_the_holds_come_from_the_marking() {
        let ego = straddling_at_30_m();
        let cars = [car_at(1, 24.0)];
        let guard = Guard::new(ThresholdParams::default(), BTreeMap::new());
        let mut filters = SafetyFilters::new(Some(guard));
        let mut step = TrafficStep::default();
        filters.traffic(&world(ego, &cars, &cars), &mut step);
        assert!(step.accelerations.iter().any(|(id, _)| *id == CarId(1)), "{step:?}");
        assert_eq!(filters.lane_holds(&world(ego, &cars, &[])), vec![CarId(1)]);
        let home = EgoState { d_m: -1.85, ..ego };
        assert!(filters.lane_holds(&world(home, &cars, &[])).is_empty());
        let mut unguarded = TrafficStep::default();
        SafetyFilters::new(None).traffic(&world(ego, &cars, &cars), &mut unguarded);
        assert_eq!(unguarded, TrafficStep::default());
    }

    /// What a filter learns of a car reaches the guard: a car met as a
    /// cautious driver (3 s headway) is kept further behind the ego than one
    /// it never met (the default IDM).
    #[test]
    fn a_car_met_through_the_filters_is_guarded_with_its_own_idm() {
        let ego = straddling_at_30_m();
        let cars = [car_at(1, 12.0)];
        let guarded_accel = |met: Option<IdmParams>| {
            let guard = Guard::new(ThresholdParams::default(), BTreeMap::new());
            let mut filters = SafetyFilters::new(Some(guard));
            if let Some(idm) = met {
                filters.meet(CarId(1), &CarKind { idm, vtype: None });
            }
            let mut step = TrafficStep::default();
            filters.traffic(&world(ego, &cars, &cars), &mut step);
            step.accelerations
                .iter()
                .find(|(id, _)| *id == CarId(1))
                .map(|c| c.1)
                .expect("guarded")
        };
        let cautious = IdmParams {
            time_headway_s: 3.0,
            ..IdmParams::default()
        };
        assert_eq!(guarded_accel(Some(IdmParams::default())), guarded_accel(None));
        assert!(guarded_accel(Some(cautious)) < guarded_accel(None));
    }
}
