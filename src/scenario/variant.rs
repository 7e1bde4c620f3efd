//! Which policy drives the ego, and the planner's interaction mode with it: the
//! names used in scenario files, batch specs, CSV rows and reports, written once.

use crate::planner::params::InteractionMode;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;
use std::str::FromStr;

/// Which policy drives the ego. Variants are in the order of their names, so
/// that sorting by policy sorts as the names do.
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
    strum::VariantNames,
    strum::VariantArray,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
pub enum PolicyKind {
    /// The paper's game-tree planner.
    GameTree,
    /// Wait for a gap of ego length plus margins, then merge (the paper's baseline).
    #[default]
    GapAcceptance,
    /// SUMO drives the ego with its LC2013 lane-change model; Rust only observes.
    SumoLc2013,
    /// SUMO drives the ego with its SL2015 sublane model; Rust only observes.
    SumoSl2015,
}

impl PolicyKind {
    /// SUMO's lane-change model for a SUMO-driven ego, `None` for a Rust policy.
    pub fn sumo_lane_change_model(self) -> Option<&'static str> {
        match self {
            PolicyKind::SumoLc2013 => Some("LC2013"),
            PolicyKind::SumoSl2015 => Some("SL2015"),
            PolicyKind::GapAcceptance | PolicyKind::GameTree => None,
        }
    }

    /// True for the game-tree planner (the only policy with a depth and an interaction mode).
    pub fn is_planner(self) -> bool {
        self == PolicyKind::GameTree
    }
}

/// A policy with the planner's interaction mode where it has one: written
/// `game-tree`, `game-tree/all-gaps`, `game-tree/joint`, `gap-acceptance`, …
/// (`single` is the planner's default and is not written).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct PolicyVariant {
    /// The policy.
    pub policy: PolicyKind,
    /// The planner's interaction mode (always `Single` for other policies).
    pub interaction: InteractionMode,
}

impl PolicyVariant {
    /// `policy` with `interaction` (ignored unless `policy` is the planner).
    pub fn new(policy: PolicyKind, interaction: InteractionMode) -> Self {
        let interaction = if policy.is_planner() {
            interaction
        } else {
            InteractionMode::Single
        };
        Self { policy, interaction }
    }
}

impl fmt::Display for PolicyVariant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.interaction {
            InteractionMode::Single => write!(f, "{}", self.policy),
            mode => write!(f, "{}/{mode}", self.policy),
        }
    }
}

/// A policy variant that is not one.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("expected a policy from {policies:?}, optionally game-tree/MODE with MODE from {modes:?}, got {got:?}")]
pub struct UnknownVariant {
    policies: &'static [&'static str],
    modes: &'static [&'static str],
    got: String,
}

impl FromStr for PolicyVariant {
    type Err = UnknownVariant;
    fn from_str(s: &str) -> Result<Self, UnknownVariant> {
        use strum::VariantNames;
        let unknown = || UnknownVariant {
            policies: PolicyKind::VARIANTS,
            modes: InteractionMode::VARIANTS,
            got: s.to_string(),
        };
        let (policy, mode) = match s.split_once('/') {
            Some((p, m)) => (p, Some(m)),
            None => (s, None),
        };
        let policy: PolicyKind = policy.parse().map_err(|_| unknown())?;
        let interaction = match mode {
            None => InteractionMode::Single,
            Some(m) if policy.is_planner() => m.parse().map_err(|_| unknown())?,
            Some(_) => return Err(unknown()),
        };
        Ok(Self { policy, interaction })
    }
}

impl Serialize for PolicyVariant {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for PolicyVariant {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use strum::VariantArray;

    #[test]
    fn every_variant_round_trips_through_its_name() {
        for &policy in PolicyKind::VARIANTS {
            for &mode in InteractionMode::VARIANTS {
                let v = PolicyVariant::new(policy, mode);
                assert_eq!(v.to_string().parse::<PolicyVariant>(), Ok(v), "{v}");
            }
        }
        let joint = PolicyVariant::new(PolicyKind::GameTree, InteractionMode::Joint);
        assert_eq!(joint.to_string(), "game-tree/joint");
        assert_eq!(
            PolicyVariant::new(PolicyKind::GapAcceptance, InteractionMode::Joint).to_string(),
            "gap-acceptance"
        );
        assert_eq!(
            "game-tree/single".parse::<PolicyVariant>().map(|v| v.to_string()).ok(),
            Some("game-tree".into())
        );
    }

    #[test]
    fn names_that_are_not_variants_are_refused() {
        for bad in ["teleport", "game-tree/solo", "gap-acceptance/joint", "", "game-tree/"] {
            let e = bad.parse::<PolicyVariant>().expect_err(bad);
            assert!(e.to_string().contains("game-tree"), "{e}");
        }
    }
}
