//! Target-lane traffic, pure and seeded: the initial queue (positions, gaps
//! and each car's IDM headway) and the paper's stochastic threshold model that
//! overrides the rear car.

pub mod queue;
pub mod rear_car;
pub mod threshold;
