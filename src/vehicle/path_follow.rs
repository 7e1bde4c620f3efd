//! Following a polyline with the kinematic bicycle: pure pursuit of the point a
//! look-ahead distance further along it, and a speed law that keeps to the
//! path's speed limits and, ahead of every bend, to a lateral-acceleration
//! bound. It drives the ego along its approach (an on-ramp, a loop ramp)
//! before the merge zone, in the road frame. Progress along the path is
//! tracked from the last known arc length, so that a loop whose later part
//! passes near an earlier one is never cut across.

use super::bicycle::{BicycleInput, BicycleParams, BicycleState};
use super::tracking::{accel_towards_speed, TrackingGains};

/// A polyline with its arc length and a speed limit per segment.
#[derive(Debug, Clone, PartialEq)]
pub struct PathFollower {
    points: Vec<(f64, f64)>,
    /// Arc length at each point, m.
    cumulative_m: Vec<f64>,
    /// Speed limit of the segment starting at each point, m/s (∞: none).
    limits_mps: Vec<f64>,
    /// Half the width of the lane the segment starting at each point lies on, m (∞: unknown).
    half_widths_m: Vec<f64>,
}

/// A point of a path to be: where it is, and the lane the segment from it lies on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathVertex {
    /// Position, m.
    pub at: (f64, f64),
    /// Speed limit from here to the next point, m/s (∞: none).
    pub limit_mps: f64,
    /// Half the lane's width from here to the next point, m (∞: unknown).
    pub half_width_m: f64,
}

/// The largest lateral acceleration the speed law plans for in a bend, m/s².
pub const MAX_LAT_ACCEL_MPS2: f64 = 2.0;
/// The deceleration the speed law plans with to slow for a bend or a lower limit, m/s².
pub const PLAN_DECEL_MPS2: f64 = 1.5;
/// Half the arc over which a bend's curvature is measured, m (a polyline's
/// corners are smoothed over it).
const CURVATURE_HALF_ARC_M: f64 = 5.0;
/// How far the chord to the aim point may stray from a bend's arc, m.
const BEND_CHORD_ERROR_M: f64 = 0.15;
/// The shortest look-ahead in a bend, m (shorter, the steering oscillates).
const MIN_LOOKAHEAD_M: f64 = 3.0;
/// How far behind the last known arc length a projection may fall, m.
const PROJECT_BACK_M: f64 = 2.0;
/// How far ahead of it a projection may jump beyond a step's travel, m.
const PROJECT_AHEAD_M: f64 = 5.0;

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
        let vertices = points.into_iter().map(|at| PathVertex {
            at,
            limit_mps: f64::INFINITY,
            half_width_m: f64::INFINITY,
        });
        Self::with_lanes(vertices.collect())
    }

    /// The path through `vertices`, each segment with its lane's speed limit
    /// and width; `None` with fewer than two distinct points.
    pub fn with_lanes(vertices: Vec<PathVertex>) -> Option<Self> {
        let mut kept: Vec<(f64, f64)> = Vec::with_capacity(vertices.len());
        let mut limits: Vec<f64> = Vec::with_capacity(vertices.len());
        let mut half_widths: Vec<f64> = Vec::with_capacity(vertices.len());
        for v in vertices {
            let p = v.at;
            if kept.last().is_none_or(|q| (p.0 - q.0).hypot(p.1 - q.1) > 1e-9) {
                kept.push(p);
                limits.push(v.limit_mps);
                half_widths.push(v.half_width_m);
            } else if let (Some(l), Some(w)) = (limits.last_mut(), half_widths.last_mut()) {
                // A repeated point: the later lane's segment starts here.
                (*l, *w) = (v.limit_mps, v.half_width_m);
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
            limits_mps: limits,
            half_widths_m: half_widths,
        })
    }

    /// Half the width of the lane at arc length `along_m`, m (∞: unknown).
    pub fn half_width_at(&self, along_m: f64) -> f64 {
        self.half_widths_m[self.segment_at(along_m.max(0.0))]
    }

    /// How far `(x, y)` lies outside the lanes of the path within `[lo, hi]`
    /// of arc length: its distance to the nearest point there less that
    /// lane's half-width, m (≤ 0: on a lane).
    pub fn outside_lanes_m(&self, x_m: f64, y_m: f64, lo: f64, hi: f64) -> f64 {
        let (along, dist) = self.nearest(x_m, y_m, lo.max(0.0), hi);
        dist - self.half_width_at(along)
    }

    /// Index of the segment holding arc length `along_m` (clamped).
    fn segment_at(&self, along_m: f64) -> usize {
        self.cumulative_m
            .windows(2)
            .position(|w| along_m <= w[1])
            .unwrap_or(self.points.len() - 2)
    }

    /// The speed limit at arc length `along_m`, m/s (∞: none).
    pub fn limit_at(&self, along_m: f64) -> f64 {
        self.limits_mps[self.segment_at(along_m.max(0.0))]
    }

    /// The path's curvature at arc length `along_m`: its change of direction
    /// over the arc ±5 m about it, per metre, 1/m.
    pub fn curvature_at(&self, along_m: f64) -> f64 {
        let h = CURVATURE_HALF_ARC_M;
        let a = self.point_at((along_m - h).max(0.0)).heading_rad;
        let b = self.point_at((along_m + h).min(self.length_m())).heading_rad;
        let turn = (b - a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
        turn.abs() / (2.0 * h)
    }

    /// The speed to drive at `along_m`, m/s: at most `cap_mps`, the speed
    /// limit here, and whatever lets it slow at [`PLAN_DECEL_MPS2`] to every
    /// limit and every bend's speed (lateral acceleration at most
    /// [`MAX_LAT_ACCEL_MPS2`]) within its braking distance ahead.
    pub fn speed_at(&self, along_m: f64, cap_mps: f64) -> f64 {
        let allowed = |a: f64| {
            let k = self.curvature_at(a);
            let bend = if k > 1e-9 {
                (MAX_LAT_ACCEL_MPS2 / k).sqrt()
            } else {
                f64::INFINITY
            };
            bend.min(self.limit_at(a))
        };
        let mut v = cap_mps.min(allowed(along_m));
        let horizon = cap_mps * cap_mps / (2.0 * PLAN_DECEL_MPS2) + CURVATURE_HALF_ARC_M;
        let step = 2.0;
        let mut x = step;
        while x <= horizon && along_m + x <= self.length_m() {
            let ahead = allowed(along_m + x);
            v = v.min((ahead * ahead + 2.0 * PLAN_DECEL_MPS2 * x).sqrt());
            x += step;
        }
        v.max(0.0)
    }

    /// The pure-pursuit look-ahead at `along_m`, m: `nominal_m`, shortened in
    /// a bend ahead so that the chord to the aim point strays at most
    /// [`BEND_CHORD_ERROR_M`] from the arc (`L² / 8R`), but never below
    /// [`MIN_LOOKAHEAD_M`].
    fn lookahead_m(&self, along_m: f64, nominal_m: f64) -> f64 {
        let mut k: f64 = 0.0;
        let mut x = 0.0;
        while x <= nominal_m {
            k = k.max(self.curvature_at(along_m + x));
            x += 2.0;
        }
        if k <= 1e-9 {
            return nominal_m;
        }
        nominal_m.min((8.0 * BEND_CHORD_ERROR_M / k).sqrt().max(MIN_LOOKAHEAD_M))
    }

    /// The arc length of the path's point nearest `(x, y)` within
    /// [`PROJECT_BACK_M`] behind `last_m` and `reach_m` + [`PROJECT_AHEAD_M`]
    /// ahead of it (a step's travel: progress is never read off a far part of
    /// a loop), with the distance to it, m.
    pub fn project_near(&self, x_m: f64, y_m: f64, last_m: f64, reach_m: f64) -> (f64, f64) {
        let (lo, hi) = (last_m - PROJECT_BACK_M, last_m + reach_m.max(0.0) + PROJECT_AHEAD_M);
        self.nearest(x_m, y_m, lo.max(0.0), hi)
    }

    /// The nearest point to `(x, y)` with arc length in `[lo, hi]`: `(arc length, distance)`, m.
    fn nearest(&self, x_m: f64, y_m: f64, lo: f64, hi: f64) -> (f64, f64) {
        let lo = lo.min(self.length_m());
        let mut best = (f64::INFINITY, lo.min(self.length_m()));
        for (i, w) in self.points.windows(2).enumerate() {
            let (c0, c1) = (self.cumulative_m[i], self.cumulative_m[i + 1]);
            if c1 < lo || c0 > hi {
                continue;
            }
            let (a, b) = (w[0], w[1]);
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let len = c1 - c0;
            let t_lo = ((lo - c0) / len).max(0.0);
            let t_hi = ((hi - c0) / len).min(1.0);
            let t = (((x_m - a.0) * dx + (y_m - a.1) * dy) / (dx * dx + dy * dy)).clamp(t_lo, t_hi);
            let dist = (x_m - (a.0 + t * dx)).hypot(y_m - (a.1 + t * dy));
            if dist < best.0 {
                best = (dist, c0 + t * len);
            }
        }
        (best.1, best.0)
    }

    /// Arc length of the first point at `(x, y)` (to 1 mm), m: where a lane of the path starts.
    pub fn arc_of_point(&self, x_m: f64, y_m: f64) -> Option<f64> {
        self.points
            .iter()
            .position(|p| (p.0 - x_m).hypot(p.1 - y_m) < 1e-3)
            .map(|i| self.cumulative_m[i])
    }

    /// Length of the path, m.
    pub fn length_m(&self) -> f64 {
        self.cumulative_m[self.cumulative_m.len() - 1]
    }

    /// The point `along_m` along the path (clamped to it; beyond its end, the
    /// last segment goes on straight).
    pub fn point_at(&self, along_m: f64) -> PathPoint {
        let along = along_m.max(0.0);
        let i = self.segment_at(along);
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
        self.nearest(x_m, y_m, 0.0, f64::INFINITY).0
    }

    /// The distance from `(x, y)` to the path's nearest point, m.
    pub fn distance_m(&self, x_m: f64, y_m: f64) -> f64 {
        self.nearest(x_m, y_m, 0.0, f64::INFINITY).1
    }

    /// The input that keeps a car in `state`, `along_m` along the path, on it
    /// at up to `target_speed_mps` ([`Self::speed_at`]): pure pursuit of the
    /// point a look-ahead (`gains`) further along it.
    pub fn input(
        &self,
        bike: &BicycleParams,
        gains: &TrackingGains,
        state: &BicycleState,
        along_m: f64,
        target_speed_mps: f64,
    ) -> BicycleInput {
        let lookahead = self.lookahead_m(along_m, gains.lookahead_m(state.speed_mps));
        let target_speed_mps = self.speed_at(along_m, target_speed_mps);
        let aim = self.point_at(along_m + lookahead);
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

    /// A loop whose exit runs 2 m beside its entry: 0.6 m off the entry
    /// towards the exit, the nearest point of the whole path is on the exit
    /// (a follower aiming from there cuts across the loop); progress tracked
    /// from the last arc length stays on the entry.
    #[test]
    fn progress_along_a_loop_is_not_read_off_its_exit_beside_its_entry() {
        let mut points = vec![(-50.0, 0.0), (0.0, 0.0)];
        points.extend((1..36).map(|k| {
            let a = (k as f64 * 10.0).to_radians();
            (20.0 * a.sin(), 21.0 - 21.0 * a.cos())
        }));
        points.extend([(0.0, 2.0), (-60.0, 2.0)]);
        let p = PathFollower::new(points).expect("path");
        let (x, y) = (-20.0, 1.4);
        let global = p.project(x, y);
        assert!(global > 100.0, "the exit is nearer: {global}");
        let (along, dist) = p.project_near(x, y, 29.5, 1.0);
        assert!(
            (along - 30.0).abs() < 1e-9 && (dist - 1.4).abs() < 1e-9,
            "{along} {dist}"
        );
    }

    #[test]
    fn the_speed_keeps_to_the_limit_and_slows_ahead_of_a_bend() {
        let mut vertices: Vec<PathVertex> = [(0.0, 0.0), (400.0, 0.0)]
            .map(|at| PathVertex {
                at,
                limit_mps: 25.0,
                half_width_m: 1.6,
            })
            .to_vec();
        vertices.extend((1..=18).map(|k| {
            let a = (k as f64 * 10.0).to_radians();
            PathVertex {
                at: (400.0 + 40.0 * a.sin(), 40.0 - 40.0 * a.cos()),
                limit_mps: 25.0,
                half_width_m: 1.6,
            }
        }));
        let p = PathFollower::with_lanes(vertices).expect("path");
        assert_eq!(
            p.speed_at(0.0, 30.0),
            25.0,
            "the limit on the straight, far from the bend"
        );
        let bend = (MAX_LAT_ACCEL_MPS2 * 40.0).sqrt();
        let in_bend = p.speed_at(450.0, 30.0);
        // A coarse polyline reads a little sharper over ±5 m: never faster than the bend allows.
        assert!(
            in_bend <= bend * 1.01 && in_bend > 0.85 * bend,
            "{in_bend} against {bend}"
        );
        let before = p.speed_at(390.0, 30.0);
        assert!(
            before < 25.0 && before > bend,
            "slowing at most 1.5 m/s² before it: {before}"
        );
        assert!(before <= (bend * bend + 2.0 * PLAN_DECEL_MPS2 * 15.0).sqrt() + 1e-9);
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
        let mut along = 5.0;
        for _ in 0..400 {
            along = p.project_near(car.x_m, car.y_m, along, car.speed_mps * 0.1).0;
            car = bike.step(&car, p.input(&bike, &gains, &car, along, 6.0), 0.1);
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
