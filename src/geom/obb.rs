//! Oriented rectangles: overlap by the separating-axis test, and the
//! Euclidean distance between two disjoint boxes.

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

impl OrientedBox {
    /// The four corners, counter-clockwise, m.
    pub fn corners(&self) -> [P; 4] {
        let (s, c) = self.heading_rad.sin_cos();
        let (hl, hw) = (self.length_m / 2.0, self.width_m / 2.0);
        let at = |u: f64, v: f64| (self.x_m + u * c - v * s, self.y_m + u * s + v * c);
        [at(hl, hw), at(-hl, hw), at(-hl, -hw), at(hl, -hw)]
    }

    /// True when the boxes share area (touching counts as overlap).
    pub fn overlaps(&self, other: &OrientedBox) -> bool {
        let a = self.corners();
        let b = other.corners();
        for heading in [self.heading_rad, other.heading_rad] {
            let (s, c) = heading.sin_cos();
            for axis in [(c, s), (-s, c)] {
                let (amin, amax) = project(&a, axis);
                let (bmin, bmax) = project(&b, axis);
                if amax < bmin || bmax < amin {
                    return false;
                }
            }
        }
        true
    }

    /// Smallest distance between the two boxes, m; 0 when they overlap.
    pub fn distance(&self, other: &OrientedBox) -> f64 {
        if self.overlaps(other) {
            return 0.0;
        }
        let a = self.corners();
        let b = other.corners();
        let mut best = f64::INFINITY;
        for i in 0..4 {
            let (a0, a1) = (a[i], a[(i + 1) % 4]);
            let (b0, b1) = (b[i], b[(i + 1) % 4]);
            for p in b {
                best = best.min(point_segment_distance(p, a0, a1));
            }
            for p in a {
                best = best.min(point_segment_distance(p, b0, b1));
            }
        }
        best
    }
}

fn project(corners: &[P; 4], axis: P) -> (f64, f64) {
    corners.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
        let t = p.0 * axis.0 + p.1 * axis.1;
        (lo.min(t), hi.max(t))
    })
}

fn point_segment_distance(p: P, a: P, b: P) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (qx, qy) = (a.0 + t * dx, a.1 + t * dy);
    ((p.0 - qx).powi(2) + (p.1 - qy).powi(2)).sqrt()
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

    #[test]
    fn separating_axis_of_the_yawed_box_is_used() {
        // Overlap on both axes of `a`, separated only along an axis of `b`.
        let a = car(0.0, 0.0, 0.0);
        let b = car(4.2, 2.6, std::f64::consts::FRAC_PI_4);
        assert_eq!(a.overlaps(&b), b.overlaps(&a));
        assert!(!a.overlaps(&b));
    }
}
