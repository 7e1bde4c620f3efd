//! Ego intentions as closed-loop controllers on the bicycle model (PLANNER.md
//! §4.5): track the target gap's centre longitudinally with the intention's
//! aggressiveness while steering to its lateral target; the fallback brakes and
//! returns to the ego lane centre (rolling slowly while any of the body is over
//! the marking: a standing car cannot steer). The same function drives the real ego and
//! the predicted one.

use super::params::{IntentionSpec, PlannerParams};
use crate::geom::contact::{in_path, reach_d_m};
use crate::vehicle::bicycle::{BicycleInput, BicycleParams, BicycleState};
use crate::vehicle::tracking::{accel_to_stop_at, steer_towards_offset, TrackingGains};
use crate::world::{CarState, RoadInfo};

/// How far before the end of the ego lane an ego still partly in it must stop, m.
pub const WALL_MARGIN_M: f64 = 0.5;

/// Near its lane's end a move into the target lane looks ahead at most the room
/// left divided by this (the lateral error decays about e-fold per look-ahead).
const END_LOOKAHEADS: f64 = 3.0;

/// The shortest such look-ahead, m.
const MIN_END_LOOKAHEAD_M: f64 = 2.0;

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
    /// seen, or not looked for: only the fallback and an intention's roll with
    /// the body over the marking need it).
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
                    // Once at its offset it needs no steering and may stand.
                    let error = (spec.lateral_d_m - ego.y_m).abs();
                    let steering_share = if p.roll_until_m > 0.0 {
                        (error / p.roll_until_m).min(1.0)
                    } else {
                        1.0
                    };
                    let roll = p.roll_share * steering_share * g.speed_mps;
                    let mut floor = spec.speed_gain_per_s * (roll - ego.speed_mps);
                    // Never rolling into the car ahead: with the body in its
                    // path, the roll stops `FALLBACK_GAP_M` behind it.
                    let reach = reach_d_m(ego.y_m, ego.heading_rad, model.length_m, model.width_m);
                    if in_path(reach, model.road.target_lane_d_m, model.width_m) {
                        let stop = g.ahead_rear_s_m - FALLBACK_GAP_M - model.length_m / 2.0;
                        if let Some(brake) = accel_to_stop_at(ego.x_m, ego.speed_mps, stop, 0.5) {
                            floor = floor.min(brake);
                        }
                    }
                    track.max(floor)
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
    // Into the target lane with the body still in the ego lane, the move is
    // made within the room left before the lane's end.
    let max_lookahead = if target_d > 0.0 && ego.y_m - model.width_m / 2.0 < 0.0 {
        let room = model.road.ego_lane_end_s_m - (ego.x_m + model.length_m / 2.0);
        (room / END_LOOKAHEADS).max(MIN_END_LOOKAHEAD_M)
    } else {
        f64::INFINITY
    };
    let gains = TrackingGains {
        lookahead_max_m: max_lookahead,
        ..TrackingGains::default()
    };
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

    /// The probe's acceleration for an ego at `d_m` and `speed_mps`, centre at
    /// s = 50, waiting for a gap 10 m behind that moves at 2 m/s.
    fn probe_accel_at(d_m: f64, speed_mps: f64, ahead_rear_s_m: f64) -> f64 {
        let p = PlannerParams::default();
        let probe = p.intentions.iter().position(|i| i.name == "probe").expect("probe");
        let ego = BicycleState {
            x_m: 50.0,
            y_m: d_m,
            speed_mps,
            ..Default::default()
        };
        let gap = GapTrack {
            centre_s_m: 40.0,
            speed_mps: 2.0,
            ahead_rear_s_m,
        };
        command(&p, &ego_model(), Controller::Intention(probe), &ego, Some(gap)).accel_mps2
    }

    #[test]
    fn waiting_for_a_gap_behind_the_ego_rolls_to_steer_and_stands_once_at_its_offset() {
        let p = PlannerParams::default();
        let probe_d = p
            .intentions
            .iter()
            .find(|i| i.name == "probe")
            .expect("probe")
            .lateral_d_m;
        // Far from its offset it keeps `roll_share` of the gap's speed.
        let rolling = probe_accel_at(-1.85, 0.0, f64::INFINITY);
        assert!((rolling - p.roll_share * 2.0).abs() < 1e-12, "{rolling}");
        // At its offset it needs no steering: it stands and lets the traffic pass.
        assert!(probe_accel_at(probe_d, 0.0, f64::INFINITY) <= 0.0);
        // Half-way in the fade: half the roll.
        let half = probe_accel_at(probe_d - p.roll_until_m / 2.0, 0.0, f64::INFINITY);
        assert!((half - p.roll_share * 2.0 / 2.0).abs() < 1e-9, "{half}");
    }

    /// Envelope network 2, paper thresholds, 5 m/s, 1.5 m gaps, stop-and-go,
    /// depth 3, seed 40002: over the marking in its gap, the ego rolled at 1 cm/s
    /// into the standing gap leader 9 cm ahead.
    #[test]
    fn the_roll_never_drives_into_the_car_ahead_whose_path_the_ego_is_in() {
        // Front at 52.4, the car ahead's rear at 52.5: in its path, it brakes.
        assert!(probe_accel_at(1.0, 0.01, 52.5) < 0.0);
        // With the car ahead 20 m away it still rolls.
        assert!(probe_accel_at(1.0, 0.0, 72.4) > 0.0);
        // Beside the car ahead's lane (its own lane), the car ahead is not in its path.
        assert!(probe_accel_at(-1.85, 0.0, 52.5) > 0.0);
    }

    /// Envelope network 2, paper thresholds, 8 m/s, 1.5 m gaps, stop-and-go,
    /// depth 1 joint, seed 40002: committing 10 m before its lane's end, the ego
    /// stopped against the end with its body 0.18 m short of the marking, where a
    /// standing car cannot steer, and stood there to the timeout.
    #[test]
    fn near_its_lane_end_a_move_into_the_target_lane_steers_harder() {
        let p = PlannerParams::default();
        let model = ego_model();
        let commit = p.intentions.iter().position(|i| i.name == "commit").expect("commit");
        let steer_at = |s_m: f64| {
            let ego = BicycleState {
                x_m: s_m,
                y_m: -0.7,
                speed_mps: 2.0,
                ..Default::default()
            };
            command(&p, &model, Controller::Intention(commit), &ego, None).steer_rad
        };
        let far = steer_at(100.0);
        let near = steer_at(200.0 - 2.4 - 9.0);
        assert!(far > 0.0 && near > 1.5 * far, "far {far}, near {near}");
        // A waiting intention (into no lane) keeps its look-ahead.
        let probe = p.intentions.iter().position(|i| i.name == "probe").expect("probe");
        let ego = BicycleState {
            x_m: 200.0 - 2.4 - 9.0,
            y_m: -0.7,
            speed_mps: 2.0,
            ..Default::default()
        };
        let far_ego = BicycleState { x_m: 100.0, ..ego };
        assert_eq!(
            command(&p, &model, Controller::Intention(probe), &ego, None).steer_rad,
            command(&p, &model, Controller::Intention(probe), &far_ego, None).steer_rad
        );
    }

    #[test]
    fn the_car_ahead_is_the_nearest_in_front_of_the_ego_centre() {
        let cars = [car_at(0, 30.0), car_at(1, 49.0), car_at(2, 60.0), car_at(3, 80.0)];
        assert_eq!(rear_ahead_of(50.0, &cars), 60.0 - 2.4);
        assert_eq!(rear_ahead_of(90.0, &cars), f64::INFINITY);
    }
}
