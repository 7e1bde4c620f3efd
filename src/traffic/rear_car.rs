//! Applying the threshold model each step: find the rear car (the target-lane
//! car behind the ego, whether or not a car ahead of the ego is in view), give
//! it the acceleration of its mode, and hand a car that stops being the rear car
//! back to SUMO's own IDM. Every other car is left to SUMO.

use super::queue::QueuedCar;
use super::threshold::{self, Mode, RearSituation, ThresholdParams, Thresholds};
use super::CarKind;
use crate::geom::contact::reach_d_m;
use crate::seeds;
use crate::vehicle::idm::{EgoAhead, IdmParams, Leader};
use crate::world::{CarId, CarState, EgoState};
use std::collections::{BTreeMap, BTreeSet};

/// What the traffic model decided for the rear car this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RearDecision {
    /// The rear car.
    pub car: CarId,
    /// Its leader (`None`: no car ahead of the ego in view, a free road).
    pub leader: Option<CarId>,
    /// Its mode.
    pub mode: Mode,
    /// Its thresholds.
    pub thresholds: Thresholds,
    /// Commanded acceleration, m/s².
    pub accel_mps2: f64,
}

/// One step of traffic control.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrafficStep {
    /// Accelerations to impose this step: (car, m/s²).
    pub accelerations: Vec<(CarId, f64)>,
    /// Cars to hand back to SUMO.
    pub releases: Vec<CarId>,
    /// Former rear cars still driven by their own IDM from Rust until they settle.
    pub handing_back: Vec<CarId>,
    /// The rear car's decision, if there is a rear car.
    pub rear: Option<RearDecision>,
}

/// A traffic model applied on top of SUMO's.
pub trait TrafficModel {
    /// Decides this step's overrides from the ego and the observed cars (sorted by `s`).
    fn control(
        &mut self,
        ego: &EgoState,
        ego_length_m: f64,
        ego_width_m: f64,
        cars: &[CarState],
        dt_s: f64,
    ) -> TrafficStep;

    /// Learns what a car is as the simulator has it (a car of the user's
    /// demand, met for the first time): its vehicle type, and its own IDM
    /// unless one is known already.
    fn meet(&mut self, _car: CarId, _kind: &CarKind) {}
}

/// A traffic model borrowed is a traffic model (an episode may hold either).
impl<M: TrafficModel + ?Sized> TrafficModel for &mut M {
    fn control(
        &mut self,
        ego: &EgoState,
        ego_length_m: f64,
        ego_width_m: f64,
        cars: &[CarState],
        dt_s: f64,
    ) -> TrafficStep {
        (**self).control(ego, ego_length_m, ego_width_m, cars, dt_s)
    }
    fn meet(&mut self, car: CarId, kind: &CarKind) {
        (**self).meet(car, kind)
    }
}

/// SUMO's IDM alone: no overrides.
impl TrafficModel for () {
    fn control(&mut self, _: &EgoState, _: f64, _: f64, _: &[CarState], _: f64) -> TrafficStep {
        TrafficStep::default()
    }
}

/// Where a car's thresholds come from.
#[derive(Debug, Clone, PartialEq)]
pub enum ThresholdSource {
    /// Drawn from each car's own stream under this master seed.
    PerCar {
        /// Master seed.
        seed: u64,
        /// Ranges.
        params: ThresholdParams,
    },
    /// The same thresholds for every car (scripted experiments and tests).
    Fixed(Thresholds),
}

impl ThresholdSource {
    /// Whether some vehicle types draw from ranges of their own.
    pub fn has_vtype_ranges(&self) -> bool {
        matches!(self, ThresholdSource::PerCar { params, .. } if !params.vtypes.is_empty())
    }

    /// The thresholds of car `car` of SUMO vehicle type `vtype` (a pure
    /// function of the source, the car and its type: the type's own ranges if
    /// `[threshold.vtypes]` has them).
    pub fn of(&self, car: CarId, vtype: Option<&str>) -> Thresholds {
        match self {
            ThresholdSource::PerCar { seed, params } => {
                Thresholds::sample(&params.ranges_of(vtype), &mut seeds::car_stream(*seed, car.0))
            }
            ThresholdSource::Fixed(t) => *t,
        }
    }
}

/// How far towards the target lane the ego's body reaches, m: the largest `d`
/// of its (possibly yawed) box.
pub fn ego_reach_towards_target_m(ego: &EgoState, length_m: f64, width_m: f64) -> f64 {
    reach_d_m(ego.d_m, ego.heading_rad, length_m, width_m)
}

/// Indices `(rear, leader)` in `cars` (sorted by `s`) of the car behind the ego
/// and the car ahead of it (`None` when no car ahead is in view: the rear car
/// stays the rear car, on a free road, and is not handed to SUMO, which does not
/// see an ego beside it).
pub fn rear_pair(cars: &[CarState], ego_s_m: f64) -> Option<(usize, Option<usize>)> {
    let rear = cars.iter().rposition(|c| c.s_m <= ego_s_m)?;
    Some((rear, (rear + 1 < cars.len()).then_some(rear + 1)))
}

/// Acceleration, m/s², of the car at `i` of `cars` (sorted by `s`) settling on
/// its own IDM `own` behind its leader before it goes back to SUMO, bounded as
/// the threshold model's commands are; `None` when it has no leader in view.
pub fn settling_accel_mps2(
    p: &ThresholdParams,
    own: &IdmParams,
    cars: &[CarState],
    i: usize,
    dt_s: f64,
) -> Option<f64> {
    let (f, leader) = (cars[i], cars.get(i + 1)?);
    let sit = RearSituation {
        speed_mps: f.speed_mps,
        leader: Leader::car(leader, f.front_s_m()),
        ego_as_leader: Leader::at(f64::INFINITY, 0.0),
        ego_in_path: false,
    };
    Some(threshold::acceleration_mps2(p, own, Mode::Ignore, &sit, dt_s))
}

/// One step of handing `car` back: its settling acceleration `accel` from Rust
/// while that asks for more than `handback_accel_mps2`, else a release to SUMO
/// (also when it has none). True when released.
pub fn settle_or_release(p: &ThresholdParams, car: CarId, accel: Option<f64>, step: &mut TrafficStep) -> bool {
    match accel {
        Some(a) if a.abs() > p.handback_accel_mps2 => {
            step.accelerations.push((car, a));
            step.handing_back.push(car);
            false
        }
        _ => {
            step.releases.push(car);
            true
        }
    }
}

/// The threshold model over a queue of cars.
#[derive(Debug, Clone)]
pub struct ThresholdTraffic {
    params: ThresholdParams,
    source: ThresholdSource,
    own_idm: BTreeMap<CarId, IdmParams>,
    /// Each met car's SUMO vehicle type.
    vtypes: BTreeMap<CarId, String>,
    thresholds: BTreeMap<CarId, Thresholds>,
    controlled: Option<CarId>,
    handing_back: BTreeSet<CarId>,
}

impl ThresholdTraffic {
    /// The model for `queue`, thresholds from `source`.
    pub fn new(params: ThresholdParams, source: ThresholdSource, queue: &[QueuedCar]) -> Self {
        Self {
            params,
            source,
            own_idm: queue.iter().map(|c| (c.id, c.idm)).collect(),
            vtypes: BTreeMap::new(),
            thresholds: BTreeMap::new(),
            controlled: None,
            handing_back: BTreeSet::new(),
        }
    }

    /// Where thresholds come from (for traces).
    pub fn source(&self) -> &ThresholdSource {
        &self.source
    }

    fn thresholds_of(&mut self, car: CarId) -> Thresholds {
        let source = &self.source;
        let vtype = self.vtypes.get(&car).map(String::as_str);
        *self.thresholds.entry(car).or_insert_with(|| source.of(car, vtype))
    }
}

impl ThresholdTraffic {
    /// Former rear cars: their own IDM from Rust until it asks for little
    /// acceleration, then back to SUMO. A car no longer observed goes back at once.
    fn hand_back(&mut self, cars: &[CarState], dt_s: f64, step: &mut TrafficStep) {
        let pending: Vec<CarId> = self.handing_back.iter().copied().collect();
        for car in pending {
            let at = cars.iter().position(|c| c.id == car);
            let own = self.own_idm.get(&car).copied().unwrap_or_default();
            let accel = at.and_then(|i| settling_accel_mps2(&self.params, &own, cars, i, dt_s));
            if settle_or_release(&self.params, car, accel, step) {
                self.handing_back.remove(&car);
            }
        }
    }
}

impl TrafficModel for ThresholdTraffic {
    fn meet(&mut self, car: CarId, kind: &CarKind) {
        self.own_idm.entry(car).or_insert(kind.idm);
        if let Some(t) = &kind.vtype {
            self.vtypes.insert(car, t.clone());
        }
    }

    fn control(
        &mut self,
        ego: &EgoState,
        ego_length_m: f64,
        ego_width_m: f64,
        cars: &[CarState],
        dt_s: f64,
    ) -> TrafficStep {
        let mut step = TrafficStep::default();
        let pair = rear_pair(cars, ego.s_m);
        if let Some((fi, li)) = pair {
            let (f, l) = (cars[fi], li.map(|li| cars[li]));
            let thresholds = self.thresholds_of(f.id);
            let mode = threshold::mode(&thresholds, ego.d_m);
            let own = self.own_idm.get(&f.id).copied().unwrap_or_default();
            let sit = RearSituation {
                speed_mps: f.speed_mps,
                leader: l.map_or(Leader::at(f64::INFINITY, 0.0), |l| Leader::car(&l, f.front_s_m())),
                ego_as_leader: EgoAhead::new(ego.s_m, ego_length_m, ego.speed_mps, ego.heading_rad)
                    .leader_of(f.front_s_m()),
                ego_in_path: ego_reach_towards_target_m(ego, ego_length_m, ego_width_m) > f.d_m - f.width_m / 2.0,
            };
            let accel = threshold::acceleration_mps2(&self.params, &own, mode, &sit, dt_s);
            step.accelerations.push((f.id, accel));
            step.rear = Some(RearDecision {
                car: f.id,
                leader: l.map(|l| l.id),
                mode,
                thresholds,
                accel_mps2: accel,
            });
        }
        let now = step.rear.map(|r| r.car);
        if let Some(prev) = self.controlled {
            if now != Some(prev) {
                self.handing_back.insert(prev);
            }
        }
        if let Some(n) = now {
            self.handing_back.remove(&n);
        }
        self.controlled = now;
        self.hand_back(cars, dt_s, &mut step);
        step
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::test_support::car_at as car;

    #[test]
    fn rear_car_is_the_one_behind_an_aligned_ego() {
        let cars = [car(3, 10.0), car(2, 17.2), car(1, 24.4)];
        assert_eq!(rear_pair(&cars, 20.0), Some((1, Some(2))));
        assert_eq!(rear_pair(&cars, 5.0), None, "nobody behind");
        assert_eq!(
            rear_pair(&cars, 30.0),
            Some((2, None)),
            "nobody ahead: still the rear car"
        );
    }

    #[test]
    fn a_car_that_stops_being_rear_is_released_once_settled() {
        let fixed = Thresholds {
            reaction_m: -1.0,
            yield_m: 0.0,
        };
        let mut m = ThresholdTraffic::new(ThresholdParams::default(), ThresholdSource::Fixed(fixed), &[]);
        // Spaced at the default IDM's equilibrium gap at 5 m/s.
        let eq = (1.0 + 5.0 * 1.0) / (1.0f64 - (5.0f64 / 10.0).powi(4)).sqrt();
        let pitch = 4.8 + eq;
        let cars = [car(3, 10.0), car(2, 10.0 + pitch), car(1, 10.0 + 2.0 * pitch)];
        let mut ego = EgoState {
            s_m: 12.0,
            d_m: -0.5,
            speed_mps: 5.0,
            ..Default::default()
        };
        let s1 = m.control(&ego, 4.8, 1.9, &cars, 0.1);
        assert_eq!(s1.rear.map(|r| (r.car, r.mode)), Some((CarId(3), Mode::Block)));
        assert!(s1.releases.is_empty());
        ego.s_m = 10.0 + pitch + 2.0;
        let s2 = m.control(&ego, 4.8, 1.9, &cars, 0.1);
        assert_eq!(s2.rear.map(|r| r.car), Some(CarId(2)));
        assert_eq!(
            s2.releases,
            vec![CarId(3)],
            "settled at equilibrium: straight back to SUMO"
        );
        // Ahead of every car in view: the last one is the rear car, on a free
        // road (SUMO would not see the ego beside it).
        ego.s_m = 60.0;
        let s3 = m.control(&ego, 4.8, 1.9, &cars, 0.1);
        assert_eq!(s3.rear.map(|r| (r.car, r.leader)), Some((CarId(1), None)));
        assert_eq!(s3.releases, vec![CarId(2)]);
        // Behind every car: no rear car, and the last rear car goes back.
        ego.s_m = 0.0;
        let s4 = m.control(&ego, 4.8, 1.9, &cars, 0.1);
        assert_eq!((s4.rear, s4.releases.clone()), (None, vec![CarId(1)]));
        let s5 = m.control(&ego, 4.8, 1.9, &cars, 0.1);
        assert!(s5.releases.is_empty() && s5.accelerations.is_empty());
    }

    #[test]
    fn a_former_rear_car_in_a_tight_gap_settles_under_rust_first() {
        let fixed = Thresholds {
            reaction_m: -1.0,
            yield_m: 0.0,
        };
        let mut m = ThresholdTraffic::new(ThresholdParams::default(), ThresholdSource::Fixed(fixed), &[]);
        // It blocked up to 1 m behind its leader; the ego then moves on.
        let cars = [car(3, 10.0), car(2, 15.8), car(1, 30.0)];
        let mut ego = EgoState {
            s_m: 12.0,
            d_m: -0.5,
            speed_mps: 5.0,
            ..Default::default()
        };
        m.control(&ego, 4.8, 1.9, &cars, 0.1);
        ego.s_m = 20.0;
        let s = m.control(&ego, 4.8, 1.9, &cars, 0.1);
        assert!(s.releases.is_empty());
        assert_eq!(s.handing_back, vec![CarId(3)]);
        let (_, a) = s
            .accelerations
            .iter()
            .find(|(i, _)| *i == CarId(3))
            .copied()
            .expect("driven");
        assert!(a < 0.0 && a >= -ThresholdParams::default().max_decel_mps2);
    }
}
