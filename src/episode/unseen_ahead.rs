//! The ego never drives into a car its policy does not see. Policies see only
//! the target lane's cars; a user's SUMO demand can also put cars on the ego's
//! own lane (an on-ramp flow, a car changing into the ending lane). Whatever
//! the policy commands, a Rust-driven ego keeps [`KEEP_BEHIND_M`] behind the
//! nearest such car ahead whose body its own body would sweep into: it sheds
//! its speed excess over that car before reaching that distance, and while the
//! car brakes it stops that far behind where the car would stop.

use crate::geom::contact::EgoBody;
use crate::world::{CarId, CarState, EgoState};

/// Room the ego keeps behind an unseen car ahead in its path, m.
pub const KEEP_BEHIND_M: f64 = 1.0;
/// A car is in the ego's path when the bodies' lateral extents come within this, m.
const LATERAL_MARGIN_M: f64 = 0.1;
/// Braking below this is left to the policy (the cap starts where it is needed), m/s².
const COMFORT_MPS2: f64 = 0.5;
/// A car ahead braking harder than this is taken to stop at its present deceleration, m/s².
const BRAKING_MPS2: f64 = 0.1;

/// `accel_mps2` capped so that the ego keeps behind the nearest car of `cars`
/// ahead in its path that is not one of `seen` (the policy's cars); the ego is
/// `length_m` × `width_m`. Unchanged when there is no such car.
pub fn keep_behind_unseen_car_ahead(
    ego: &EgoState,
    length_m: f64,
    width_m: f64,
    cars: &[CarState],
    seen: &[CarId],
    accel_mps2: f64,
) -> f64 {
    let (_, _, lo_d, hi_d) = EgoBody::new(ego.s_m, ego.d_m, ego.heading_rad, length_m, width_m).bounds();
    let front = ego.s_m + length_m / 2.0 * ego.heading_rad.cos();
    let nearest = cars
        .iter()
        .filter(|c| !seen.contains(&c.id) && c.rear_s_m() > ego.s_m)
        .filter(|c| {
            c.d_m - c.width_m / 2.0 < hi_d + LATERAL_MARGIN_M && c.d_m + c.width_m / 2.0 > lo_d - LATERAL_MARGIN_M
        })
        .min_by(|a, b| a.rear_s_m().total_cmp(&b.rear_s_m()));
    let Some(car) = nearest else {
        return accel_mps2;
    };
    let room = car.rear_s_m() - KEEP_BEHIND_M - front;
    let v = ego.speed_mps;
    let needed = if room <= 0.05 {
        // Closer than the room to keep: no faster than the car ahead, at once.
        if v > car.speed_mps.max(0.0) {
            f64::INFINITY
        } else {
            0.0
        }
    } else {
        let excess = (v * v - car.speed_mps.max(0.0).powi(2)).max(0.0) / (2.0 * room);
        let to_its_stop = if car.accel_mps2 < -BRAKING_MPS2 {
            let stops_in = car.speed_mps.max(0.0).powi(2) / (2.0 * -car.accel_mps2);
            v * v / (2.0 * (room + stops_in))
        } else {
            0.0
        };
        excess.max(to_its_stop)
    };
    if needed >= COMFORT_MPS2 {
        accel_mps2.min(-needed)
    } else {
        accel_mps2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ego(s_m: f64, d_m: f64, speed_mps: f64) -> EgoState {
        EgoState {
            s_m,
            d_m,
            speed_mps,
            ..Default::default()
        }
    }

    fn car(id: u32, s_m: f64, d_m: f64, speed_mps: f64) -> CarState {
        CarState {
            id: CarId(id),
            s_m,
            d_m,
            speed_mps,
            accel_mps2: 0.0,
            length_m: 4.8,
            width_m: 1.9,
        }
    }

    #[test]
    fn brakes_for_a_standing_car_on_its_own_lane_the_policy_does_not_see() {
        let e = ego(100.0, -1.85, 5.0);
        // A standing ramp car whose rear is 11.6 m ahead of the ego's front: stop 1 m behind it.
        let standing = [car(7, 100.0 + 2.4 + 11.6 + 2.4, -1.85, 0.0)];
        let a = keep_behind_unseen_car_ahead(&e, 4.8, 1.9, &standing, &[], 1.0);
        assert!((a - (-25.0 / (2.0 * 10.6))).abs() < 1e-9, "{a}");
        // The same car seen by the policy is the policy's business.
        assert_eq!(
            keep_behind_unseen_car_ahead(&e, 4.8, 1.9, &standing, &[CarId(7)], 1.0),
            1.0
        );
        // Far ahead, the needed braking is below comfort: left to the policy.
        let far = [car(7, 200.0, -1.85, 0.0)];
        assert_eq!(keep_behind_unseen_car_ahead(&e, 4.8, 1.9, &far, &[], 1.0), 1.0);
    }

    #[test]
    fn a_car_beside_or_behind_or_faster_is_no_constraint() {
        let e = ego(100.0, -1.85, 5.0);
        let cars = [
            car(1, 110.0, 1.85, 0.0),  // on the target lane beside the path
            car(2, 90.0, -1.85, 0.0),  // behind
            car(3, 108.0, -1.85, 6.0), // ahead, faster
        ];
        assert_eq!(keep_behind_unseen_car_ahead(&e, 4.8, 1.9, &cars, &[], 0.7), 0.7);
    }

    #[test]
    fn a_yawed_ego_sweeps_towards_a_car_on_the_next_lane_and_a_braking_car_is_met_at_its_stop() {
        // Turned 0.4 rad towards the target lane at d = −0.3, the body reaches 1.55 m over:
        // a car on the target lane ahead is in its path.
        let mut e = ego(100.0, -0.3, 4.0);
        e.heading_rad = 0.4;
        let ahead = [car(1, 112.0, 1.85, 4.0)];
        let mut braking = ahead;
        braking[0].accel_mps2 = -3.0;
        let steady = keep_behind_unseen_car_ahead(&e, 4.8, 1.9, &ahead, &[], 0.5);
        assert_eq!(steady, 0.5, "as fast as the car ahead: no excess");
        let a = keep_behind_unseen_car_ahead(&e, 4.8, 1.9, &braking, &[], 0.5);
        assert!(a < -COMFORT_MPS2, "stops behind where it stops: {a}");
        // Closer than the room to keep and faster: the strongest braking.
        let close = [car(1, 100.0 + 2.4 + 0.5 + 2.4, -1.85, 1.0)];
        let a = keep_behind_unseen_car_ahead(&ego(100.0, -1.85, 3.0), 4.8, 1.9, &close, &[], 0.5);
        assert_eq!(a, f64::NEG_INFINITY);
    }
}
