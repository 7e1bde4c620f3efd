//! Hooks into the episode loop: what was decided before a step and what
//! happened after it, for traces, plots and tests; `()` ignores both.

use crate::simulator::{Pose, WorldSnapshot};
use crate::traffic::rear_car::TrafficStep;
use crate::world::{CarState, EgoState};

/// What happened in one step, for observers (traces, tests).
#[derive(Debug, Clone, Copy)]
pub struct StepRecord<'a> {
    /// Episode time after the step, s.
    pub time_s: f64,
    /// The ego as Rust integrated it.
    pub ego: EgoState,
    /// The ego's world pose as Rust placed it.
    pub ego_pose: Pose,
    /// The ego's world pose as the simulator reports it.
    pub ego_reported: Option<Pose>,
    /// Observed cars in the road frame, sorted by `s`.
    pub cars: &'a [CarState],
    /// The raw snapshot.
    pub snapshot: &'a WorldSnapshot,
}

/// What was decided at the start of a step, from the world at `time_s`.
#[derive(Debug, Clone, Copy)]
pub struct DecisionRecord<'a> {
    /// Episode time of the observation the decisions were made on, s.
    pub time_s: f64,
    /// The ego then.
    pub ego: EgoState,
    /// The cars the ego could see then, sorted by `s`.
    pub visible: &'a [CarState],
    /// The traffic model's overrides for the coming step.
    pub traffic: &'a TrafficStep,
    /// What bound the ego's acceleration for the coming step: a
    /// `planner::limits::Limit` name, `approach`, `unseen_car_ahead` (None: the
    /// simulator drives the ego, or its policy does not say).
    pub binding_limit: Option<&'static str>,
}

/// Receives every step; `()` ignores them.
pub trait StepObserver {
    /// Called before each step, once the policy and the traffic model have decided.
    fn on_decision(&mut self, _record: &DecisionRecord) {}
    /// Called after each step's checks.
    fn on_step(&mut self, _record: &StepRecord) {}
}

impl StepObserver for () {}

/// An observer borrowed is an observer (an episode may hold either).
impl<O: StepObserver + ?Sized> StepObserver for &mut O {
    fn on_decision(&mut self, record: &DecisionRecord) {
        (**self).on_decision(record)
    }
    fn on_step(&mut self, record: &StepRecord) {
        (**self).on_step(record)
    }
}

/// An observer of steps made of a closure.
pub struct FnObserver<F: FnMut(&StepRecord)>(pub F);

impl<F: FnMut(&StepRecord)> StepObserver for FnObserver<F> {
    fn on_step(&mut self, record: &StepRecord) {
        (self.0)(record)
    }
}

/// An observer of decisions made of a closure.
pub struct FnDecisionObserver<F: FnMut(&DecisionRecord)>(pub F);

impl<F: FnMut(&DecisionRecord)> StepObserver for FnDecisionObserver<F> {
    fn on_decision(&mut self, record: &DecisionRecord) {
        (self.0)(record)
    }
}

/// Two observers in one.
impl<A: StepObserver, B: StepObserver> StepObserver for (A, B) {
    fn on_decision(&mut self, record: &DecisionRecord) {
        self.0.on_decision(record);
        self.1.on_decision(record);
    }
    fn on_step(&mut self, record: &StepRecord) {
        self.0.on_step(record);
        self.1.on_step(record);
    }
}
