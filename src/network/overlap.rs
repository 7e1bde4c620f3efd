//! Lanes drawn over each other: where a lane of the ego's approach (a ramp)
//! runs closer to a lane of the target chain than their half-widths allow, as
//! an OpenStreetMap ramp does whose way joins the motorway's centre line at the
//! junction node. SUMO keeps cars of different edges apart by lane, not by
//! their drawn geometry, so two cars it drives side by side there overlap as
//! drawn: an ego SUMO drives (`sumo-lc2013`) touches the car beside it by the
//! own box check, while SUMO reports nothing.

use super::Lane;
use crate::vehicle::path_follow::PathFollower;

/// Overlaps shallower than this are not reported, m: lanes meeting at a
/// junction node touch over their last metre or two by a few centimetres.
pub const MIN_DEPTH_M: f64 = 0.25;

/// The step along the approach lane at which the distance is sampled, m.
const SAMPLE_STEP_M: f64 = 0.5;

/// Where one approach lane is drawn over one lane of the target chain.
#[derive(Debug, Clone, PartialEq)]
pub struct LaneOverlap {
    /// The approach lane (on the ego's route).
    pub approach_lane: String,
    /// The target-chain lane it is drawn over.
    pub chain_lane: String,
    /// The deepest overlap of the two lanes' areas, m: half the sum of their
    /// widths minus the distance between their centre lines.
    pub max_depth_m: f64,
    /// The two centre lines' closest distance there, m: cars centred in their
    /// lanes overlap side by side where it is below their width.
    pub closest_centres_m: f64,
    /// How much of the approach lane's centre line overlaps by more than
    /// [`MIN_DEPTH_M`], m (drawn length).
    pub length_m: f64,
    /// Where the overlap begins, m before the approach lane's end (drawn length).
    pub starts_before_end_m: f64,
}

/// Every pair of an `approach` lane and a `chain` lane (car lanes only)
/// drawn over each other by more than [`MIN_DEPTH_M`], in the approach's order.
pub fn drawn_overlaps(approach: &[Lane], chain: &[Lane]) -> Vec<LaneOverlap> {
    let paths = |lanes: &[Lane]| -> Vec<(Lane, PathFollower)> {
        lanes
            .iter()
            .filter(|l| l.allows_cars)
            .filter_map(|l| PathFollower::new(l.shape.clone()).map(|p| (l.clone(), p)))
            .collect()
    };
    let chain = paths(chain);
    let mut out = Vec::new();
    for (a, along) in paths(approach) {
        let drawn_m = along.length_m();
        let steps = (drawn_m / SAMPLE_STEP_M).ceil() as usize;
        let samples: Vec<f64> = (0..=steps).map(|k| (k as f64 * SAMPLE_STEP_M).min(drawn_m)).collect();
        for (c, beside) in &chain {
            let half_widths = (a.width_m + c.width_m) / 2.0;
            let deep: Vec<(f64, f64)> = samples
                .iter()
                .map(|&at| {
                    let p = along.point_at(at);
                    (half_widths - beside.distance_m(p.x_m, p.y_m), at)
                })
                .filter(|(depth, _)| *depth > MIN_DEPTH_M)
                .collect();
            let Some(&(_, first_at)) = deep.first() else { continue };
            let max_depth_m = deep.iter().map(|(d, _)| *d).fold(f64::MIN, f64::max);
            out.push(LaneOverlap {
                approach_lane: a.id.clone(),
                chain_lane: c.id.clone(),
                max_depth_m,
                closest_centres_m: half_widths - max_depth_m,
                length_m: deep.len() as f64 * SAMPLE_STEP_M,
                starts_before_end_m: drawn_m - first_at,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lane(id: &str, shape: Vec<(f64, f64)>) -> Lane {
        Lane {
            id: id.into(),
            edge: id.split('_').next().unwrap_or(id).into(),
            index: 0,
            length_m: 0.0,
            width_m: 3.2,
            shape,
            speed_mps: 20.0,
            allows_cars: true,
        }
    }

    /// A ramp running 1.6 m beside a motorway lane's centre for its last 40 m
    /// (half a lane over it), 10 m clear before: reported with its depth and
    /// stretch; the same ramp kept a lane's width away is not.
    #[test]
    fn a_ramp_drawn_onto_the_motorway_lane_is_found_and_one_drawn_beside_it_is_not() {
        let motorway = lane("2_0", vec![(0.0, 0.0), (200.0, 0.0)]);
        let ramp = lane("8_0", vec![(100.0, -12.0), (110.0, -1.6), (150.0, -1.6)]);
        let found = drawn_overlaps(std::slice::from_ref(&ramp), std::slice::from_ref(&motorway));
        assert_eq!(found.len(), 1, "{found:?}");
        let o = &found[0];
        assert_eq!((o.approach_lane.as_str(), o.chain_lane.as_str()), ("8_0", "2_0"));
        assert!((o.max_depth_m - 1.6).abs() < 1e-9, "{o:?}");
        assert!((o.closest_centres_m - 1.6).abs() < 1e-9, "{o:?}");
        assert!((40.0..42.5).contains(&o.length_m), "{o:?}");
        assert!((40.0..42.5).contains(&o.starts_before_end_m), "{o:?}");
        let beside = lane("8_0", vec![(100.0, -12.0), (110.0, -3.2), (150.0, -3.2)]);
        assert!(drawn_overlaps(&[beside], std::slice::from_ref(&motorway)).is_empty());
        let footway = Lane {
            allows_cars: false,
            ..ramp
        };
        assert!(
            drawn_overlaps(&[footway], &[motorway]).is_empty(),
            "a footway is no lane of the episode"
        );
    }
}
