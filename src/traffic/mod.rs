//! Target-lane traffic, pure and seeded: the initial queue (positions, gaps
//! and each car's IDM headway) and the paper's stochastic threshold model that
//! overrides the rear car.

pub mod cidm;
pub mod feed;
pub mod guard;
pub mod leader;
pub mod queue;
pub mod rear_car;
pub mod threshold;

use crate::vehicle::idm::IdmParams;
use serde::{Deserialize, Serialize};

/// What the simulator says a car is: its vehicle type and car-following model
/// (for cars of the user's demand, learnt when they are first seen).
#[derive(Debug, Clone, PartialEq)]
pub struct CarKind {
    /// Its car-following model as IDM parameters.
    pub idm: IdmParams,
    /// Its SUMO vehicle type id (`None`: not known).
    pub vtype: Option<String>,
}

/// Which model drives the rear car.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    Deserialize,
    Serialize,
    strum::Display,
    strum::EnumString,
    strum::IntoStaticStr,
    strum::VariantNames,
    strum::VariantArray,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum TrafficModelKind {
    /// The stochastic threshold model overrides the rear car (paper section IV).
    #[default]
    Threshold,
    /// Every car stays under SUMO's IDM; nobody reacts to a straddling ego.
    Idm,
    /// The cooperative IDM of Bouton et al. (`[cidm]`, `traffic::cidm`).
    #[serde(rename = "c-idm")]
    #[strum(serialize = "c-idm")]
    CIdm,
}
