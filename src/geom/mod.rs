//! Geometry shared by every module: oriented boxes, the one contact model
//! (ego box against car boxes and the lane-end wall) and the road frame `(s, d)`
//! built from lane geometry.

pub mod contact;
pub mod obb;
pub mod road_frame;

pub use obb::OrientedBox;
pub use road_frame::RoadFrame;

/// Wraps an angle, rad, into (−π, π].
pub fn wrap_angle_rad(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut w = a.rem_euclid(two_pi);
    if w > std::f64::consts::PI {
        w -= two_pi;
    }
    w
}
