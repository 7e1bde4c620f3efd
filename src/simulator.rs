//! What the episode loop sees of a traffic simulator: world-frame snapshots in,
//! commands out, one step at a time. `sumo::LibsumoSimulator` is the real one;
//! tests of the loop may script their own.

use crate::policy::PolicyStatus;
use crate::traffic::feed::CarInsertion;
use crate::traffic::threshold::Mode;
use crate::traffic::CarKind;
use crate::world::CarId;
use std::sync::Arc;

/// A vehicle the simulator names in a report.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub enum Vehicle {
    /// The ego.
    Ego,
    /// A traffic car.
    Car(CarId),
    /// Any other vehicle, by the simulator's own id.
    Other(String),
}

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
    /// Length, m (the simulator's own, from the car's vehicle type).
    pub length_m: f64,
    /// Width, m.
    pub width_m: f64,
    /// What the simulator says the car is (`None`: not known).
    pub kind: Option<Arc<CarKind>>,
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
    /// Traffic cars within the observation range, on any lane, by id.
    pub cars: Vec<CarSnapshot>,
    /// Collisions the simulator itself reported in the last step: (collider, victim).
    pub reported_collisions: Vec<(Vehicle, Vehicle)>,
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
    /// Traffic cars whose speed the simulator's model is to follow this step,
    /// within its own acceleration limits: (car, m/s). The queue leader's profile.
    pub car_speeds: Vec<(CarId, f64)>,
    /// Queue cars that enter the simulation now, at their place (the bounded queue).
    pub insertions: Vec<CarInsertion>,
    /// Cars that keep their lane this step (near an ego crossing the marking);
    /// every other car changes lanes as its own model does.
    pub lane_holds: Vec<CarId>,
    /// What a viewer may show of this step (a headless simulator ignores it).
    pub annotations: Annotations,
}

/// What a viewer (sumo-gui) may show of a step: the roles cars play in the merge
/// and what the ego's policy intends. Changes no simulation.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Annotations {
    /// The rear car and its threshold-model mode.
    pub rear: Option<(CarId, Mode)>,
    /// Former rear cars still driven from Rust while they settle.
    pub handing_back: Vec<CarId>,
    /// The ego policy's intention and target gap.
    pub plan: Option<PolicyStatus>,
}

/// What kind of failure a [`SimError`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SimErrorKind {
    /// The simulator is missing or unusable (installation, version); nothing ran.
    Setup,
    /// The simulator refused what the scenario gave it (its configuration,
    /// network or options); nothing ran. The user's to fix, like `Setup`.
    Rejected,
    /// A command to a running simulation failed.
    Command,
}

/// A simulator error: its kind, what was being done, and the simulator's own
/// error as its source.
#[derive(Debug, Clone)]
pub struct SimError {
    kind: SimErrorKind,
    /// For `Rejected`: the scenario key whose file SUMO refused.
    key: &'static str,
    what: String,
    source: Option<Arc<dyn std::error::Error + Send + Sync>>,
}

impl SimError {
    /// The simulator is missing or unusable: `what` says what and how to fix it.
    pub fn setup(what: impl Into<String>) -> Self {
        Self {
            kind: SimErrorKind::Setup,
            key: "",
            what: what.into(),
            source: None,
        }
    }

    /// The simulator refused the scenario's input while `what`, because of
    /// `source`; the scenario key to blame is `network.sumocfg` unless [`SimError::blaming`] says otherwise.
    pub fn rejected(what: impl Into<String>, source: impl std::error::Error + Send + Sync + 'static) -> Self {
        Self {
            kind: SimErrorKind::Rejected,
            key: "network.sumocfg",
            what: what.into(),
            source: Some(Arc::new(source)),
        }
    }

    /// A command failed while `what`, because of `source` (`None`: no further cause).
    pub fn command(what: impl Into<String>, source: Option<Box<dyn std::error::Error + Send + Sync>>) -> Self {
        Self {
            kind: SimErrorKind::Command,
            key: "",
            what: what.into(),
            source: source.map(Arc::from),
        }
    }

    /// Its kind.
    pub fn kind(&self) -> SimErrorKind {
        self.kind
    }

    /// The same error, blaming scenario key `key` (e.g. `traffic.route_files`).
    pub fn blaming(mut self, key: &'static str) -> Self {
        self.key = key;
        self
    }

    /// For a refusal, the scenario key whose file the simulator refused.
    pub fn key(&self) -> Option<&'static str> {
        (self.kind == SimErrorKind::Rejected).then_some(self.key)
    }

    /// True when the user's input or installation is the cause (exit code 2).
    pub fn is_bad_input(&self) -> bool {
        self.kind != SimErrorKind::Command
    }

    /// The message with every cause after it, on one line.
    pub fn chain(&self) -> String {
        let mut text = self.to_string();
        let mut cause = std::error::Error::source(self);
        while let Some(c) = cause {
            text.push_str(": ");
            text.push_str(&c.to_string());
            cause = c.source();
        }
        text.replace(['\n', '\r'], " ")
    }
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.kind {
            SimErrorKind::Command => write!(f, "simulation error: {}", self.what),
            SimErrorKind::Setup | SimErrorKind::Rejected => write!(f, "{}", self.what),
        }
    }
}

impl std::error::Error for SimError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.source.as_deref().map(|e| e as &(dyn std::error::Error + 'static))
    }
}

/// A step-locked simulator.
pub trait Simulator {
    /// The current world.
    fn observe(&mut self) -> Result<WorldSnapshot, SimError>;
    /// Queues the commands for the next step.
    fn apply(&mut self, commands: &Commands) -> Result<(), SimError>;
    /// Advances one step.
    fn step(&mut self) -> Result<(), SimError>;
    /// Where traffic car `id` is now, wherever it is (`None`: not in the simulation).
    fn car(&mut self, id: CarId) -> Result<Option<CarSnapshot>, SimError>;
    /// True when the simulator shows [`Commands::annotations`] (a viewer); they are built only then.
    fn wants_annotations(&self) -> bool {
        false
    }
    /// Ends the simulation, flushing its outputs; it takes no commands after.
    fn end(&mut self) -> Result<(), SimError> {
        Ok(())
    }
}

/// A simulator borrowed is a simulator (an episode may hold either).
impl<S: Simulator + ?Sized> Simulator for &mut S {
    fn observe(&mut self) -> Result<WorldSnapshot, SimError> {
        (**self).observe()
    }
    fn apply(&mut self, commands: &Commands) -> Result<(), SimError> {
        (**self).apply(commands)
    }
    fn step(&mut self) -> Result<(), SimError> {
        (**self).step()
    }
    fn car(&mut self, id: CarId) -> Result<Option<CarSnapshot>, SimError> {
        (**self).car(id)
    }
    fn wants_annotations(&self) -> bool {
        (**self).wants_annotations()
    }
    fn end(&mut self) -> Result<(), SimError> {
        (**self).end()
    }
}
