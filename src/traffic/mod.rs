//! Target-lane traffic, pure and seeded: the initial queue (positions, gaps
//! and each car's IDM headway) and the paper's stochastic threshold model that
//! overrides the rear car.

pub mod feed;
pub mod guard;
pub mod leader;
pub mod queue;
pub mod rear_car;
pub mod threshold;

use serde::{Deserialize, Serialize};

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
}
