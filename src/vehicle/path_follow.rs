//! Following a polyline with the kinematic bicycle: pure pursuit of the point a
//! look-ahead distance further along it, and a speed law. It drives the ego
//! along its approach (an on-ramp) before the merge zone, in the road frame.

use super::bicycle::{BicycleInput, BicycleParams, BicycleState};
use super::tracking::{accel_towards_speed, TrackingGains};

/// A polyline with its arc length.
#[derive(Debug, Clone, PartialEq)]
pub struct PathFollower {
    points: Vec<(f64, f64)>,
    /// Arc length at each point, m.
    cumulative_m: Vec<f64>,
}

/// A point of the path and the path's direction there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// Position, m.
    pub x_m: f64,
    /// Position, m.
    pub y_m: f64,
    /// Direction of the path, rad (counter-clockwise from +x).
    pub heading_rad: f64,
}

impl PathFollower {
    /// The path through `points` (m); `None` with fewer than two distinct points.
    pub fn new(points: Vec<(f64, f64)>) -> Option<Self> {
        let mut kept: Vec<(f64, f64)> = Vec::with_capacity(points.len());
        for p in points {
            if kept.last().is_none_or(|q| (p.0 - q.0).hypot(p.1 - q.1) > 1e-9) {
                kept.push(p);
            }
        }
        if kept.len() < 2 {
            return None;
        }
        let mut cumulative_m = vec![0.0];
        for w in kept.windows(2) {
            let last = cumulative_m[cumulative_m.len() - 1];
            cumulative_m.push(last + (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1));
        }
        Some(Self {
            points: kept,
            cumulative_m,
        })
    }

    /// Length of the path, m.
    pub fn length_m(&self) -> f64 {
        self.cumulative_m[self.cumulative_m.len() - 1]
    }

    /// The point `along_m` along the path (clamped to it; beyond its end, the
    /// last segment goes on straight).
    pub fn point_at(&self, along_m: f64) -> PathPoint {
        let along = along_m.max(0.0);
        let i = self
            .cumulative_m
            .windows(2)
            .position(|w| along <= w[1])
            .unwrap_or(self.points.len() - 2);
        let (a, b) = (self.points[i], self.points[i + 1]);
        let seg = self.cumulative_m[i + 1] - self.cumulative_m[i];
        let t = (along - self.cumulative_m[i]) / seg;
        PathPoint {
            x_m: a.0 + t * (b.0 - a.0),
            y_m: a.1 + t * (b.1 - a.1),
            heading_rad: (b.1 - a.1).atan2(b.0 - a.0),
        }
    }

    /// The arc length of the path's point nearest `(x, y)`, m.
    pub fn project(&self, x_m: f64, y_m: f64) -> f64 {
        let mut best = (f64::INFINITY, 0.0);
        for (i, w) in self.points.windows(2).enumerate() {
            let (a, b) = (w[0], w[1]);
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let t = (((x_m - a.0) * dx + (y_m - a.1) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
            let (px, py) = (a.0 + t * dx, a.1 + t * dy);
            let dist = (x_m - px).hypot(y_m - py);
            if dist < best.0 {
                best = (
                    dist,
                    self.cumulative_m[i] + t * (self.cumulative_m[i + 1] - self.cumulative_m[i]),
                );
            }
        }
        best.1
    }

    /// The input that keeps a car in `state` on the path at `target_speed_mps`:
    /// pure pursuit of the point a look-ahead (`gains`) further along it.
    pub fn input(
        &self,
        bike: &BicycleParams,
        gains: &TrackingGains,
        state: &BicycleState,
        target_speed_mps: f64,
    ) -> BicycleInput {
        let lookahead = gains.lookahead_m(state.speed_mps);
        let aim = self.point_at(self.project(state.x_m, state.y_m) + lookahead);
        let alpha = (aim.y_m - state.y_m).atan2(aim.x_m - state.x_m) - state.heading_rad;
        let distance = (aim.x_m - state.x_m).hypot(aim.y_m - state.y_m).max(1e-6);
        let wheelbase = bike.lf_m + bike.lr_m;
        BicycleInput {
            accel_mps2: accel_towards_speed(gains, state.speed_mps, target_speed_mps),
            steer_rad: (2.0 * wheelbase * alpha.sin() / distance).atan(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp() -> PathFollower {
        // 15° up to (0, 0), then straight along +x.
        let a = 15f64.to_radians();
        PathFollower::new(vec![(-100.0 * a.cos(), -100.0 * a.sin()), (0.0, 0.0), (200.0, 0.0)]).expect("path")
    }

    #[test]
    fn points_and_projections_are_arc_lengths() {
        let p = ramp();
        assert!((p.length_m() - 300.0).abs() < 1e-9);
        let mid = p.point_at(50.0);
        assert!((mid.heading_rad - 15f64.to_radians()).abs() < 1e-12);
        assert!((p.project(mid.x_m, mid.y_m) - 50.0).abs() < 1e-9);
        let on = p.point_at(150.0);
        assert!((on.x_m - 50.0).abs() < 1e-9 && on.y_m.abs() < 1e-9 && on.heading_rad == 0.0);
        assert!(
            (p.project(50.0, 3.0) - 150.0).abs() < 1e-9,
            "off the path: the nearest point"
        );
        let beyond = p.point_at(320.0);
        assert!((beyond.x_m - 220.0).abs() < 1e-9, "the last segment goes on");
        assert!(PathFollower::new(vec![(1.0, 1.0), (1.0, 1.0)]).is_none());
    }

    #[test]
    fn a_car_driven_by_it_follows_the_ramp_onto_the_lane() {
        let p = ramp();
        let bike = BicycleParams::default();
        let gains = TrackingGains::default();
        let start = p.point_at(5.0);
        let mut car = BicycleState {
            x_m: start.x_m,
            y_m: start.y_m,
            heading_rad: start.heading_rad,
            speed_mps: 4.0,
            steer_rad: 0.0,
        };
        let mut worst: f64 = 0.0;
        for _ in 0..400 {
            car = bike.step(&car, p.input(&bike, &gains, &car, 6.0), 0.1);
            let near = p.point_at(p.project(car.x_m, car.y_m));
            worst = worst.max((car.x_m - near.x_m).hypot(car.y_m - near.y_m));
        }
        assert!(worst < 0.6, "stays within 0.6 m of the path: {worst}");
        assert!(
            car.x_m > 100.0 && car.y_m.abs() < 0.05 && car.heading_rad.abs() < 0.01,
            "{car:?}"
        );
        assert!((car.speed_mps - 6.0).abs() < 0.01);
    }
}
