//! Where the ego may drive: the lanes of its approach (a strip about their
//! centre line, each lane its own width, in world coordinates), the ego lane
//! and the target lane (strips of the road frame). A body with a corner
//! further than [`OFF_ROAD_TOLERANCE_M`] outside all of them has left the
//! road (outcome `off_road`). The approach also says where its zone starts,
//! which car ahead on it the ego follows, and keeps an imported ramp's
//! centre line off the marking.

use crate::geom::RoadFrame;
use crate::vehicle::idm::{acceleration_mps2, IdmParams, Leader};
use crate::vehicle::path_follow::{PathFollower, PathVertex};

/// How far outside every lane a corner of the body may be before the ego
/// counts as off the road, m (a wheel on the edge line, a junction's corner).
pub const OFF_ROAD_TOLERANCE_M: f64 = 0.5;

/// How far the ego's side keeps from the marking while it follows its
/// approach beside the target lane, m.
pub const APPROACH_MARKING_CLEARANCE_M: f64 = 0.2;
/// An approach segment within this angle of the road's direction runs beside
/// the target lane (a steeper one crosses the road, e.g. on a bridge), rad.
pub const ALONG_THE_ROAD_RAD: f64 = std::f64::consts::FRAC_PI_4;
/// How far ahead along its approach the ego looks for a car to follow, m.
pub const APPROACH_LOOKAHEAD_M: f64 = 80.0;

/// The ego's approach to the merge zone (`ego.route`): the path it follows
/// (its route's lanes, then the ego lane; world coordinates) and where on it
/// the zone starts.
#[derive(Debug, Clone, PartialEq)]
pub struct Approach {
    /// The lanes' centre line, with their speed limits and widths.
    pub path: PathFollower,
    /// Arc length of the path at which the ego lane starts, m.
    pub zone_arc_m: f64,
}

/// A car as the approach sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarOnPath {
    /// World centre, m.
    pub x_m: f64,
    /// World centre, m.
    pub y_m: f64,
    /// Length, m.
    pub length_m: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
}

/// The approach's vertices (world coordinates) with every point that runs
/// along the road (`frame`) within `s_range_m` (the target chain before the
/// zone) kept at least [`APPROACH_MARKING_CLEARANCE_M`] plus half the ego's
/// width (`half_ego_m`) on the ego's side of the marking. An imported ramp is
/// drawn on its OSM way, whose last metres often lie on the motorway's own
/// lanes: followed as drawn, the ego's body would cross into the target lane
/// before the zone.
pub fn keep_off_the_marking(vertices: &mut [PathVertex], frame: &RoadFrame, half_ego_m: f64, s_range_m: (f64, f64)) {
    let limit = -(half_ego_m + APPROACH_MARKING_CLEARANCE_M);
    let road: Vec<(f64, f64)> = vertices.iter().map(|v| frame.to_road(v.at.0, v.at.1)).collect();
    for (i, v) in vertices.iter_mut().enumerate() {
        let (a, b) = (road[i.saturating_sub(1)], road[(i + 1).min(road.len() - 1)]);
        let heading = (b.1 - a.1).atan2(b.0 - a.0);
        let (s, d) = road[i];
        if (s_range_m.0..=s_range_m.1).contains(&s) && heading.abs() < ALONG_THE_ROAD_RAD && d > limit {
            v.at = frame.to_world(s, limit);
        }
    }
}

/// How the ego follows a car ahead on its approach (its route's lanes, where
/// the user's demand drives too): IDM with a 2 m minimum gap and a 1.2 s
/// headway, its desired speed the approach's own.
fn follow_params(desired_speed_mps: f64) -> IdmParams {
    IdmParams {
        desired_speed_mps: desired_speed_mps.max(0.1),
        time_headway_s: 1.2,
        min_gap_m: 2.0,
        max_accel_mps2: 1.5,
        comfort_decel_mps2: 2.0,
        delta: 4.0,
        coolness: 0.0,
    }
}

impl Approach {
    /// `path` with its zone starting at the path's point `zone_start` (the
    /// ego lane's first point, m); without such a point, at the arc length
    /// nearest to it.
    pub fn new(path: PathFollower, zone_start: (f64, f64)) -> Self {
        let zone_arc_m = path
            .arc_of_point(zone_start.0, zone_start.1)
            .unwrap_or_else(|| path.project(zone_start.0, zone_start.1));
        Self { path, zone_arc_m }
    }

    /// The nearest of `cars` ahead of the ego on the approach's lanes within
    /// [`APPROACH_LOOKAHEAD_M`] of `along_m` (its centre within half the
    /// lane's width of the path, at most 2 m): the gap along the path from the
    /// ego's front (`ego_length_m`) to its rear, m, and its speed, m/s.
    pub fn leader(&self, along_m: f64, ego_length_m: f64, cars: &[CarOnPath]) -> Option<Leader> {
        cars.iter()
            .filter_map(|c| {
                let (arc, dist) = self.path.project_near(c.x_m, c.y_m, along_m, APPROACH_LOOKAHEAD_M);
                let on_lane = dist <= self.path.half_width_at(arc).min(2.0);
                let ahead = arc > along_m && arc - along_m < APPROACH_LOOKAHEAD_M;
                let gap = arc - along_m - (ego_length_m + c.length_m) / 2.0;
                (on_lane && ahead).then(|| Leader::at(gap, c.speed_mps))
            })
            .min_by(|a, b| a.gap_m.total_cmp(&b.gap_m))
    }

    /// `accel_mps2` capped by following the approach's car ahead
    /// ([`Self::leader`]) at the approach's speed `desired_mps` (unchanged
    /// without one); the ego is `ego_length_m` long at `speed_mps`.
    pub fn follow(
        &self,
        along_m: f64,
        (ego_length_m, speed_mps): (f64, f64),
        desired_mps: f64,
        cars: &[CarOnPath],
        accel_mps2: f64,
    ) -> f64 {
        match self.leader(along_m, ego_length_m, cars) {
            Some(l) => accel_mps2.min(acceleration_mps2(&follow_params(desired_mps), speed_mps, Some(l))),
            None => accel_mps2,
        }
    }
}

/// A corner of the ego's body in the road frame `(s, d)` and in world coordinates `(x, y)`, m.
pub type Corner = ((f64, f64), (f64, f64));

/// The ego and target lanes as strips of the road frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadArea {
    /// Where the ego lane starts and ends along the road, m.
    pub ego_lane_s_m: (f64, f64),
    /// The ego lane's width, m (it lies at `-width ≤ d ≤ 0`).
    pub ego_lane_width_m: f64,
    /// The target lane's chain along the road, m.
    pub target_s_m: (f64, f64),
    /// The target lane's width, m (it lies at `0 ≤ d ≤ width`).
    pub target_lane_width_m: f64,
}

impl RoadArea {
    /// How far `(s, d)` lies outside the ego and target lanes, m (≤ 0: on one).
    pub fn outside_lanes_m(&self, s_m: f64, d_m: f64) -> f64 {
        let outside = |(s0, s1): (f64, f64), (d0, d1): (f64, f64)| (s0 - s_m).max(s_m - s1).max(d0 - d_m).max(d_m - d1);
        let ego = outside(self.ego_lane_s_m, (-self.ego_lane_width_m, 0.0));
        let target = outside(self.target_s_m, (0.0, self.target_lane_width_m));
        ego.min(target)
    }

    /// Whether a corner of the body (`corners`: each in the road frame and in
    /// world coordinates, m) lies more than [`OFF_ROAD_TOLERANCE_M`] outside
    /// the ego and target lanes and the lanes of `approach` near `along_m`
    /// (within `reach_m` of arc length).
    pub fn off_road(&self, corners: &[Corner], approach: Option<&Approach>, along_m: f64, reach_m: f64) -> bool {
        corners.iter().any(|&((s, d), (x, y))| {
            let mut out = self.outside_lanes_m(s, d);
            if let Some(a) = approach.filter(|_| out > OFF_ROAD_TOLERANCE_M) {
                out = out.min(a.path.outside_lanes_m(x, y, along_m - reach_m, along_m + reach_m));
            }
            out > OFF_ROAD_TOLERANCE_M
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points of a world whose road frame is the world's own (`s = x`, `d = y`).
    fn both(points: &[(f64, f64)]) -> Vec<Corner> {
        points.iter().map(|&p| (p, p)).collect()
    }

    /// A straight road along +x whose marking is `y = 0` (the target lane above it).
    fn straight() -> RoadFrame {
        RoadFrame::new(vec![(-2000.0, 1.85), (2000.0, 1.85)], 2000.0, true, 3.7).expect("frame")
    }

    fn area() -> RoadArea {
        RoadArea {
            ego_lane_s_m: (0.0, 200.0),
            ego_lane_width_m: 3.5,
            target_s_m: (-500.0, 700.0),
            target_lane_width_m: 3.5,
        }
    }

    #[test]
    fn the_lanes_are_on_the_road_and_beyond_their_edges_is_not() {
        let a = area();
        assert!(a.outside_lanes_m(100.0, -1.75) < 0.0, "the ego lane");
        assert!(a.outside_lanes_m(-300.0, 1.75) < 0.0, "the target lane upstream");
        assert!(
            (a.outside_lanes_m(100.0, -4.5) - 1.0).abs() < 1e-12,
            "1 m off the ego lane's edge"
        );
        assert!(
            (a.outside_lanes_m(-100.0, -1.0) - 1.0).abs() < 1e-12,
            "beside the target lane before the zone"
        );
        assert!(
            !a.off_road(&both(&[(100.0, -3.9)]), None, 0.0, 0.0),
            "within the tolerance"
        );
        assert!(
            a.off_road(&both(&[(100.0, 1.0), (100.0, -4.1)]), None, 0.0, 0.0),
            "one corner is enough"
        );
    }

    /// A ramp drawn onto the motorway's lane before the zone is kept 1.15 m
    /// off the marking there; its part across the road (a bridge) and in the
    /// zone are left as drawn.
    #[test]
    fn an_approach_drawn_over_the_marking_is_kept_off_it_before_the_zone() {
        let v = |s: f64, d: f64| PathVertex {
            at: (s, d),
            limit_mps: 20.0,
            half_width_m: 1.6,
        };
        let mut path = vec![
            v(-300.0, 20.0),
            v(-300.0, -10.0),
            v(-100.0, -4.0),
            v(-50.0, -0.5),
            v(0.0, -1.6),
            v(50.0, -0.2),
        ];
        keep_off_the_marking(&mut path, &straight(), 0.95, (-1000.0, 0.0));
        let d: Vec<f64> = path.iter().map(|p| (p.at.1 * 1e9).round() / 1e9).collect();
        assert_eq!(d, [20.0, -10.0, -4.0, -1.15, -1.6, -0.2]);
    }

    /// A ramp 10 m to the side: on it is on the road, between it and the
    /// lanes is not.
    #[test]
    fn the_approach_is_a_strip_of_its_lanes_width() {
        let ramp = PathFollower::with_lanes(
            [(-100.0, -12.0), (0.0, -12.0)]
                .into_iter()
                .map(|at| PathVertex {
                    at,
                    limit_mps: 20.0,
                    half_width_m: 1.6,
                })
                .collect(),
        )
        .expect("path");
        let approach = Approach::new(ramp, (0.0, -12.0));
        assert_eq!(approach.zone_arc_m, 100.0);
        let a = area();
        assert!(!a.off_road(&both(&[(-50.0, -13.5)]), Some(&approach), 50.0, 10.0));
        assert!(a.off_road(&both(&[(-50.0, -6.0)]), Some(&approach), 50.0, 10.0));
        assert!(
            a.off_road(&both(&[(-50.0, -13.5)]), Some(&approach), 90.0, 10.0),
            "only the approach's lanes near the ego count"
        );
    }
}
