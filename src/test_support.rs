//! Shared fixtures of the unit tests: a target-lane car, the bundled road, the
//! default ego model.

use crate::planner::intentions::EgoModel;
use crate::vehicle::bicycle::BicycleParams;
use crate::world::{CarId, CarState, RoadInfo};

/// A 4.8 m × 1.9 m car centred in the target lane at `s_m`, 5 m/s, not accelerating.
pub fn car_at(index: u32, s_m: f64) -> CarState {
    CarState {
        id: CarId(index),
        s_m,
        d_m: 1.85,
        speed_mps: 5.0,
        accel_mps2: 0.0,
        length_m: 4.8,
        width_m: 1.9,
    }
}

/// The bundled road: 3.7 m lanes, the ego lane ending at 200 m, traffic at 5 m/s.
pub fn road() -> RoadInfo {
    RoadInfo {
        ego_lane_d_m: -1.85,
        target_lane_d_m: 1.85,
        ego_lane_end_s_m: 200.0,
        traffic_speed_mps: 5.0,
        speed_limit_mps: 13.89,
    }
}

/// The default ego (4.8 m × 1.9 m, default bicycle limits) on [`road`].
pub fn ego_model() -> EgoModel {
    EgoModel {
        bike: BicycleParams::default(),
        length_m: 4.8,
        width_m: 1.9,
        road: road(),
    }
}
