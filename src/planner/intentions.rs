//! Ego intentions as closed-loop controllers on the bicycle model (PLANNER.md
//! §4.5): track the target gap's centre longitudinally with the intention's
//! aggressiveness while steering to its lateral target; the fallback brakes and
//! returns to the ego lane centre. The same function drives the real ego and
//! the predicted one.

use super::params::{IntentionSpec, PlannerParams};
use crate::vehicle::bicycle::{BicycleInput, BicycleParams, BicycleState};
use crate::vehicle::tracking::{accel_to_stop_at, steer_towards_offset, TrackingGains};
use crate::world::RoadInfo;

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
}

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
        Controller::Fallback => (
            model.road.ego_lane_d_m,
            if ego.speed_mps > 0.0 {
                -p.fallback_decel_mps2
            } else {
                0.0
            },
        ),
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
