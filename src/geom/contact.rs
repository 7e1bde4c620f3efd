//! The one contact model, in the road frame (`x = s`, `y = d`): the ego's
//! oriented box against traffic car boxes (aligned with the road) and against
//! the wall at the end of the ego lane. The episode judges contact and merging
//! with it; the planner's rollout predicts clearances with it.

pub use super::obb::HeadingTrig;
use super::obb::{OrientedBox, PreparedBox};

/// A traffic car's box: centred at (`s_m`, `d_m`), aligned with the road, m.
pub fn car_box(s_m: f64, d_m: f64, length_m: f64, width_m: f64) -> OrientedBox {
    OrientedBox {
        x_m: s_m,
        y_m: d_m,
        heading_rad: 0.0,
        length_m,
        width_m,
    }
}

/// The ego's box within this of a car's near side counts as in the car's path, m.
pub const IN_PATH_MARGIN_M: f64 = 0.05;

/// How far towards the target lane a box centred at offset `d_m` with heading
/// `heading_rad` reaches: the largest `d` of its corners, m.
pub fn reach_d_m(d_m: f64, heading_rad: f64, length_m: f64, width_m: f64) -> f64 {
    reach_d_m_at(d_m, HeadingTrig::of(heading_rad), length_m, width_m)
}

/// [`reach_d_m`] with the heading's sine and cosine already taken, m.
#[inline]
pub fn reach_d_m_at(d_m: f64, trig: HeadingTrig, length_m: f64, width_m: f64) -> f64 {
    d_m + (length_m / 2.0) * trig.sin.abs() + (width_m / 2.0) * trig.cos.abs()
}

/// How far towards the ego lane a box centred at offset `d_m` reaches, given
/// its [`reach_d_m`] `reach_m` (the box is symmetric about its centre): the
/// smallest `d` of its corners, m (below zero while some of the body is on the
/// ego lane's side of the marking).
pub fn trailing_d_m(d_m: f64, reach_m: f64) -> f64 {
    2.0 * d_m - reach_m
}

/// Whether a body reaching to `reach_m` ([`reach_d_m`]) is in the path of a
/// car centred at `car_d_m`, `car_width_m` wide, or within [`IN_PATH_MARGIN_M`] of it.
pub fn in_path(reach_m: f64, car_d_m: f64, car_width_m: f64) -> bool {
    in_path_of_side(reach_m, car_d_m - car_width_m / 2.0)
}

/// A body reaching `reach_m` towards the target lane is in the path of a car
/// whose side towards the ego lane is at `side_d_m` ([`in_path`]).
pub fn in_path_of_side(reach_m: f64, side_d_m: f64) -> bool {
    reach_m > side_d_m - IN_PATH_MARGIN_M
}

/// The ego's body at one instant, prepared for many queries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EgoBody {
    prepared: PreparedBox,
}

impl EgoBody {
    /// The ego centred at (`s_m`, `d_m`) with heading `heading_rad` relative to
    /// the road, `length_m` × `width_m`.
    pub fn new(s_m: f64, d_m: f64, heading_rad: f64, length_m: f64, width_m: f64) -> Self {
        Self::at(s_m, d_m, heading_rad, HeadingTrig::of(heading_rad), length_m, width_m)
    }

    /// [`EgoBody::new`] with the heading's sine and cosine already taken
    /// (`trig` = `HeadingTrig::of(heading_rad)`).
    #[inline]
    pub fn at(s_m: f64, d_m: f64, heading_rad: f64, trig: HeadingTrig, length_m: f64, width_m: f64) -> Self {
        let b = OrientedBox {
            x_m: s_m,
            y_m: d_m,
            heading_rad,
            length_m,
            width_m,
        };
        Self {
            prepared: PreparedBox::with_trig(&b, trig),
        }
    }

    /// Its four corners `(s, d)`, counter-clockwise, m.
    pub fn corners(&self) -> [(f64, f64); 4] {
        self.prepared.corners()
    }

    /// True when a corner has run past `lane_end_s_m` while still in the ego
    /// lane (`d < 0`): contact with the end of the lane.
    pub fn past_lane_end(&self, lane_end_s_m: f64) -> bool {
        self.corners().iter().any(|&(s, d)| s > lane_end_s_m && d < 0.0)
    }

    /// How far along the road the part of the body still in the ego lane
    /// (`d < 0`) reaches: the largest `s` of the box clipped to that side of the
    /// marking, m (`None` when the whole body is beyond the marking). For a box
    /// aligned with the road this is its front; for one yawed across the
    /// marking, where its trailing side crosses the marking or a corner behind.
    pub fn ego_lane_part_front_s_m(&self) -> Option<f64> {
        let c = self.corners();
        let mut front: Option<f64> = None;
        for (k, &(s, d)) in c.iter().enumerate() {
            let (s2, d2) = c[(k + 1) % c.len()];
            if d < 0.0 {
                front = Some(front.map_or(s, |f| f.max(s)));
            }
            if (d < 0.0) != (d2 < 0.0) {
                // Where this edge crosses the marking.
                let at = s + (s2 - s) * (d / (d - d2));
                front = Some(front.map_or(at, |f| f.max(at)));
            }
        }
        front
    }

    /// True when the whole body is on the target lane's side of the marking (merged).
    pub fn beyond_marking(&self) -> bool {
        self.corners().iter().all(|&(_, d)| d >= 0.0)
    }

    /// True when the body lies across the marking: some corners on each side.
    pub fn straddles_marking(&self) -> bool {
        let c = self.corners();
        c.iter().any(|&(_, d)| d > 0.0) && c.iter().any(|&(_, d)| d < 0.0)
    }

    /// The axis-aligned bounds of the body: `(lo_s, hi_s, lo_d, hi_d)`, m.
    pub fn bounds(&self) -> (f64, f64, f64, f64) {
        let (mut lo_s, mut hi_s, mut lo_d, mut hi_d) =
            (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for (s, d) in self.corners() {
            lo_s = lo_s.min(s);
            hi_s = hi_s.max(s);
            lo_d = lo_d.min(d);
            hi_d = hi_d.max(d);
        }
        (lo_s, hi_s, lo_d, hi_d)
    }

    /// A lower bound on the distance to `car`, m, from the body's axis-aligned
    /// bounds alone (no larger than [`EgoBody::distance_to`]; cheap).
    pub fn bounds_gap(&self, bounds: (f64, f64, f64, f64), car: &OrientedBox) -> f64 {
        let (lo_s, hi_s, lo_d, hi_d) = bounds;
        let (hl, hw) = (car.length_m / 2.0, car.width_m / 2.0);
        let gap_s = (car.x_m - hl - hi_s).max(lo_s - (car.x_m + hl)).max(0.0);
        let gap_d = (car.y_m - hw - hi_d).max(lo_d - (car.y_m + hw)).max(0.0);
        gap_s.max(gap_d)
    }

    /// The exact distance to `car`, m; 0 in contact.
    pub fn distance_to(&self, car: &OrientedBox) -> f64 {
        self.prepared.distance(&PreparedBox::new(car))
    }

    /// [`EgoBody::distance_to`] a car whose [`EgoBody::bounds_gap`] is above
    /// zero (so the boxes cannot overlap), m.
    pub fn distance_to_apart(&self, car: &OrientedBox) -> f64 {
        self.prepared.distance_apart(&PreparedBox::new(car))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The reach towards the target lane, the trailing side and the path
    /// test, by hand on a yawed body: its corners' largest and smallest `d`.
    #[test]
    fn reach_and_trailing_side_are_the_extreme_corners_and_in_path_is_strict() {
        let (d, heading, length, width) = (-1.0, 0.3, 4.8, 1.9);
        let reach = reach_d_m(d, heading, length, width);
        let by_hand = d + 2.4 * 0.3f64.sin() + 0.95 * 0.3f64.cos();
        assert!((reach - by_hand).abs() < 1e-12, "{reach} against {by_hand}");
        let corners = EgoBody::new(0.0, d, heading, length, width).corners();
        let (lo, hi) = corners
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(_, d)| {
                (lo.min(d), hi.max(d))
            });
        assert!(
            (reach - hi).abs() < 1e-12 && (trailing_d_m(d, reach) - lo).abs() < 1e-12,
            "{corners:?}"
        );
        assert!((trailing_d_m(-0.5, 0.6) - -1.6).abs() < 1e-12);
        // Exactly at the car's near side less the margin is not yet in its path.
        let (car_d, car_width) = (1.85, 1.8);
        let edge = car_d - car_width / 2.0 - IN_PATH_MARGIN_M;
        assert!(!in_path(edge, car_d, car_width) && in_path(edge + 1e-9, car_d, car_width));
    }

    #[test]
    fn the_ego_lane_part_of_a_body_yawed_across_the_marking_ends_where_its_trailing_side_crosses() {
        // Aligned with the road, below the marking: the part is the whole body.
        let below = EgoBody::new(100.0, -1.0, 0.0, 4.8, 1.8);
        assert!((below.ego_lane_part_front_s_m().expect("in the ego lane") - 102.4).abs() < 1e-9);
        // Aligned, straddling: still its front.
        let across = EgoBody::new(100.0, 0.3, 0.0, 4.8, 1.8);
        assert!((across.ego_lane_part_front_s_m().expect("across") - 102.4).abs() < 1e-9);
        // Yawed 32° towards the target lane with its centre 0.6 m beyond the
        // marking (envelope-like network: 4 lanes, 3.3 m, seed 300000): the
        // front corners are beyond it; the part in the ego lane ends where the
        // trailing side crosses the marking, 1.7 m behind the front.
        let yawed = EgoBody::new(177.07, 0.598, 0.566, 4.8, 1.8);
        let front = yawed.ego_lane_part_front_s_m().expect("the rear is in the ego lane");
        let (_, hi_s, _, _) = yawed.bounds();
        assert!(
            front < hi_s - 1.5 && front > 177.0,
            "part's front {front}, body's {hi_s}"
        );
        // Wholly beyond the marking: no part in the ego lane.
        let merged = EgoBody::new(100.0, 1.0, 0.0, 4.8, 1.8);
        assert_eq!(merged.ego_lane_part_front_s_m(), None);
    }

    #[test]
    fn the_lane_end_is_a_wall_only_for_the_part_still_in_the_ego_lane() {
        let before = EgoBody::new(197.0, -1.85, 0.0, 4.8, 1.9);
        assert!(!before.past_lane_end(200.0));
        let through = EgoBody::new(198.0, -1.85, 0.0, 4.8, 1.9);
        assert!(through.past_lane_end(200.0), "front corners at 200.4 in the ego lane");
        let over = EgoBody::new(205.0, 1.0, 0.0, 4.8, 1.9);
        assert!(!over.past_lane_end(200.0), "wholly beyond the marking");
        assert!(over.beyond_marking() && !through.beyond_marking());
    }

    #[test]
    fn the_lane_end_wall_starts_strictly_past_the_end_and_below_the_marking() {
        // Exactly representable corners: s = 197.5 ± 2.5, d = −0.95 ± 0.95.
        let at_end = EgoBody::new(197.5, -1.85, 0.0, 5.0, 1.9);
        assert!(
            !at_end.past_lane_end(200.0),
            "front corners exactly at the end: not past it"
        );
        assert!(at_end.past_lane_end(199.999), "a hair before the end: past it");
        let on_marking = EgoBody::new(198.0, -0.95, 0.0, 5.0, 1.9);
        assert!(
            on_marking.past_lane_end(200.0),
            "its lower front corner is in the ego lane"
        );
        let above_marking = EgoBody::new(198.0, 0.95, 0.0, 5.0, 1.9);
        assert!(
            !above_marking.past_lane_end(200.0),
            "corners at d = 0 exactly are on the marking, not in the ego lane"
        );
        assert!(above_marking.beyond_marking() && !above_marking.straddles_marking());
        assert!(!on_marking.straddles_marking() && EgoBody::new(0.0, 0.0, 0.0, 5.0, 1.9).straddles_marking());
    }

    #[test]
    fn the_bounds_gap_never_exceeds_the_exact_distance() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for _ in 0..5000 {
            // Either may be the one further towards the target lane.
            // Anywhere along the road, upstream of the zone (s < 0) too.
            let s = rng.random_range(-300.0..300.0);
            let ego = EgoBody::new(s, rng.random_range(-4.0..4.0), rng.random_range(-0.6..0.6), 4.8, 1.9);
            let car = car_box(s + rng.random_range(-12.0..12.0), rng.random_range(-4.0..4.0), 4.8, 1.9);
            let (lower, exact) = (ego.bounds_gap(ego.bounds(), &car), ego.distance_to(&car));
            assert!(lower <= exact + 1e-12, "{lower} > {exact}");
            assert_eq!(exact == 0.0, ego.prepared.overlaps(&PreparedBox::new(&car)));
        }
    }
}
