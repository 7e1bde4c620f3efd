//! Geometry as properties on random inputs: the box distance is symmetric and
//! does not change under a rigid motion of both boxes; the ego body's distance
//! is the oriented boxes'; the part of a yawed body in the ego lane reaches as
//! far as a brute-force clip of the box says; road ↔ world and our frame ↔
//! SUMO's round-trip, headings near ±π and points near polyline corners included.

use densemerge::geom::contact::EgoBody;
use densemerge::geom::obb::OrientedBox;
use densemerge::geom::RoadFrame;
use densemerge::simulator::Pose;
use densemerge::sumo::frame::{from_sumo, to_sumo};
use proptest::prelude::*;
use std::f64::consts::PI;

fn a_box() -> impl Strategy<Value = OrientedBox> {
    (-30.0..30.0f64, -10.0..10.0f64, -PI..PI, 0.5..12.0f64, 0.5..3.0f64).prop_map(|(x, y, h, l, w)| OrientedBox {
        x_m: x,
        y_m: y,
        heading_rad: h,
        length_m: l,
        width_m: w,
    })
}

/// `b` turned by `angle_rad` about the origin, then moved by (`dx`, `dy`).
fn moved(b: &OrientedBox, angle_rad: f64, dx: f64, dy: f64) -> OrientedBox {
    let (s, c) = angle_rad.sin_cos();
    OrientedBox {
        x_m: c * b.x_m - s * b.y_m + dx,
        y_m: s * b.x_m + c * b.y_m + dy,
        heading_rad: b.heading_rad + angle_rad,
        ..*b
    }
}

/// The polygon `corners` clipped to the half-plane `d ≤ 0` (Sutherland–Hodgman).
fn clip_to_ego_lane(corners: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for k in 0..corners.len() {
        let (p, q) = (corners[k], corners[(k + 1) % corners.len()]);
        let (p_in, q_in) = (p.1 <= 0.0, q.1 <= 0.0);
        if p_in {
            out.push(p);
        }
        if p_in != q_in {
            let t = p.1 / (p.1 - q.1);
            out.push((p.0 + t * (q.0 - p.0), 0.0));
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn the_box_distance_is_symmetric_and_rigid(a in a_box(), b in a_box(), turn in -PI..PI, dx in -1e3..1e3f64, dy in -1e3..1e3f64) {
        let d = a.distance(&b);
        prop_assert!(d >= 0.0);
        prop_assert!((d - b.distance(&a)).abs() < 1e-9, "{} vs {}", d, b.distance(&a));
        let d_moved = moved(&a, turn, dx, dy).distance(&moved(&b, turn, dx, dy));
        prop_assert!((d - d_moved).abs() < 1e-7, "{d} vs {d_moved} after a rigid motion");
        prop_assert_eq!(d == 0.0, a.overlaps(&b));
    }

    #[test]
    fn the_ego_body_distance_is_the_oriented_box_distance(ego in a_box(), car in a_box()) {
        let body = EgoBody::new(ego.x_m, ego.y_m, ego.heading_rad, ego.length_m, ego.width_m);
        let exact = ego.distance(&car);
        prop_assert!((body.distance_to(&car) - exact).abs() < 1e-9);
        // The rollout's cars are aligned with the road: for them the cheap
        // bound from the body's axis-aligned extent never exceeds the exact one.
        let aligned = OrientedBox { heading_rad: 0.0, ..car };
        let bounds = body.bounds();
        prop_assert!(body.bounds_gap(bounds, &aligned) <= ego.distance(&aligned) + 1e-9, "the cheap bound is a lower bound");
    }

    #[test]
    fn the_ego_lane_part_reaches_as_far_as_the_clipped_box(s in -20.0..20.0f64, d in -3.0..3.0f64, h in -1.2..1.2f64, l in 3.0..6.0f64, w in 1.5..2.2f64) {
        let body = EgoBody::new(s, d, h, l, w);
        let clipped = clip_to_ego_lane(&body.corners());
        let brute = clipped.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
        match body.ego_lane_part_front_s_m() {
            None => prop_assert!(clipped.iter().all(|p| p.1 >= 0.0), "nothing in the ego lane: {clipped:?}"),
            Some(front) => prop_assert!((front - brute).abs() < 1e-9, "{front} vs the clip's {brute}"),
        }
    }

    #[test]
    fn our_pose_round_trips_through_sumo_s_front_bumper_and_degrees(x in -1e4..1e4f64, y in -1e4..1e4f64, near in prop::sample::select(vec![PI, -PI, 0.0, PI / 2.0]), jitter in -1e-6..1e-6f64, wide in -PI..PI, length in 2.0..20.0f64, pick_near in any::<bool>()) {
        let h = if pick_near { (near + jitter).clamp(-PI, PI) } else { wide };
        let pose = Pose { x_m: x, y_m: y, heading_rad: h };
        let (fx, fy, deg) = to_sumo(&pose, length);
        prop_assert!((0.0..360.0).contains(&deg), "{deg}");
        let back = from_sumo(fx, fy, deg, length);
        prop_assert!((back.x_m - x).abs() < 1e-6 && (back.y_m - y).abs() < 1e-6, "{back:?} vs {pose:?}");
        let dh = (back.heading_rad - h).rem_euclid(2.0 * PI);
        prop_assert!(dh.min(2.0 * PI - dh) < 1e-9, "{} vs {h}", back.heading_rad);
    }

    #[test]
    fn road_coordinates_round_trip_through_the_world_near_corners(
        turns in prop::collection::vec(-0.5..0.5f64, 1..4),
        first in -PI..PI,
        seg_len in 30.0..120.0f64,
        left_side in any::<bool>(),
        pick in 0.0..1.0f64,
        near_corner in any::<bool>(),
        along in -1.0..1.0f64,
        d in -4.0..6.0f64,
    ) {
        // A polyline of equal segments turning by `turns` at each corner.
        let mut points = vec![(0.0, 0.0)];
        let mut heading = first;
        for t in std::iter::once(0.0).chain(turns.iter().copied()) {
            heading += t;
            let &(x, y) = points.last().expect("a point");
            points.push((x + seg_len * heading.cos(), y + seg_len * heading.sin()));
        }
        let frame = RoadFrame::new(points, 10.0, left_side, 3.7).expect("a frame");
        let corners: Vec<f64> = (1..=turns.len()).map(|k| k as f64 * seg_len - 10.0).collect();
        // On the inner side of a corner that turns by α, within |offset| · tan(α / 2)
        // of it, two segments are equally near: there `(s, d)` names no one point.
        let offset = (d - 3.7 / 2.0).abs();
        let band = |k: usize| offset * (turns[k].abs() / 2.0).tan() + 1e-6;
        let s = if near_corner {
            // Within a metre of a corner, just outside its band.
            let k = ((pick * turns.len() as f64) as usize).min(turns.len() - 1);
            let at = if along >= 0.0 { band(k) + along } else { -band(k) + along };
            corners[k] + at
        } else {
            pick * (seg_len * (turns.len() + 1) as f64) - 10.0
        };
        prop_assume!((0..turns.len()).all(|k| (s - corners[k]).abs() >= band(k)));
        let (x, y) = frame.to_world(s, d);
        let (s2, d2) = frame.to_road(x, y);
        prop_assert!((s2 - s).abs() < 1e-6 && (d2 - d).abs() < 1e-6, "({s}, {d}) came back as ({s2}, {d2})");
        let rel = 0.3 * along;
        let world = frame.heading_to_world(s, rel);
        prop_assert!((frame.heading_to_road(s, world) - rel).abs() < 1e-9);
    }
}
