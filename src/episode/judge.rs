//! Judging a step, purely: contact (own oriented boxes, authoritative, and the
//! end of the ego lane), the smallest box distance, merging, and whether the
//! episode is over.

use super::Outcome;
use crate::geom::contact::{car_box, EgoBody};
use crate::world::CarState;

/// What one step's world says about the ego.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Verdict {
    /// Cars in contact with the ego's box, plus one if it has hit the end of its lane.
    pub contacts: u32,
    /// Smallest ego–car box distance this step, m (∞ with no car observed).
    pub min_distance_m: f64,
    /// The ego's whole body is beyond the marking.
    pub merged: bool,
    /// A corner of the ego's body is outside every lane it may use (set by the
    /// episode, which knows its approach: `RoadArea::off_road`).
    pub off_road: bool,
}

/// A car whose heading differs from the road's by less than this is judged as
/// its box along the road, rad (the target lane's cars; a car on a ramp or
/// a curve's chord is judged at its own heading).
pub const ALIGNED_RAD: f64 = 0.01;

/// Judges the ego's `body` against the observed `cars` (`headings[i]`: the
/// road-frame heading of `cars[i]`, rad; missing: along the road) and the ego
/// lane's end at `lane_end_s_m`.
pub fn judge(body: &EgoBody, cars: &[CarState], headings: &[f64], lane_end_s_m: f64) -> Verdict {
    let mut contacts = 0u32;
    let mut min_distance_m = f64::INFINITY;
    for (i, c) in cars.iter().enumerate() {
        let mut b = car_box(c.s_m, c.d_m, c.length_m, c.width_m);
        if let Some(&h) = headings.get(i).filter(|h| h.abs() >= ALIGNED_RAD) {
            b.heading_rad = h;
        }
        let dist = body.distance_to(&b);
        min_distance_m = min_distance_m.min(dist);
        if dist == 0.0 {
            contacts += 1;
        }
    }
    if body.past_lane_end(lane_end_s_m) {
        contacts += 1;
    }
    Verdict {
        contacts,
        min_distance_m,
        merged: body.beyond_marking(),
        off_road: false,
    }
}

/// How the episode ends after `steps` of `max_steps` steps at `time_s`, if it
/// does: contact first, then leaving the road, then merging, then the
/// timeout. The merge time is `time_s`.
pub fn ending(verdict: &Verdict, steps: u64, max_steps: u64, time_s: f64) -> Option<(Outcome, Option<f64>)> {
    if verdict.contacts > 0 {
        Some((Outcome::Collision, None))
    } else if verdict.off_road {
        Some((Outcome::OffRoad, None))
    } else if verdict.merged {
        Some((Outcome::Merged, Some(time_s)))
    } else if steps >= max_steps {
        Some((Outcome::Timeout, None))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::car_at;

    fn ego(s: f64, d: f64) -> EgoBody {
        EgoBody::new(s, d, 0.0, 4.8, 1.9)
    }

    #[test]
    fn a_car_in_contact_and_the_lane_end_each_count_once() {
        let cars = [car_at(1, 50.0), car_at(2, 70.0)];
        let v = judge(&ego(51.0, 0.5), &cars, &[], 200.0);
        assert_eq!((v.contacts, v.min_distance_m, v.merged), (1, 0.0, false));
        let wall = judge(&ego(198.5, -1.85), &[], &[], 200.0);
        assert_eq!((wall.contacts, wall.min_distance_m), (1, f64::INFINITY));
        let clear = judge(&ego(60.0, -1.85), &cars, &[], 200.0);
        assert_eq!(clear.contacts, 0);
        // 5.2 m between bumpers, 1.8 m between the sides: the corners' distance.
        assert!((clear.min_distance_m - 5.2f64.hypot(1.8)).abs() < 1e-9);
    }

    /// Two cars side by side on a two-lane ramp at 30°, 0.3 m apart: at its
    /// own heading the other car is 0.3 m away; drawn along the road its box
    /// would overlap the ego's.
    #[test]
    fn a_car_on_a_ramp_is_judged_at_its_own_heading() {
        let h = 30f64.to_radians();
        let body = EgoBody::new(0.0, -20.0, h, 4.8, 1.9);
        let beside = CarState {
            d_m: -20.0 + 2.2 * h.cos(),
            ..car_at(1, -2.2 * h.sin())
        };
        let yawed = judge(&body, &[beside], &[h], 200.0);
        assert_eq!(yawed.contacts, 0);
        assert!((yawed.min_distance_m - 0.3).abs() < 1e-9, "{}", yawed.min_distance_m);
        assert_eq!(judge(&body, &[beside], &[], 200.0).contacts, 1, "drawn along the road");
    }

    #[test]
    fn contact_wins_over_merging_and_merging_over_the_timeout() {
        let merged = Verdict {
            contacts: 0,
            min_distance_m: 1.0,
            merged: true,
            off_road: false,
        };
        let hit = Verdict { contacts: 1, ..merged };
        let waiting = Verdict {
            merged: false,
            ..merged
        };
        assert_eq!(ending(&hit, 10, 10, 1.0), Some((Outcome::Collision, None)));
        let off = Verdict {
            off_road: true,
            ..merged
        };
        assert_eq!(ending(&off, 10, 10, 1.0), Some((Outcome::OffRoad, None)));
        assert_eq!(
            ending(&Verdict { contacts: 1, ..off }, 10, 10, 1.0),
            Some((Outcome::Collision, None))
        );
        assert_eq!(ending(&merged, 10, 10, 1.0), Some((Outcome::Merged, Some(1.0))));
        assert_eq!(ending(&waiting, 10, 10, 1.0), Some((Outcome::Timeout, None)));
        assert_eq!(ending(&waiting, 9, 10, 0.9), None);
    }
}
