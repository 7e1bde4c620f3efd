//! Ego intentions as closed-loop controllers on the bicycle model (PLANNER.md
//! §4.5): track the target gap's centre longitudinally with the intention's
//! aggressiveness while steering to its lateral target; the fallback brakes and
//! returns to the ego lane centre (rolling slowly while any of the body is over
//! the marking: a standing car cannot steer). The same function drives the real ego and
//! the predicted one.

use super::params::{IntentionSpec, PlannerParams};
use crate::vehicle::bicycle::{BicycleInput, BicycleParams, BicycleState};
use crate::vehicle::tracking::{accel_to_stop_at, steer_towards_offset, TrackingGains};
use crate::world::{CarState, RoadInfo};

/// How far before the end of the ego lane an ego still partly in it must stop, m.
pub const WALL_MARGIN_M: f64 = 0.5;

/// Which controller drives the ego.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Controller {
    /// Intention `i` of the planner's list.
    Intention(usize),
    /// Brake and return to the ego lane centre.
    Fallback,
}

/// The target gap as the controller sees it at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GapTrack {
    /// Centre of the gap, m.
    pub centre_s_m: f64,
    /// Speed of the gap (mean of its two cars), m/s.
    pub speed_mps: f64,
    /// Rear of the nearest target-lane car ahead of the ego's centre, m (∞: none
    /// seen, or not looked for: only the fallback needs it).
    pub ahead_rear_s_m: f64,
}

/// The rear of the nearest car of `cars` ahead of `s_m` (∞ if none), m.
pub fn rear_ahead_of<'c>(s_m: f64, cars: impl IntoIterator<Item = &'c CarState>) -> f64 {
    cars.into_iter()
        .filter(|c| c.s_m > s_m)
        .map(CarState::rear_s_m)
        .fold(f64::INFINITY, f64::min)
}

/// How far behind the car ahead a backing-out fallback stops, m.
pub const FALLBACK_GAP_M: f64 = 1.0;

/// Everything fixed about the ego during an episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EgoModel {
    /// Bicycle limits.
    pub bike: BicycleParams,
    /// Length, m.
    pub length_m: f64,
    /// Width, m.
    pub width_m: f64,
    /// The road.
    pub road: RoadInfo,
}

/// The fallback's acceleration: brake — but with any of its body over the
/// marking, below `fallback_roll_mps` it rolls at that speed instead (a
/// standing car cannot steer home), stopping `FALLBACK_GAP_M` behind the car
/// ahead. Without a target gap in sight it only brakes.
fn fallback_accel(p: &PlannerParams, model: &EgoModel, ego: &BicycleState, gap: Option<GapTrack>) -> f64 {
    let over = ego.y_m + model.width_m / 2.0 > 0.0;
    match gap {
        Some(g) if over && ego.speed_mps < p.fallback_roll_mps => {
            let roll = ROLL_GAIN_PER_S * (p.fallback_roll_mps - ego.speed_mps);
            let stop = g.ahead_rear_s_m - FALLBACK_GAP_M - model.length_m / 2.0;
            accel_to_stop_at(ego.x_m, ego.speed_mps, stop, 0.5).map_or(roll, |brake| brake.min(roll))
        }
        _ if ego.speed_mps > 0.0 => -p.fallback_decel_mps2,
        _ => 0.0,
    }
}

/// Gain of the backing-out fallback's roll on its speed error, 1/s.
const ROLL_GAIN_PER_S: f64 = 0.5;

/// The input `controller` gives the ego in road-frame state `ego`, tracking `gap`
/// (if there is one; else holding the traffic speed).
pub fn command(
    p: &PlannerParams,
    model: &EgoModel,
    controller: Controller,
    ego: &BicycleState,
    gap: Option<GapTrack>,
) -> BicycleInput {
    let (target_d, mut accel) = match controller {
        Controller::Fallback => (model.road.ego_lane_d_m, fallback_accel(p, model, ego, gap)),
        Controller::Intention(i) => {
            let spec: &IntentionSpec = &p.intentions[i];
            let accel = match gap {
                Some(g) => {
                    let track = spec.position_gain_per_s2 * (g.centre_s_m - ego.x_m)
                        + spec.speed_gain_per_s * (g.speed_mps - ego.speed_mps);
                    // A gap behind is waited for rolling, not standing: the
                    // ego keeps `roll_share` of the gap's speed (and so can
                    // still steer) while the gap catches up.
                    track.max(spec.speed_gain_per_s * (p.roll_share * g.speed_mps - ego.speed_mps))
                }
                None => spec.speed_gain_per_s * (model.road.traffic_speed_mps - ego.speed_mps),
            };
            (spec.lateral_d_m, accel)
        }
    };
    // The end of the ego lane is a wall while any of the body is in that lane.
    // Waiting intentions stop `stop_margin_m` before it (room to merge from
    // there); an intention into the target lane and the fallback may use the room
    // up to the wall itself.
    if ego.y_m - model.width_m / 2.0 < 0.0 {
        let margin = if matches!(controller, Controller::Fallback) || target_d > 0.0 {
            WALL_MARGIN_M
        } else {
            p.stop_margin_m
        };
        let stop_centre = model.road.ego_lane_end_s_m - margin - model.length_m / 2.0;
        if let Some(brake) = accel_to_stop_at(ego.x_m, ego.speed_mps, stop_centre, 0.5) {
            accel = accel.min(brake);
        }
    }
    let gains = TrackingGains::default();
    BicycleInput {
        accel_mps2: accel,
        steer_rad: steer_towards_offset(&model.bike, &gains, ego.y_m, ego.heading_rad, ego.speed_mps, target_d),
    }
}

/// The gap of `cars` (sorted by `s`) whose centre is nearest `ego_s_m`, as
/// the controllers track it (`None`: fewer than two cars).
pub fn nearest_gap(ego_s_m: f64, cars: &[CarState]) -> Option<GapTrack> {
    cars.windows(2)
        .map(|w| GapTrack {
            centre_s_m: (w[1].rear_s_m() + w[0].front_s_m()) / 2.0,
            speed_mps: (w[1].speed_mps + w[0].speed_mps) / 2.0,
            ahead_rear_s_m: rear_ahead_of(ego_s_m, cars),
        })
        .min_by(|a, b| {
            (a.centre_s_m - ego_s_m)
                .abs()
                .total_cmp(&(b.centre_s_m - ego_s_m).abs())
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{car_at, ego_model};

    fn fallback_at(p: &PlannerParams, d_m: f64, speed_mps: f64, gap: Option<GapTrack>) -> f64 {
        let ego = BicycleState {
            x_m: 50.0,
            y_m: d_m,
            speed_mps,
            ..Default::default()
        };
        command(p, &ego_model(), Controller::Fallback, &ego, gap).accel_mps2
    }

    fn gap_with_car_ahead_at(rear_s_m: f64) -> Option<GapTrack> {
        Some(GapTrack {
            centre_s_m: 40.0,
            speed_mps: 5.0,
            ahead_rear_s_m: rear_s_m,
        })
    }

    /// Envelope network 2, every car blocks, 8 m/s, 3.6 m gaps, stop-and-go,
    /// depth 3 joint, seed 40001: standing across the marking under a fallback
    /// that only braked, the ego could not steer home and stood 4.5 s.
    #[test]
    fn a_standing_fallback_over_the_marking_rolls_home_but_not_into_the_car_ahead() {
        let p = PlannerParams::default();
        let clear = gap_with_car_ahead_at(f64::INFINITY);
        assert!(
            (fallback_at(&p, -0.5, 0.0, clear) - 0.5).abs() < 1e-12,
            "rolls from a standstill"
        );
        assert!((fallback_at(&p, -0.5, 0.6, clear) - 0.2).abs() < 1e-12, "up to 1 m/s");
        assert_eq!(
            fallback_at(&p, -0.5, 3.0, clear),
            -p.fallback_decel_mps2,
            "brakes above it"
        );
        // Front at 52.4; stopping 1 m behind a rear at 53.5 leaves 0.1 m.
        assert!(
            fallback_at(&p, -0.5, 0.6, gap_with_car_ahead_at(53.5)) < -1.0,
            "stops for the car ahead"
        );
        assert_eq!(fallback_at(&p, -1.85, 0.0, clear), 0.0, "in its own lane it stands");
        assert_eq!(fallback_at(&p, -0.5, 0.0, None), 0.0, "with no gap in sight it stands");
        let standing = PlannerParams {
            fallback_roll_mps: 0.0,
            ..PlannerParams::default()
        };
        assert_eq!(
            fallback_at(&standing, -0.5, 0.0, clear),
            0.0,
            "fallback_roll_mps = 0 stands"
        );
    }

    #[test]
    fn the_car_ahead_is_the_nearest_in_front_of_the_ego_centre() {
        let cars = [car_at(0, 30.0), car_at(1, 49.0), car_at(2, 60.0), car_at(3, 80.0)];
        assert_eq!(rear_ahead_of(50.0, &cars), 60.0 - 2.4);
        assert_eq!(rear_ahead_of(90.0, &cars), f64::INFINITY);
    }
}
