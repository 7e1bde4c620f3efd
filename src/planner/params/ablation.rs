//! `[planner.ablation]`: switches that turn a part of the planner off or
//! swap it for the paper's plainer rule, for ablation studies. The defaults
//! are the planner as shipped.

use super::InteractionMode;
use serde::{Deserialize, Serialize};

/// The ablation switches.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct AblationSwitches {
    /// Which traffic participants are interactive (`single`: the paper's).
    pub interaction: InteractionMode,
    /// Braking while the gap shrinks, or speeding up while it grows, counts as
    /// neither yielding nor closing: a car following its leader (false: the
    /// paper's rule, either signal alone counts; `docs/readings.md`).
    pub observe_following_as_neither: bool,
    /// What the car's own leader explains is no response to the ego: braking
    /// while its leader brakes, or a gap that grew while its leader sped up,
    /// is not yielding, and speeding up while its leader speeds up, or a gap
    /// that shrank while its leader braked, is not closing (a car following
    /// its leader through a stop-and-go wave; false: the paper's rule,
    /// `docs/readings.md`).
    pub observe_leader_explained: bool,
    /// Between replans, switch to the fallback when the current intention is
    /// predicted to make contact within the time-to-reaction (false: only
    /// replans decide).
    pub monitor: bool,
}

impl Default for AblationSwitches {
    fn default() -> Self {
        Self {
            interaction: InteractionMode::Single,
            observe_following_as_neither: false,
            observe_leader_explained: true,
            monitor: true,
        }
    }
}
