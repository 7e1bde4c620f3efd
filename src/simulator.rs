//! What the episode loop sees of a traffic simulator: world-frame snapshots in,
//! commands out, one step at a time. `sumo::LibsumoSimulator` is the real one;
//! tests of the loop may script their own.

use crate::world::CarId;

/// A pose in the world frame: centre point and heading.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose {
    /// Centre, m.
    pub x_m: f64,
    /// Centre, m.
    pub y_m: f64,
    /// Heading, rad, counter-clockwise from +x.
    pub heading_rad: f64,
}

/// A traffic car as the simulator reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct CarSnapshot {
    /// The car.
    pub id: CarId,
    /// Centre pose.
    pub pose: Pose,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Acceleration over the last step, m/s².
    pub accel_mps2: f64,
}

/// The simulated world after a step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WorldSnapshot {
    /// Simulator clock, s.
    pub time_s: f64,
    /// Where the simulator has the ego (`None` if it lost it).
    pub ego: Option<Pose>,
    /// The ego's speed as the simulator has it, m/s.
    pub ego_speed_mps: f64,
    /// Traffic cars within the observation range, by id.
    pub cars: Vec<CarSnapshot>,
    /// Collisions the simulator itself reported in the last step, as id pairs.
    pub reported_collisions: Vec<(String, String)>,
}

/// Where Rust puts the ego for the next step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EgoPlacement {
    /// Its pose after the step.
    pub pose: Pose,
    /// Its speed, m/s.
    pub speed_mps: f64,
}

/// What Rust commands before a step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Commands {
    /// The ego's placement (`None`: the simulator drives the ego itself).
    pub ego: Option<EgoPlacement>,
    /// Traffic cars whose acceleration Rust sets this step: (car, m/s²).
    pub car_accelerations: Vec<(CarId, f64)>,
    /// Traffic cars handed back to the simulator's own model this step.
    pub car_releases: Vec<CarId>,
}

/// A simulator error. `Setup` means the simulator could not be made (bad
/// installation, wrong version); `Command` that a running simulation failed.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SimError {
    /// The simulator is missing or unusable; nothing ran.
    #[error("{0}")]
    Setup(String),
    /// A command to a running simulation failed.
    #[error("simulation error: {0}")]
    Command(String),
}

/// A step-locked simulator.
pub trait Simulator {
    /// The current world.
    fn observe(&mut self) -> Result<WorldSnapshot, SimError>;
    /// Queues the commands for the next step.
    fn apply(&mut self, commands: &Commands) -> Result<(), SimError>;
    /// Advances one step.
    fn step(&mut self) -> Result<(), SimError>;
}
