//! What a merge costs and how critical it was, accumulated step by step from
//! the judged world (pure arithmetic on road-frame states):
//! - from the step the ego's body first reaches over the marking ("while it
//!   merges"): the minimum time-to-collision and time headway between the ego
//!   and the nearest target-lane car ahead of and behind it whose path the
//!   ego's body is in (`contact::in_path`), the strongest
//!   deceleration of the rear car and of any target-lane car within the
//!   sensing range;
//! - over the whole episode, the braking the ego imposed: for each target-lane
//!   car within the sensing range whose front is behind the ego's front, its
//!   deceleration minus the deceleration its own car-following model (IDM or
//!   ACC, its own parameters) commands on its own leader in a world without
//!   the ego, both in the same state (the step's start), the largest over cars
//!   and steps;
//! - once the ego's whole body is in the target lane: the smallest time
//!   headway between it and the cars ahead and behind (the merge's squeeze
//!   while crossing is left to `min_headway_s`);
//! - over the whole episode: the seconds the target-lane cars within the
//!   sensing range lost against the traffic's speed without the ego (known for
//!   a queue whose leader keeps a constant speed), the cars that yielded, the
//!   ego's largest jerk and lateral acceleration.

use crate::geom::contact::{self, EgoBody};
use crate::traffic::threshold::Mode;
use crate::vehicle::bicycle::BicycleState;
use crate::vehicle::idm::{self, IdmParams, Leader};
use crate::world::{CarId, CarState};
use std::collections::{BTreeMap, BTreeSet};

/// The episode's metrics (see the module header); `None` where nothing was measured.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EpisodeMetrics {
    /// Minimum time-to-collision with the car ahead or behind while merging, s (closing only).
    pub min_ttc_s: Option<f64>,
    /// Minimum time headway to the car ahead or of the car behind while merging, s.
    pub min_headway_s: Option<f64>,
    /// Strongest deceleration of the rear car while the ego merges, m/s² (positive).
    pub rear_max_decel_mps2: Option<f64>,
    /// Strongest deceleration of any target-lane car within range while the ego merges, m/s².
    pub traffic_max_decel_mps2: Option<f64>,
    /// Strongest braking the ego imposed on a target-lane car, m/s² (its
    /// deceleration minus its own model's without the ego; see the module header).
    pub imposed_max_decel_mps2: Option<f64>,
    /// Smallest time headway between the ego and the car ahead of or behind it
    /// once its whole body is in the target lane, s.
    pub merged_headway_s: Option<f64>,
    /// Seconds lost by target-lane cars within the sensing range against the
    /// traffic's own speed, s (`None` when that speed is not known).
    pub traffic_delay_s: Option<f64>,
    /// Distinct cars that yielded to the ego (threshold model's Yield).
    pub cars_yielded: u32,
    /// Largest |d(acceleration)/dt| of the ego, m/s³.
    pub ego_max_jerk_mps3: Option<f64>,
    /// Largest |lateral acceleration| of the ego (speed × yaw rate), m/s².
    pub ego_max_lat_accel_mps2: Option<f64>,
}

/// One judged step, as the metrics need it.
#[derive(Debug, Clone, Copy)]
pub struct MetricStep<'a> {
    /// Step length, s.
    pub dt_s: f64,
    /// The ego after the step.
    pub ego: &'a BicycleState,
    /// Its body.
    pub body: &'a EgoBody,
    /// Ego length, m.
    pub ego_length_m: f64,
    /// Target-lane cars within the sensing range, sorted by `s`.
    pub cars: &'a [CarState],
    /// The rear car and its mode this step, if any.
    pub rear: Option<(CarId, Mode)>,
    /// The traffic's own speed now, m/s (`None`: not known).
    pub reference_speed_mps: Option<f64>,
    /// The ego's turn over the step, rad, where the episode knows it better
    /// than the road frame's headings do (on its approach, in world
    /// coordinates: far from a curved road the road frame's heading jumps at
    /// the road's polyline corners); `None`: from the road-frame headings.
    pub turn_rad: Option<f64>,
}

/// The hardest braking a car's own model is taken to command without the
/// ego, m/s² (SUMO's emergency deceleration of a passenger car).
pub const WITHOUT_EGO_MAX_DECEL_MPS2: f64 = 9.0;

/// Accumulates [`EpisodeMetrics`] over the steps.
#[derive(Debug, Clone, Default)]
pub struct MetricsAccumulator {
    m: EpisodeMetrics,
    merging: bool,
    yielded: BTreeSet<CarId>,
    delay_s: f64,
    delay_known: bool,
    last: Option<(f64, f64, f64)>,
    /// Each car's own car-following parameters, as met.
    own: BTreeMap<CarId, IdmParams>,
    /// The acceleration each car's own model commanded without the ego, m/s²,
    /// in the state at the start of the coming step.
    without_ego: BTreeMap<CarId, f64>,
}

fn keep_min(slot: &mut Option<f64>, v: f64) {
    if v.is_finite() {
        *slot = Some(slot.map_or(v, |s| s.min(v)));
    }
}

fn keep_max(slot: &mut Option<f64>, v: f64) {
    if v.is_finite() {
        *slot = Some(slot.map_or(v, |s| s.max(v)));
    }
}

impl MetricsAccumulator {
    /// A fresh accumulator.
    pub fn new() -> Self {
        Self {
            delay_known: true,
            ..Self::default()
        }
    }

    /// Records `car`'s own car-following parameters (cars not met count as default IDM).
    pub fn meet(&mut self, car: CarId, own: IdmParams) {
        self.own.insert(car, own);
    }

    /// Takes one judged step.
    pub fn step(&mut self, s: &MetricStep) {
        self.ego_dynamics(s);
        self.imposed_braking(s);
        if let Some((car, Mode::Yield)) = s.rear {
            self.yielded.insert(car);
        }
        match s.reference_speed_mps {
            Some(v_ref) if v_ref > 0.0 => {
                for c in s.cars {
                    self.delay_s += s.dt_s * (1.0 - c.speed_mps / v_ref).max(0.0);
                }
            }
            _ => self.delay_known = false,
        }
        self.merging |= s.body.corners().iter().any(|&(_, d)| d > 0.0);
        if self.merging {
            self.criticality(s);
        }
    }

    /// Compares each car's acceleration over this step with its own model's
    /// command without the ego at the step's start, then records that command
    /// for the next step.
    fn imposed_braking(&mut self, s: &MetricStep) {
        for c in s.cars {
            if let Some(&without) = self.without_ego.get(&c.id) {
                let imposed = without.min(0.0) - c.accel_mps2.min(0.0);
                keep_max(&mut self.m.imposed_max_decel_mps2, imposed.max(0.0));
            }
        }
        let ego_front = s.ego.x_m + s.ego_length_m / 2.0;
        self.without_ego.clear();
        for (i, c) in s.cars.iter().enumerate() {
            if c.front_s_m() > ego_front {
                continue;
            }
            let own = self.own.get(&c.id).copied().unwrap_or_default();
            let leader = s.cars.get(i + 1).map(|l| Leader::car(l, c.front_s_m()));
            let a = idm::acceleration_mps2(&own, c.speed_mps, leader);
            self.without_ego
                .insert(c.id, a.clamp(-WITHOUT_EGO_MAX_DECEL_MPS2, own.max_accel_mps2));
        }
    }

    fn ego_dynamics(&mut self, s: &MetricStep) {
        let e = s.ego;
        if let Some((speed, heading, accel)) = self.last {
            let a = (e.speed_mps - speed) / s.dt_s;
            keep_max(&mut self.m.ego_max_jerk_mps3, ((a - accel) / s.dt_s).abs());
            let turn = s
                .turn_rad
                .unwrap_or_else(|| crate::vehicle::bicycle::wrap_pi(e.heading_rad - heading));
            let yaw_rate = turn / s.dt_s;
            keep_max(&mut self.m.ego_max_lat_accel_mps2, (e.speed_mps * yaw_rate).abs());
            self.last = Some((e.speed_mps, e.heading_rad, a));
        } else {
            self.last = Some((e.speed_mps, e.heading_rad, 0.0));
        }
    }

    fn criticality(&mut self, s: &MetricStep) {
        let e = s.ego;
        let (front, rear) = (e.x_m + s.ego_length_m / 2.0, e.x_m - s.ego_length_m / 2.0);
        // Only cars whose path the ego's body is in: a car 1 m beside the
        // ego's corner is no conflict, however small the gap along the road.
        let reach = s
            .body
            .corners()
            .iter()
            .map(|&(_, d)| d)
            .fold(f64::NEG_INFINITY, f64::max);
        let in_path = |c: &&CarState| contact::in_path(reach, c.d_m, c.width_m);
        let ahead = s
            .cars
            .iter()
            .filter(in_path)
            .filter(|c| c.rear_s_m() >= front)
            .min_by(|a, b| a.s_m.total_cmp(&b.s_m));
        let behind = s
            .cars
            .iter()
            .filter(in_path)
            .filter(|c| c.front_s_m() <= rear)
            .max_by(|a, b| a.s_m.total_cmp(&b.s_m));
        if let Some(a) = ahead {
            let gap = a.rear_s_m() - front;
            if e.speed_mps > 0.0 {
                keep_min(&mut self.m.min_headway_s, gap / e.speed_mps);
            }
            if e.speed_mps > a.speed_mps {
                keep_min(&mut self.m.min_ttc_s, gap / (e.speed_mps - a.speed_mps));
            }
        }
        let wholly_in = s.body.corners().iter().all(|&(_, d)| d > 0.0);
        if let (Some(a), true) = (ahead, wholly_in) {
            if e.speed_mps > 0.0 {
                keep_min(&mut self.m.merged_headway_s, (a.rear_s_m() - front) / e.speed_mps);
            }
        }
        if let Some(b) = behind {
            let gap = rear - b.front_s_m();
            if b.speed_mps > 0.0 {
                keep_min(&mut self.m.min_headway_s, gap / b.speed_mps);
                if wholly_in {
                    keep_min(&mut self.m.merged_headway_s, gap / b.speed_mps);
                }
            }
            if b.speed_mps > e.speed_mps {
                keep_min(&mut self.m.min_ttc_s, gap / (b.speed_mps - e.speed_mps));
            }
        }
        for c in s.cars {
            keep_max(&mut self.m.traffic_max_decel_mps2, (-c.accel_mps2).max(0.0));
            if s.rear.is_some_and(|(r, _)| r == c.id) {
                keep_max(&mut self.m.rear_max_decel_mps2, (-c.accel_mps2).max(0.0));
            }
        }
    }

    /// The metrics of the steps taken.
    pub fn finish(mut self) -> EpisodeMetrics {
        self.m.cars_yielded = self.yielded.len() as u32;
        self.m.traffic_delay_s = self.delay_known.then_some(self.delay_s);
        self.m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::car_at;

    fn ego(x_m: f64, d_m: f64, speed_mps: f64, heading_rad: f64) -> BicycleState {
        BicycleState {
            x_m,
            y_m: d_m,
            heading_rad,
            speed_mps,
            steer_rad: 0.0,
        }
    }

    fn car(id: u32, s_m: f64, speed_mps: f64, accel_mps2: f64) -> CarState {
        CarState {
            speed_mps,
            accel_mps2,
            ..car_at(id, s_m)
        }
    }

    fn feed(acc: &mut MetricsAccumulator, e: &BicycleState, cars: &[CarState], rear: Option<(CarId, Mode)>) {
        let body = EgoBody::new(e.x_m, e.y_m, e.heading_rad, 4.8, 1.9);
        acc.step(&MetricStep {
            dt_s: 0.1,
            ego: e,
            body: &body,
            ego_length_m: 4.8,
            cars,
            rear,
            reference_speed_mps: Some(5.0),
            turn_rad: None,
        });
    }

    #[test]
    fn criticality_counts_only_once_the_body_reaches_over_and_is_computed_by_hand() {
        let mut acc = MetricsAccumulator::new();
        // In its lane (body reaches to −1.85 + 0.95 = −0.9): nothing counts yet,
        // though the car ahead is close and the car behind brakes hard.
        let cars = [car(1, 0.0, 6.0, -4.0), car(2, 12.0, 4.0, 0.0)];
        feed(
            &mut acc,
            &ego(6.0, -1.85, 5.0, 0.0),
            &cars,
            Some((CarId(1), Mode::Block)),
        );
        // Over the marking and in the cars' path (centre +0.2: reach 1.15, the
        // cars' near side at 0.9). Ego 5 m/s at s = 6, front
        // 8.4, rear 3.6. Ahead: rear at 12 − 2.4 = 9.6, gap 1.2 m, closing at
        // 5 − 4 = 1 m/s → TTC 1.2 s, headway 1.2 / 5 = 0.24 s. Behind: front at
        // 2.4, gap 1.2 m, its speed 6 → headway 0.2 s, closing 1 m/s → TTC 1.2 s.
        let cars = [car(1, 0.0, 6.0, -2.5), car(2, 12.0, 4.0, -1.0)];
        feed(&mut acc, &ego(6.0, 0.2, 5.0, 0.0), &cars, Some((CarId(1), Mode::Yield)));
        let m = acc.finish();
        assert!((m.min_ttc_s.unwrap() - 1.2).abs() < 1e-12, "{m:?}");
        assert!((m.min_headway_s.unwrap() - 0.2).abs() < 1e-12, "{m:?}");
        assert_eq!(
            m.rear_max_decel_mps2,
            Some(2.5),
            "the 4 m/s² before the crossing does not count"
        );
        assert_eq!(m.traffic_max_decel_mps2, Some(2.5));
        assert_eq!(m.cars_yielded, 1);
    }

    #[test]
    fn delay_jerk_and_lateral_acceleration_by_hand() {
        let mut acc = MetricsAccumulator::new();
        // Two steps of two cars at 4 and 5 m/s against 5 m/s: 0.1 × 0.2 each step.
        let cars = [car(1, -20.0, 4.0, 0.0), car(2, 20.0, 5.0, 0.0)];
        feed(&mut acc, &ego(0.0, -1.85, 5.0, 0.0), &cars, None);
        // +0.1 m/s in 0.1 s: a = 1 m/s², jerk 10 m/s³; heading +0.01 rad in 0.1 s
        // at 5.1 m/s: lateral 0.51 m/s².
        feed(&mut acc, &ego(0.5, -1.85, 5.1, 0.01), &cars, None);
        let m = acc.finish();
        assert!((m.traffic_delay_s.unwrap() - 0.04).abs() < 1e-12, "{m:?}");
        assert!((m.ego_max_jerk_mps3.unwrap() - 10.0).abs() < 1e-9, "{m:?}");
        assert!((m.ego_max_lat_accel_mps2.unwrap() - 0.51).abs() < 1e-9, "{m:?}");
        assert_eq!(
            (m.min_ttc_s, m.cars_yielded),
            (None, 0),
            "never over the marking, nobody yielded"
        );
        let mut unknown = MetricsAccumulator::new();
        let body = EgoBody::new(0.0, -1.85, 0.0, 4.8, 1.9);
        unknown.step(&MetricStep {
            dt_s: 0.1,
            ego: &ego(0.0, -1.85, 5.0, 0.0),
            body: &body,
            ego_length_m: 4.8,
            cars: &cars,
            rear: None,
            reference_speed_mps: None,
            turn_rad: None,
        });
        assert_eq!(unknown.finish().traffic_delay_s, None);
    }

    #[test]
    fn imposed_braking_is_braking_beyond_what_the_cars_own_model_asks_by_hand() {
        let mut acc = MetricsAccumulator::new();
        acc.meet(CarId(1), IdmParams::default());
        acc.meet(CarId(2), IdmParams::default());
        let e = ego(20.0, -1.85, 5.0, 0.0);
        // Car 1 at 5 m/s, 1.2 m behind car 2 (its IDM brakes at the 9 m/s²
        // cap); car 2 on a free road (IDM accelerates). Neither brakes yet.
        let at = |a1: f64, a2: f64| [car(1, 0.0, 5.0, a1), car(2, 6.0, 5.0, a2)];
        feed(&mut acc, &e, &at(0.0, 0.0), None);
        assert_eq!(
            acc.clone().finish().imposed_max_decel_mps2,
            None,
            "nothing to compare yet"
        );
        // Car 1 brakes 9 m/s², as its own model does: nothing imposed. Car 2
        // brakes 3 m/s² where its own model would accelerate: 3 imposed.
        feed(&mut acc, &e, &at(-9.0, -3.0), None);
        assert_eq!(acc.clone().finish().imposed_max_decel_mps2, Some(3.0));
        // A car whose front is ahead of the ego's front cannot be braking for it.
        let mut ahead = MetricsAccumulator::new();
        let behind_the_car = ego(-10.0, -1.85, 5.0, 0.0);
        feed(&mut ahead, &behind_the_car, &at(0.0, 0.0), None);
        feed(&mut ahead, &behind_the_car, &at(-9.0, -3.0), None);
        assert_eq!(ahead.finish().imposed_max_decel_mps2, None);
    }

    #[test]
    fn the_merged_headway_counts_only_with_the_whole_body_in_the_target_lane() {
        let mut acc = MetricsAccumulator::new();
        // Crossing (centre at 0.2): headway 0.2 s to the car behind, but not "merged".
        let cars = [car(1, 0.0, 6.0, 0.0), car(2, 12.0, 4.0, 0.0)];
        feed(&mut acc, &ego(6.0, 0.2, 5.0, 0.0), &cars, None);
        assert_eq!(acc.clone().finish().merged_headway_s, None);
        // Wholly in (centre at 1.85): behind 1.2 m at 6 m/s = 0.2 s; ahead 1.2 m at 5 m/s = 0.24 s.
        feed(&mut acc, &ego(6.0, 1.85, 5.0, 0.0), &cars, None);
        let m = acc.finish();
        assert!((m.merged_headway_s.expect("in") - 0.2).abs() < 1e-12, "{m:?}");
    }
}
