//! The colours that explain a merge, shared by the plots and sumo-gui: the ego,
//! the rear car by its threshold-model mode, the planner's target gap, and
//! everyone else. RGB, 0–255.

use crate::traffic::threshold::Mode;

/// An RGB colour.
pub type Rgb = (u8, u8, u8);

/// The ego.
pub const EGO: Rgb = (220, 0, 0);
/// A car with no role in the merge.
pub const NEUTRAL: Rgb = (204, 204, 204);
/// A former rear car still driven from Rust while it settles (hand-back).
pub const HANDBACK: Rgb = (150, 60, 200);
/// The leader of the planner's target gap.
pub const TARGET_LEADER: Rgb = (0, 170, 220);
/// The follower of the planner's target gap when it is not the rear car.
pub const TARGET_FOLLOWER: Rgb = (240, 200, 0);

/// The rear car in `mode`.
pub fn mode(mode: Mode) -> Rgb {
    match mode {
        Mode::Ignore => (40, 90, 220),
        Mode::Block => (230, 120, 0),
        Mode::Yield => (0, 160, 60),
    }
}
