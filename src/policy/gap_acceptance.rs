//! Gap acceptance, the paper's "wait indefinitely" baseline: drive in the ego
//! lane at traffic speed; when a gap of ego length plus margins is visible, line
//! up with it; merge only while that gap is alongside and its follower is not
//! closing in (else steer back, rolling at a crawl past the waiting position
//! while the body is across the marking, since a standing car cannot steer);
//! otherwise stop before the end of the ego lane and wait. With `b_safe_mps2`
//! it is MOBIL-like: a gap is also refused while its follower's car-following
//! model, with the ego as its leader, would brake harder than that for it.

use super::EgoPolicy;
use crate::checks::{in_range, ParamError};
use crate::geom::contact::EgoBody;
use crate::vehicle::bicycle::{BicycleInput, BicycleParams};
use crate::vehicle::idm::{self, EgoAhead, IdmParams, Leader};
use crate::vehicle::tracking::{self, TrackingGains};
use crate::world::{CarState, WorldView};
use serde::{Deserialize, Serialize};

/// Speed at which an ego whose body is across the marking rolls while it steers
/// back to its lane with no gap alongside, m/s.
const BACK_OUT_ROLL_MPS: f64 = 1.0;
/// Room an ego backing out keeps to the end of its lane and to the car ahead, m.
const BACK_OUT_GAP_M: f64 = 1.0;
/// A car is in the ego's path when its body is within this of the ego's far
/// side laterally, m.
const PATH_MARGIN_M: f64 = 0.1;

/// Parameters of gap acceptance.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct GapAcceptanceParams {
    /// Free space wanted ahead of the ego's front bumper, m.
    pub front_margin_m: f64,
    /// Free space wanted behind the ego's rear bumper, m.
    pub rear_margin_m: f64,
    /// Distance of the waiting position's front bumper from the ego lane's end, m
    /// (room left to merge from standstill).
    pub stop_margin_m: f64,
    /// A gap is refused while its follower closes on the ego faster than this, m/s.
    pub closing_speed_mps: f64,
    /// A gap is refused while its follower accelerates harder than this, m/s².
    pub closing_accel_mps2: f64,
    /// MOBIL's safety criterion, m/s² (positive): a gap is refused while its
    /// follower, with the ego as its leader, would brake harder than this
    /// beyond its braking for its own leader (its car-following model: the
    /// planner's prediction IDM or ACC). Absent: off.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub b_safe_mps2: Option<f64>,
}

impl GapAcceptanceParams {
    /// Checks every key of `[gap_acceptance]`.
    pub fn validate(&self) -> Result<(), ParamError> {
        in_range("front_margin_m", self.front_margin_m, 0.0, 50.0)?;
        in_range("rear_margin_m", self.rear_margin_m, 0.0, 50.0)?;
        in_range("stop_margin_m", self.stop_margin_m, 0.0, 50.0)?;
        in_range("closing_speed_mps", self.closing_speed_mps, 0.0, 50.0)?;
        in_range("closing_accel_mps2", self.closing_accel_mps2, 0.0, 50.0)?;
        if let Some(b) = self.b_safe_mps2 {
            crate::checks::in_range_above("b_safe_mps2", b, 0.0, 9.0)?;
        }
        Ok(())
    }
}

impl Default for GapAcceptanceParams {
    fn default() -> Self {
        Self {
            front_margin_m: 1.0,
            rear_margin_m: 1.0,
            stop_margin_m: 15.0,
            closing_speed_mps: 0.3,
            closing_accel_mps2: 0.3,
            b_safe_mps2: None,
        }
    }
}

/// The free stretch between two consecutive target-lane cars, with margins taken off.
#[derive(Debug, Clone, Copy, PartialEq)]
struct FreeStretch {
    rear_s_m: f64,
    front_s_m: f64,
    speed_mps: f64,
    follower_speed_mps: f64,
    follower_accel_mps2: f64,
    /// The follower's front bumper `s`, m.
    follower_front_s_m: f64,
    /// The follower's own leader (the gap's leader).
    leader: Leader,
}

impl FreeStretch {
    fn centre_s_m(&self) -> f64 {
        (self.rear_s_m + self.front_s_m) / 2.0
    }
}

/// The gap-acceptance policy.
#[derive(Debug, Clone)]
pub struct GapAcceptance {
    params: GapAcceptanceParams,
    bike: BicycleParams,
    gains: TrackingGains,
    follower_model: IdmParams,
}

/// The hardest braking gap acceptance counts a follower's model as asking, m/s².
const FOLLOWER_MAX_DECEL_MPS2: f64 = 9.0;

impl GapAcceptance {
    /// A policy for an ego with bicycle limits `bike`; followers are judged
    /// with the default IDM (see [`GapAcceptance::judging_followers_with`]).
    pub fn new(params: GapAcceptanceParams, bike: BicycleParams) -> Self {
        Self {
            params,
            bike,
            gains: TrackingGains::default(),
            follower_model: IdmParams::default(),
        }
    }

    /// The same policy judging a gap's follower (`b_safe_mps2`) with `model`
    /// (its desired speed raised above the follower's speed where lower).
    pub fn judging_followers_with(self, model: IdmParams) -> Self {
        Self {
            follower_model: model,
            ..self
        }
    }

    /// Whether merging into `g` now asks of its follower no more braking than
    /// `b_safe_mps2` (always, with it off).
    fn considerate(&self, g: &FreeStretch, ego: &crate::world::EgoState, ego_length_m: f64) -> bool {
        let Some(b_safe) = self.params.b_safe_mps2 else {
            return true;
        };
        let v = g.follower_speed_mps;
        let model = IdmParams {
            desired_speed_mps: self.follower_model.desired_speed_mps.max(v * 1.2 + 0.1),
            ..self.follower_model
        };
        let own = idm::acceleration_mps2(&model, v, Some(g.leader));
        let behind_ego =
            EgoAhead::new(ego.s_m, ego_length_m, ego.speed_mps, ego.heading_rad).leader_of(g.follower_front_s_m);
        let demand = idm::acceleration_mps2(&model, v, Some(behind_ego));
        idm::imposed_braking_mps2(own, demand, FOLLOWER_MAX_DECEL_MPS2) <= b_safe
    }

    fn stretches(&self, cars: &[CarState], ego_length_m: f64) -> Vec<FreeStretch> {
        cars.windows(2)
            .map(|w| FreeStretch {
                rear_s_m: w[0].front_s_m() + self.params.rear_margin_m,
                front_s_m: w[1].rear_s_m() - self.params.front_margin_m,
                speed_mps: (w[0].speed_mps + w[1].speed_mps) / 2.0,
                follower_speed_mps: w[0].speed_mps,
                follower_accel_mps2: w[0].accel_mps2,
                follower_front_s_m: w[0].front_s_m(),
                leader: Leader::car(&w[1], w[0].front_s_m()),
            })
            .filter(|g| g.front_s_m - g.rear_s_m >= ego_length_m)
            .collect()
    }
}

impl EgoPolicy for GapAcceptance {
    fn act(&mut self, view: &WorldView) -> BicycleInput {
        let ego = view.ego;
        let half = view.ego_length_m / 2.0;
        let stretches = self.stretches(view.cars, view.ego_length_m);
        let stop_centre_s = view.road.ego_lane_end_s_m - self.params.stop_margin_m - half;
        // Merge only into a gap alongside whose follower is not closing in.
        let alongside = stretches.iter().find(|g| {
            g.rear_s_m <= ego.s_m - half
                && ego.s_m + half <= g.front_s_m
                && g.follower_speed_mps - ego.speed_mps <= self.params.closing_speed_mps
                && g.follower_accel_mps2 <= self.params.closing_accel_mps2
                && self.considerate(g, &ego, view.ego_length_m)
        });
        let nearest = stretches.iter().min_by(|a, b| {
            (a.centre_s_m() - ego.s_m)
                .abs()
                .total_cmp(&(b.centre_s_m() - ego.s_m).abs())
        });
        let (target_d, mut accel) = match (alongside, nearest) {
            (Some(g), _) => (
                view.road.target_lane_d_m,
                tracking::accel_towards_point(&self.gains, ego.s_m, ego.speed_mps, g.centre_s_m(), g.speed_mps),
            ),
            (None, Some(g)) => (
                view.road.ego_lane_d_m,
                tracking::accel_towards_point(
                    &self.gains,
                    ego.s_m,
                    ego.speed_mps,
                    g.centre_s_m().min(stop_centre_s),
                    g.speed_mps,
                ),
            ),
            (None, None) => (
                view.road.ego_lane_d_m,
                tracking::accel_towards_speed(&self.gains, ego.speed_mps, view.road.traffic_speed_mps),
            ),
        };
        // The body's far side towards the target lane, its heading included.
        let (_, _, _, far_edge_d) =
            EgoBody::new(ego.s_m, ego.d_m, ego.heading_rad, view.ego_length_m, view.ego_width_m).bounds();
        if far_edge_d > 0.0 && alongside.is_none() {
            // Steering back with the body across the marking: a standing car
            // cannot steer, so roll on at a crawl past the waiting position,
            // short of the lane's end and of the car ahead in the ego's path.
            accel = accel.max(tracking::accel_towards_speed(
                &self.gains,
                ego.speed_mps,
                BACK_OUT_ROLL_MPS,
            ));
            let car_ahead_stop = view
                .cars
                .iter()
                .filter(|c| c.rear_s_m() > ego.s_m && c.d_m - c.width_m / 2.0 < far_edge_d + PATH_MARGIN_M)
                .map(|c| c.rear_s_m() - BACK_OUT_GAP_M - half)
                .fold(f64::INFINITY, f64::min);
            let stop = (view.road.ego_lane_end_s_m - BACK_OUT_GAP_M - half).min(car_ahead_stop);
            if let Some(brake) = tracking::accel_to_stop_at(ego.s_m, ego.speed_mps, stop, 0.5) {
                accel = accel.min(brake);
            }
        } else if ego.d_m - view.ego_width_m / 2.0 < 0.0 {
            // Never run into the end of the ego lane while any of the body is still in it.
            if let Some(brake) = tracking::accel_to_stop_at(ego.s_m, ego.speed_mps, stop_centre_s, 1.0) {
                accel = accel.min(brake);
            }
        }
        BicycleInput {
            accel_mps2: accel,
            steer_rad: tracking::steer_towards_offset(
                &self.bike,
                &self.gains,
                ego.d_m,
                ego.heading_rad,
                ego.speed_mps,
                target_d,
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::EgoState;

    use crate::test_support::{car_at as car, road};

    fn view(cars: &[CarState], s: f64) -> WorldView<'_> {
        WorldView {
            time_s: 0.0,
            ego: EgoState {
                s_m: s,
                d_m: -1.85,
                speed_mps: 5.0,
                ..Default::default()
            },
            ego_length_m: 4.8,
            ego_width_m: 1.9,
            cars,
            road: road(),
        }
    }

    #[test]
    fn steers_over_only_when_a_big_enough_gap_is_alongside() {
        let mut p = GapAcceptance::new(GapAcceptanceParams::default(), BicycleParams::default());
        // Gap of 9.6 m between cars centred at 40 and 54.4: free 45.4+1 .. 49.6-1.
        let open = [car(1, 40.0), car(0, 54.4)];
        let cmd = p.act(&view(&open, 47.2));
        assert!(cmd.steer_rad > 0.0, "merges into the open gap");
        // Dense: 2.4 m gaps everywhere: never steers towards the target lane.
        let dense: Vec<CarState> = (0..8).map(|i| car(i, 100.0 - 7.2 * f64::from(i))).rev().collect();
        let cmd = p.act(&view(&dense, 70.0));
        assert!(cmd.steer_rad <= 0.0);
    }

    #[test]
    fn a_standing_ego_across_the_marking_rolls_to_steer_back_short_of_the_car_ahead() {
        let mut p = GapAcceptance::new(GapAcceptanceParams::default(), BicycleParams::default());
        let dense: Vec<CarState> = (0..8).map(|i| car(i, 200.0 - 7.2 * f64::from(i))).rev().collect();
        let mut v = view(&dense, 184.9);
        v.ego.speed_mps = 0.0;
        v.ego.d_m = -0.75;
        let cmd = p.act(&v);
        assert!(cmd.accel_mps2 > 0.0, "rolls, got {}", cmd.accel_mps2);
        assert!(cmd.steer_rad < 0.0, "back towards its lane, got {}", cmd.steer_rad);
        v.ego.d_m = -1.3;
        v.ego.heading_rad = 0.3;
        let cmd = p.act(&v);
        assert!(
            cmd.accel_mps2 > 0.0,
            "its nose across, it rolls, got {}",
            cmd.accel_mps2
        );
        v.ego.d_m = -1.85;
        v.ego.heading_rad = 0.0;
        let cmd = p.act(&v);
        assert!(cmd.accel_mps2 <= 0.0, "in its lane it waits, got {}", cmd.accel_mps2);
        // Deep across, the car ahead's rear 1.5 m ahead of the ego's front: it brakes.
        let ahead = [car(0, 184.9 + 2.4 + 1.5 + 2.4)];
        let mut v = view(&ahead, 184.9);
        v.ego.speed_mps = 1.0;
        v.ego.d_m = 0.0;
        let cmd = p.act(&v);
        assert!(
            cmd.accel_mps2 < 0.0,
            "keeps behind the car ahead, got {}",
            cmd.accel_mps2
        );
    }

    #[test]
    fn with_b_safe_a_gap_whose_follower_would_brake_hard_is_refused_mobil_like() {
        // The open gap above: the follower's front 2.4 m behind the ego's rear
        // at the ego's speed. Its IDM (T = 1 s, s0 = 1 m) asks s* = 6 m and
        // brakes 1.5 (1 − 0.5⁴ − (6/2.4)²) ≈ −8 m/s² for the ego; ACC about −2.
        let open = [car(1, 40.0), car(0, 54.4)];
        let considerate = GapAcceptanceParams {
            b_safe_mps2: Some(4.0),
            ..GapAcceptanceParams::default()
        };
        let mut idm = GapAcceptance::new(considerate, BicycleParams::default());
        assert!(idm.act(&view(&open, 47.2)).steer_rad <= 0.0, "IDM follower: refused");
        let mut acc = GapAcceptance::new(considerate, BicycleParams::default()).judging_followers_with(IdmParams {
            coolness: idm::ACC_COOLNESS,
            ..IdmParams::default()
        });
        assert!(acc.act(&view(&open, 47.2)).steer_rad > 0.0, "ACC follower: accepted");
        let mut off = GapAcceptance::new(GapAcceptanceParams::default(), BicycleParams::default());
        assert!(off.act(&view(&open, 47.2)).steer_rad > 0.0, "off: accepted");
    }

    #[test]
    fn stops_before_the_lane_end() {
        let mut p = GapAcceptance::new(GapAcceptanceParams::default(), BicycleParams::default());
        let cmd = p.act(&view(&[], 175.0));
        assert!(cmd.accel_mps2 < -1.0, "brakes, got {}", cmd.accel_mps2);
    }
}
