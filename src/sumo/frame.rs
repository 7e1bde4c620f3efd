//! SUMO's vehicle frame ↔ ours. SUMO reports a vehicle by its front-bumper
//! point and a heading in navigation degrees (clockwise from north); we use the
//! centre and radians counter-clockwise from +x.

use crate::geom::wrap_angle_rad;
use crate::simulator::Pose;

/// Navigation degrees (clockwise from north, [0, 360)) of a heading in radians.
pub fn heading_to_sumo_deg(heading_rad: f64) -> f64 {
    (90.0 - heading_rad.to_degrees()).rem_euclid(360.0)
}

/// Radians (counter-clockwise from +x, (−π, π]) of a SUMO angle in degrees.
pub fn heading_from_sumo_deg(angle_deg: f64) -> f64 {
    wrap_angle_rad((90.0 - angle_deg).to_radians())
}

/// SUMO's (front-bumper point, degrees) of a centre pose of a vehicle `length_m` long.
pub fn to_sumo(pose: &Pose, length_m: f64) -> (f64, f64, f64) {
    let half = length_m / 2.0;
    (
        pose.x_m + half * pose.heading_rad.cos(),
        pose.y_m + half * pose.heading_rad.sin(),
        heading_to_sumo_deg(pose.heading_rad),
    )
}

/// Centre pose of a vehicle `length_m` long from SUMO's front-bumper point and degrees.
pub fn from_sumo(front_x_m: f64, front_y_m: f64, angle_deg: f64, length_m: f64) -> Pose {
    let heading = heading_from_sumo_deg(angle_deg);
    let half = length_m / 2.0;
    Pose {
        x_m: front_x_m - half * heading.cos(),
        y_m: front_y_m - half * heading.sin(),
        heading_rad: heading,
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn known_poses_give_known_front_bumpers_and_navigation_degrees() {
        // Heading east (+x): front bumper 2.4 m ahead in x, SUMO angle 90°.
        let east = super::to_sumo(
            &super::Pose {
                x_m: 10.0,
                y_m: 5.0,
                heading_rad: 0.0,
            },
            4.8,
        );
        assert_eq!(east, (12.4, 5.0, 90.0));
        // Heading north (+y): front 2.4 m up, SUMO angle 0°.
        let (x, y, deg) = super::to_sumo(
            &super::Pose {
                x_m: 0.0,
                y_m: 0.0,
                heading_rad: std::f64::consts::FRAC_PI_2,
            },
            4.8,
        );
        assert!(
            x.abs() < 1e-12 && (y - 2.4).abs() < 1e-12 && deg.abs() < 1e-12,
            "{x} {y} {deg}"
        );
        // Heading west: SUMO 270°; heading 30° left of east: SUMO 60°.
        assert!(
            (super::to_sumo(
                &super::Pose {
                    x_m: 0.0,
                    y_m: 0.0,
                    heading_rad: std::f64::consts::PI
                },
                4.8
            )
            .2 - 270.0)
                .abs()
                < 1e-9
        );
        assert!((super::heading_to_sumo_deg(30f64.to_radians()) - 60.0).abs() < 1e-9);
        // And back: SUMO's front at (12.4, 5), 90°, is our centre (10, 5), heading 0.
        let c = super::from_sumo(12.4, 5.0, 90.0, 4.8);
        assert!((c.x_m - 10.0).abs() < 1e-12 && (c.y_m - 5.0).abs() < 1e-12 && c.heading_rad.abs() < 1e-12);
    }

    use super::*;

    #[test]
    fn east_is_ninety_degrees_and_north_is_zero() {
        assert!((heading_to_sumo_deg(0.0) - 90.0).abs() < 1e-12);
        assert!(heading_to_sumo_deg(std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((heading_from_sumo_deg(180.0) + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn centre_front_bumper_round_trip() {
        for heading in [-3.0, -1.2, 0.0, 0.05, 1.0, 2.9] {
            let p = Pose {
                x_m: 12.5,
                y_m: -3.4,
                heading_rad: heading,
            };
            let (fx, fy, deg) = to_sumo(&p, 4.8);
            assert!(((fx - p.x_m).hypot(fy - p.y_m) - 2.4).abs() < 1e-12);
            let back = from_sumo(fx, fy, deg, 4.8);
            assert!((back.x_m - p.x_m).abs() < 1e-9 && (back.y_m - p.y_m).abs() < 1e-9);
            assert!(wrap_angle_rad(back.heading_rad - p.heading_rad).abs() < 1e-12);
        }
    }
}
