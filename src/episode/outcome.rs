//! How an episode ended, named once for rows, summaries, batches and plots.

use serde::{Deserialize, Serialize};

/// How an episode ended. The episode loop produces the first four; `Error`
/// is a batch row whose episode could not run (its text says why).
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    PartialOrd,
    Ord,
    Hash,
    Default,
    Serialize,
    Deserialize,
    strum::Display,
    strum::EnumString,
    strum::IntoStaticStr,
    strum::VariantArray,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum Outcome {
    /// The ego's whole body is in the target lane.
    Merged,
    /// The ego's box overlapped a car (or the end of its lane).
    Collision,
    /// A corner of the ego's body left the lanes it may use (its route's,
    /// the ego lane, the target lane) by more than `OFF_ROAD_TOLERANCE_M`.
    #[serde(rename = "off_road")]
    #[strum(serialize = "off_road")]
    OffRoad,
    /// Not merged before the timeout.
    Timeout,
    /// The episode failed to run (SUMO error, panic, a worker that died).
    #[default]
    Error,
}

#[cfg(test)]
mod tests {
    use super::*;
    use strum::VariantArray;

    #[test]
    fn names_round_trip_through_text_and_serde() {
        for &o in Outcome::VARIANTS {
            assert_eq!(o.to_string().parse::<Outcome>().ok(), Some(o));
            let json = serde_json::to_string(&o).unwrap_or_default();
            assert_eq!(json, format!("\"{o}\""));
        }
        assert_eq!(Outcome::Merged.to_string(), "merged");
        assert!("merge".parse::<Outcome>().is_err());
    }
}
