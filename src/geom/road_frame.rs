//! The road frame `(s, d)`: `s` is arc length along the target lane's centre
//! line, 0 at the start of the merge zone; `d` is the lateral offset, 0 on the
//! marking between ego lane and target lane, positive towards the target lane.
//! Built from a lane's polyline, so any straight or bent merge gives its own frame.

use super::wrap_angle_rad;
use nalgebra::{Point2, Vector2};

/// A frame along a polyline of the target lane's centre line.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadFrame {
    points: Vec<Point2<f64>>,
    /// Cumulative arc length at each point, m.
    cumulative_m: Vec<f64>,
    /// Arc length of the merge-zone start along the polyline, m.
    origin_m: f64,
    /// +1 when the target lane is to the left of the ego lane, −1 to the right.
    toward_target: f64,
    /// Half the target lane's width, m.
    half_target_width_m: f64,
}

/// Why a polyline cannot make a frame.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FrameError {
    /// Fewer than two distinct points.
    #[error("the lane centre line needs at least two distinct points")]
    Degenerate,
}

impl RoadFrame {
    /// Frame along `points` (target lane centre line, in driving direction, m),
    /// with `s = 0` at arc length `origin_m`, the target lane `target_is_left`
    /// of the ego lane, and a target lane `target_width_m` wide.
    pub fn new(
        points: Vec<(f64, f64)>,
        origin_m: f64,
        target_is_left: bool,
        target_width_m: f64,
    ) -> Result<Self, FrameError> {
        let length = |a: &Point2<f64>, b: &Point2<f64>| {
            let d = b - a;
            d.x.hypot(d.y)
        };
        let mut pts: Vec<Point2<f64>> = Vec::with_capacity(points.len());
        for p in points.into_iter().map(|(x, y)| Point2::new(x, y)) {
            if pts.last().is_none_or(|q| length(q, &p) > 1e-9) {
                pts.push(p);
            }
        }
        if pts.len() < 2 {
            return Err(FrameError::Degenerate);
        }
        let mut cumulative_m = vec![0.0];
        for w in pts.windows(2) {
            let last = *cumulative_m.last().unwrap_or(&0.0);
            cumulative_m.push(last + length(&w[0], &w[1]));
        }
        Ok(Self {
            points: pts,
            cumulative_m,
            origin_m,
            toward_target: if target_is_left { 1.0 } else { -1.0 },
            half_target_width_m: target_width_m / 2.0,
        })
    }

    /// Total arc length of the reference line, m.
    pub fn length_m(&self) -> f64 {
        *self.cumulative_m.last().unwrap_or(&0.0)
    }

    /// `s` of the reference line's first point, m (negative: upstream of the zone).
    pub fn start_s_m(&self) -> f64 {
        -self.origin_m
    }

    /// `s` of the reference line's last point, m.
    pub fn end_s_m(&self) -> f64 {
        self.length_m() - self.origin_m
    }

    /// Segment `i`: its start, its unit direction and its length, m.
    fn segment(&self, i: usize) -> (Point2<f64>, Vector2<f64>, f64) {
        let a = self.points[i];
        let len = self.cumulative_m[i + 1] - self.cumulative_m[i];
        (a, (self.points[i + 1] - a) / len, len)
    }

    /// World point (m) → road coordinates `(s, d)` (m). Beyond either end the
    /// end segments are extended.
    pub fn to_road(&self, x_m: f64, y_m: f64) -> (f64, f64) {
        let n = self.points.len() - 1;
        let mut best = (f64::INFINITY, 0.0, 0.0);
        let p = Point2::new(x_m, y_m);
        for i in 0..n {
            let (a, u, len) = self.segment(i);
            let from_a = p - a;
            let lo = if i == 0 { f64::NEG_INFINITY } else { 0.0 };
            let hi = if i == n - 1 { f64::INFINITY } else { len };
            let t = from_a.dot(&u).clamp(lo, hi);
            let off = from_a - u * t;
            let dist = off.x.hypot(off.y);
            if dist < best.0 {
                best = (dist, self.cumulative_m[i] + t, u.perp(&from_a));
            }
        }
        let (_, arc, left) = best;
        (
            arc - self.origin_m,
            self.toward_target * left + self.half_target_width_m,
        )
    }

    fn segment_index_at(&self, arc_m: f64) -> usize {
        let n = self.points.len() - 1;
        (0..n).find(|&i| arc_m <= self.cumulative_m[i + 1]).unwrap_or(n - 1)
    }

    /// Road coordinates `(s, d)` (m) → world point (m).
    pub fn to_world(&self, s_m: f64, d_m: f64) -> (f64, f64) {
        let arc = s_m + self.origin_m;
        let i = self.segment_index_at(arc);
        let (a, u, _) = self.segment(i);
        let t = arc - self.cumulative_m[i];
        let left = (d_m - self.half_target_width_m) * self.toward_target;
        let normal = Vector2::new(-u.y, u.x);
        let p = a + u * t + normal * left;
        (p.x, p.y)
    }

    /// World heading of the road at `s_m`, rad.
    pub fn road_heading_rad(&self, s_m: f64) -> f64 {
        let (_, u, _) = self.segment(self.segment_index_at(s_m + self.origin_m));
        u.y.atan2(u.x)
    }

    /// Heading relative to the road (positive turns towards the target lane) → world heading, rad.
    pub fn heading_to_world(&self, s_m: f64, relative_rad: f64) -> f64 {
        wrap_angle_rad(self.road_heading_rad(s_m) + self.toward_target * relative_rad)
    }

    /// World heading → heading relative to the road (positive towards the target lane), rad.
    pub fn heading_to_road(&self, s_m: f64, world_rad: f64) -> f64 {
        self.toward_target * wrap_angle_rad(world_rad - self.road_heading_rad(s_m))
    }

    /// +1 when positive road-frame steering turns left in the world, −1 otherwise.
    pub fn steer_sign(&self) -> f64 {
        self.toward_target
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn straight() -> RoadFrame {
        // Target lane centre at y = -1.85 from x = -1000 to 1200; zone starts at x = 0.
        RoadFrame::new(vec![(-1000.0, -1.85), (0.0, -1.85), (1200.0, -1.85)], 1000.0, true, 3.7).expect("frame")
    }

    #[test]
    fn lane_centres_and_marking_have_their_offsets() {
        let f = straight();
        let (s, d) = f.to_road(50.0, -1.85);
        assert!((s - 50.0).abs() < 1e-12 && (d - 1.85).abs() < 1e-12);
        let (_, d_ego) = f.to_road(50.0, -5.55);
        assert!((d_ego + 1.85).abs() < 1e-12);
        let (_, d_mark) = f.to_road(50.0, -3.7);
        assert!(d_mark.abs() < 1e-12);
    }

    #[test]
    fn round_trip_on_a_bent_line_and_a_mirrored_side() {
        let pts = vec![(0.0, 0.0), (100.0, 0.0), (200.0, 50.0)];
        for left in [true, false] {
            let f = RoadFrame::new(pts.clone(), 30.0, left, 3.5).expect("frame");
            for (s, d) in [(-10.0, 0.3), (20.0, -1.75), (90.0, 2.0), (150.0, -1.0)] {
                let (x, y) = f.to_world(s, d);
                let (s2, d2) = f.to_road(x, y);
                assert!((s - s2).abs() < 1e-9 && (d - d2).abs() < 1e-9, "{s},{d} -> {s2},{d2}");
                let h = f.heading_to_world(s, 0.1);
                assert!((f.heading_to_road(s, h) - 0.1).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn degenerate_line_is_refused() {
        assert_eq!(
            RoadFrame::new(vec![(1.0, 1.0), (1.0, 1.0)], 0.0, true, 3.7),
            Err(FrameError::Degenerate)
        );
    }
}
