//! Ego policies: each turns a [`WorldView`] into the bicycle model's inputs
//! for the next step. The planner will be one more implementation.

pub mod gap_acceptance;

use crate::vehicle::bicycle::BicycleInput;
use crate::world::{CarId, WorldView};

/// What a policy is doing, for viewers (sumo-gui); no policy needs to say.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PolicyStatus {
    /// The intention being driven (e.g. `probe`, `fallback`).
    pub intention: String,
    /// The target gap: (follower, leader).
    pub target: Option<(CarId, CarId)>,
}

/// Something that drives the ego.
pub trait EgoPolicy {
    /// Inputs for the next step, given what the ego sees now.
    fn act(&mut self, view: &WorldView) -> BicycleInput;

    /// What it is doing now, if it says.
    fn status(&self) -> Option<PolicyStatus> {
        None
    }

    /// Whether the last [`EgoPolicy::act`] replanned (its time is the replan time).
    fn replanned(&self) -> bool {
        false
    }

    /// The rule that bound the acceleration of the last [`EgoPolicy::act`]
    /// (`nominal`, `car_ahead`, … of `planner::limits::Limit`), if it says.
    fn binding_limit(&self) -> Option<&'static str> {
        None
    }

    /// Whether it is falling back for want of anything admissible (a standstill
    /// across the marking then counts as a stall). A policy that cannot say
    /// counts every such standstill.
    fn falling_back(&self) -> bool {
        true
    }
}

/// A policy borrowed is a policy (an episode may hold either).
impl<P: EgoPolicy + ?Sized> EgoPolicy for &mut P {
    fn act(&mut self, view: &WorldView) -> BicycleInput {
        (**self).act(view)
    }
    fn status(&self) -> Option<PolicyStatus> {
        (**self).status()
    }
    fn replanned(&self) -> bool {
        (**self).replanned()
    }
    fn binding_limit(&self) -> Option<&'static str> {
        (**self).binding_limit()
    }
    fn falling_back(&self) -> bool {
        (**self).falling_back()
    }
}

/// A policy made of a closure: scripted ego motions for tests and tools.
pub struct Scripted<F: FnMut(&WorldView) -> BicycleInput>(pub F);

impl<F: FnMut(&WorldView) -> BicycleInput> EgoPolicy for Scripted<F> {
    fn act(&mut self, view: &WorldView) -> BicycleInput {
        (self.0)(view)
    }
}
