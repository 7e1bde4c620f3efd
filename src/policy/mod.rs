//! Ego policies: each turns a [`WorldView`] into the bicycle model's inputs
//! for the next step. The planner will be one more implementation.

pub mod gap_acceptance;

use crate::vehicle::bicycle::BicycleInput;
use crate::world::WorldView;

/// Something that drives the ego.
pub trait EgoPolicy {
    /// Inputs for the next step, given what the ego sees now.
    fn act(&mut self, view: &WorldView) -> BicycleInput;
}

/// A policy made of a closure: scripted ego motions for tests and tools.
pub struct Scripted<F: FnMut(&WorldView) -> BicycleInput>(pub F);

impl<F: FnMut(&WorldView) -> BicycleInput> EgoPolicy for Scripted<F> {
    fn act(&mut self, view: &WorldView) -> BicycleInput {
        (self.0)(view)
    }
}
