//! Pure vehicle models: the intelligent driver model, the kinematic bicycle
//! model, and the closed-loop tracking controllers built on them.

pub mod bicycle;
pub mod idm;
pub mod path_follow;
pub mod tracking;
