//! Oriented rectangles: overlap by the separating-axis test, and the
//! Euclidean distance between two disjoint boxes (nalgebra points and vectors).

use nalgebra::{Point2, Vector2};

/// A rectangle with centre, heading and size, in any Cartesian frame (m, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrientedBox {
    /// Centre, m.
    pub x_m: f64,
    /// Centre, m.
    pub y_m: f64,
    /// Direction of the length axis, rad.
    pub heading_rad: f64,
    /// Extent along the heading, m.
    pub length_m: f64,
    /// Extent across the heading, m.
    pub width_m: f64,
}

type P = (f64, f64);

/// The sine and cosine of a heading, taken once for every test of one pose
/// (the rollout asks several per step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingTrig {
    /// `sin(heading)`.
    pub sin: f64,
    /// `cos(heading)`.
    pub cos: f64,
}

impl HeadingTrig {
    /// Heading 0: along the x axis.
    pub const ALONG: Self = Self { sin: 0.0, cos: 1.0 };

    /// The sine and cosine of `heading_rad`.
    #[inline]
    pub fn of(heading_rad: f64) -> Self {
        let (sin, cos) = heading_rad.sin_cos();
        Self { sin, cos }
    }
}

/// A box with its axes and corners worked out once, for many queries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreparedBox {
    centre: Point2<f64>,
    /// Unit vector along the length.
    u: Vector2<f64>,
    /// Unit vector across, to the left of `u`.
    v: Vector2<f64>,
    half_length_m: f64,
    half_width_m: f64,
    corners: [Point2<f64>; 4],
}

impl PreparedBox {
    /// Prepares `b`.
    pub fn new(b: &OrientedBox) -> Self {
        if b.heading_rad == 0.0 {
            Self::with_trig(b, HeadingTrig::ALONG)
        } else {
            Self::with_trig(b, HeadingTrig::of(b.heading_rad))
        }
    }

    /// [`PreparedBox::new`] with the heading's sine and cosine already taken
    /// (`trig` = `HeadingTrig::of(b.heading_rad)`).
    #[inline]
    pub fn with_trig(b: &OrientedBox, trig: HeadingTrig) -> Self {
        let (s, c) = if b.heading_rad == 0.0 {
            (0.0, 1.0)
        } else {
            (trig.sin, trig.cos)
        };
        let (hl, hw) = (b.length_m / 2.0, b.width_m / 2.0);
        let centre = Point2::new(b.x_m, b.y_m);
        let (u, v) = (Vector2::new(c, s), Vector2::new(-s, c));
        let at = |along: f64, across: f64| centre + u * along + v * across;
        Self {
            centre,
            u,
            v,
            half_length_m: hl,
            half_width_m: hw,
            corners: [at(hl, hw), at(-hl, hw), at(-hl, -hw), at(hl, -hw)],
        }
    }

    /// The four corners, counter-clockwise, m.
    pub fn corners(&self) -> [P; 4] {
        self.corners.map(|p| (p.x, p.y))
    }

    /// Squared distance from point `p` to this box (0 inside), m².
    fn point_distance_sq(&self, p: &Point2<f64>) -> f64 {
        let d = p - self.centre;
        let along = d.dot(&self.u).abs() - self.half_length_m;
        let across = d.dot(&self.v).abs() - self.half_width_m;
        let (a, b) = (along.max(0.0), across.max(0.0));
        a * a + b * b
    }

    fn separated_along_own_axes(&self, other: &PreparedBox) -> bool {
        for (axis, half) in [(self.u, self.half_length_m), (self.v, self.half_width_m)] {
            let centre = self.centre.coords.dot(&axis);
            let (lo, hi) = other
                .corners
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), q| {
                    let t = q.coords.dot(&axis);
                    (lo.min(t), hi.max(t))
                });
            if hi < centre - half || lo > centre + half {
                return true;
            }
        }
        false
    }

    /// True when the boxes share area (touching counts as overlap): separating-axis test.
    pub fn overlaps(&self, other: &PreparedBox) -> bool {
        !self.separated_along_own_axes(other) && !other.separated_along_own_axes(self)
    }

    /// Smallest distance between the boxes, m; 0 when they overlap. For two
    /// disjoint convex polygons the closest points include a corner of one of
    /// them, so the smaller of the corner-to-box distances both ways is exact.
    pub fn distance(&self, other: &PreparedBox) -> f64 {
        if self.overlaps(other) {
            return 0.0;
        }
        self.distance_apart(other)
    }

    /// [`PreparedBox::distance`] of two boxes known not to overlap (their
    /// axis-aligned bounds are apart, say), m.
    pub fn distance_apart(&self, other: &PreparedBox) -> f64 {
        let mut best = f64::INFINITY;
        for q in &other.corners {
            best = best.min(self.point_distance_sq(q));
        }
        for q in &self.corners {
            best = best.min(other.point_distance_sq(q));
        }
        best.sqrt()
    }
}

impl OrientedBox {
    /// The four corners, counter-clockwise, m.
    pub fn corners(&self) -> [P; 4] {
        PreparedBox::new(self).corners()
    }

    /// True when the boxes share area (touching counts as overlap).
    pub fn overlaps(&self, other: &OrientedBox) -> bool {
        PreparedBox::new(self).overlaps(&PreparedBox::new(other))
    }

    /// Smallest distance between the two boxes, m; 0 when they overlap.
    pub fn distance(&self, other: &OrientedBox) -> f64 {
        PreparedBox::new(self).distance(&PreparedBox::new(other))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn car(x: f64, y: f64, heading: f64) -> OrientedBox {
        OrientedBox {
            x_m: x,
            y_m: y,
            heading_rad: heading,
            length_m: 4.8,
            width_m: 1.9,
        }
    }

    /// The corners are counter-clockwise from the front left, as documented
    /// (the box's own front and left: `+u` and `+v`).
    #[test]
    fn the_corners_run_counter_clockwise_from_the_front_left() {
        for heading in [0.0, 0.4, 2.0, -2.9] {
            let b = PreparedBox::new(&car(10.0, -3.0, heading));
            let c = b.corners();
            let (cx, cy) = (10.0, -3.0);
            let (u, v) = ((b.u.x, b.u.y), (b.v.x, b.v.y));
            let along = |p: (f64, f64)| (p.0 - cx) * u.0 + (p.1 - cy) * u.1;
            let across = |p: (f64, f64)| (p.0 - cx) * v.0 + (p.1 - cy) * v.1;
            assert!(along(c[0]) > 0.0 && across(c[0]) > 0.0, "front left first: {c:?}");
            let twice_area: f64 = (0..4)
                .map(|k| {
                    let (a, b) = (c[k], c[(k + 1) % 4]);
                    a.0 * b.1 - b.0 * a.1
                })
                .sum();
            assert!(twice_area > 0.0, "counter-clockwise at heading {heading}: {c:?}");
        }
    }

    #[test]
    fn boxes_that_exactly_touch_overlap() {
        // Exactly representable: A spans x ∈ [−2.5, 2.5], B ∈ [2.5, 7.5].
        let a = OrientedBox {
            length_m: 5.0,
            width_m: 2.0,
            ..car(0.0, 0.0, 0.0)
        };
        let b = OrientedBox { x_m: 5.0, ..a };
        let (pa, pb) = (PreparedBox::new(&a), PreparedBox::new(&b));
        assert!(pa.overlaps(&pb) && pb.overlaps(&pa), "end to end");
        let side = PreparedBox::new(&OrientedBox { y_m: 2.0, ..a });
        assert!(pa.overlaps(&side), "side by side");
        let apart = PreparedBox::new(&OrientedBox {
            x_m: 5.0 + 1.0 / 1024.0,
            ..a
        });
        assert!(!pa.overlaps(&apart), "1/1024 m apart");
    }

    #[test]
    fn aligned_boxes_distance_is_bumper_gap() {
        let a = car(0.0, 0.0, 0.0);
        let b = car(7.2, 0.0, 0.0);
        assert!(!a.overlaps(&b));
        assert!((a.distance(&b) - 2.4).abs() < 1e-12);
        let side = car(0.0, 3.7, 0.0);
        assert!((a.distance(&side) - 1.8).abs() < 1e-12);
    }

    #[test]
    fn yawed_corner_contact_is_detected() {
        let a = car(0.0, 0.0, 0.0);
        // Axis-aligned bounding boxes would not overlap; the yawed corner does.
        let b = car(2.0, 2.5, 0.4);
        assert!(a.overlaps(&b));
        assert_eq!(a.distance(&b), 0.0);
        let c = car(2.0, 3.5, 0.4);
        assert!(!c.overlaps(&a));
        assert!(c.distance(&a) > 0.0);
    }

    fn seg_dist(p: P, a: P, b: P) -> f64 {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let t = (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
        (p.0 - a.0 - t * dx).hypot(p.1 - a.1 - t * dy)
    }

    fn segments_cross(a: P, b: P, c: P, d: P) -> bool {
        let cross = |o: P, p: P, q: P| (p.0 - o.0) * (q.1 - o.1) - (p.1 - o.1) * (q.0 - o.0);
        let (d1, d2) = (cross(a, b, c), cross(a, b, d));
        let (d3, d4) = (cross(c, d, a), cross(c, d, b));
        d1 * d2 < 0.0 && d3 * d4 < 0.0
    }

    #[test]
    fn distance_and_overlap_agree_with_brute_force() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for _ in 0..5000 {
            let a = car(0.0, 0.0, rng.random_range(-0.6..0.6));
            let b = car(
                rng.random_range(-9.0..9.0),
                rng.random_range(-4.0..4.0),
                rng.random_range(-3.2..3.2),
            );
            let (ca, cb) = (a.corners(), b.corners());
            let mut brute = f64::INFINITY;
            let mut crossing = false;
            for i in 0..4 {
                for j in 0..4 {
                    brute = brute.min(seg_dist(ca[i], cb[j], cb[(j + 1) % 4]));
                    brute = brute.min(seg_dist(cb[i], ca[j], ca[(j + 1) % 4]));
                    crossing |= segments_cross(ca[i], ca[(i + 1) % 4], cb[j], cb[(j + 1) % 4]);
                }
            }
            let inside = PreparedBox::new(&a).point_distance_sq(&Point2::new(cb[0].0, cb[0].1)) == 0.0
                || PreparedBox::new(&b).point_distance_sq(&Point2::new(ca[0].0, ca[0].1)) == 0.0;
            let overlap = crossing || inside;
            assert_eq!(a.overlaps(&b), overlap, "{b:?}");
            if !overlap {
                assert!(
                    (a.distance(&b) - brute).abs() < 1e-9,
                    "{b:?}: {} vs {brute}",
                    a.distance(&b)
                );
            }
        }
    }

    #[test]
    fn separating_axis_of_the_yawed_box_is_used() {
        // Overlap on both axes of `a`, separated only along an axis of `b`.
        let a = car(0.0, 0.0, 0.0);
        let b = car(4.2, 2.6, std::f64::consts::FRAC_PI_4);
        assert_eq!(a.overlaps(&b), b.overlaps(&a));
        assert!(!a.overlaps(&b));
    }
}
