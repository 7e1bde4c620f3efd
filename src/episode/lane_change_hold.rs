//! No car SUMO drives changes lanes into an ego that is crossing the marking.
//! SUMO sees the ego on one lane only (where its front point is), and its lane
//! changes are instantaneous: a car on the next lane over, or behind on the
//! ego's own lane, may jump into the lane the ego's body is entering, onto the
//! ego. While the ego's body is within [`NEAR_MARKING_M`] of the marking, every
//! car whose body comes within [`HOLD_MARGIN_M`] of the ego's along the road
//! keeps its lane; each goes back to its own lane changing once the ego is
//! clear of it. A car further ahead or behind may still change lanes: it lands
//! in the target lane as a car the policy sees, or one the guard takes.

use crate::geom::contact::EgoBody;
use crate::world::{CarId, CarState, EgoState};

/// A car whose body comes within this of the ego's along the road is held, m.
pub const HOLD_MARGIN_M: f64 = 2.0;
/// The hold is on while the ego's body comes this close to the marking from
/// either side, m.
pub const NEAR_MARKING_M: f64 = 0.5;

/// The cars of `cars` that may not change lanes now, for an ego of
/// `length_m` × `width_m` (empty while its body is clear of the marking).
pub fn cars_to_hold(ego: &EgoState, length_m: f64, width_m: f64, cars: &[CarState]) -> Vec<CarId> {
    let (_, _, lo, hi) = EgoBody::new(ego.s_m, ego.d_m, ego.heading_rad, length_m, width_m).bounds();
    let near_marking = lo < NEAR_MARKING_M && hi > -NEAR_MARKING_M;
    if !near_marking {
        return Vec::new();
    }
    cars.iter()
        .filter(|c| (c.s_m - ego.s_m).abs() < (length_m + c.length_m) / 2.0 + HOLD_MARGIN_M)
        .map(|c| c.id)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn car(id: u32, s_m: f64, d_m: f64) -> CarState {
        CarState {
            id: CarId(id),
            s_m,
            d_m,
            speed_mps: 5.0,
            accel_mps2: 0.0,
            length_m: 4.8,
            width_m: 1.9,
        }
    }

    #[test]
    fn cars_near_an_ego_across_the_marking_keep_their_lanes_and_only_then() {
        // Beside it, 6 m ahead and 5 m behind (within 2 m of its body), and 9 m ahead.
        let cars = [
            car(1, 100.0, 5.55),
            car(2, 106.0, -1.85),
            car(3, 109.0, 5.55),
            car(4, 95.0, 1.85),
        ];
        let across = EgoState {
            s_m: 100.0,
            d_m: -0.3,
            heading_rad: 0.2,
            speed_mps: 4.0,
            ..Default::default()
        };
        assert_eq!(
            cars_to_hold(&across, 4.8, 1.9, &cars),
            vec![CarId(1), CarId(2), CarId(4)]
        );
        let in_lane = EgoState {
            d_m: -1.85,
            heading_rad: 0.0,
            ..across
        };
        assert!(
            cars_to_hold(&in_lane, 4.8, 1.9, &cars).is_empty(),
            "clear of the marking"
        );
        let merged = EgoState {
            d_m: 1.85,
            heading_rad: 0.0,
            ..across
        };
        assert!(cars_to_hold(&merged, 4.8, 1.9, &cars).is_empty(), "in the target lane");
        let nearly = EgoState {
            d_m: -1.2,
            heading_rad: 0.0,
            ..across
        };
        assert_eq!(
            cars_to_hold(&nearly, 4.8, 1.9, &cars).len(),
            3,
            "0.25 m from the marking"
        );
    }
}
