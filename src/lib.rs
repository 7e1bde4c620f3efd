//! densemerge: an autonomous car merging into dense traffic by game-tree
//! decision making (Isele), co-simulated with Eclipse SUMO through libsumo.
//!
//! The facade below is what a program needs: load a [`Scenario`], run an
//! episode with [`run_scenario`], turn it into an [`EpisodeRow`]. The modules
//! are the layers, lowest first; each imports only from those above it in this
//! list. The pure ones (`geom`, `vehicle`, `traffic`, `policy`, `planner`,
//! `world`) know nothing of SUMO; `sumo` is the only module that drives SUMO
//! through Python; `py` (cargo feature `python`) is the extension module that
//! hands the library to Python, converting values only; `episode` runs the tick
//! over the [`simulator::Simulator`] trait.

#![warn(missing_docs)]

pub mod checks;
pub mod files;
pub mod geom;
pub mod seeds;
pub mod stats;
pub mod world;

pub mod vehicle;

pub mod traffic;

pub mod palette;

pub mod policy;

pub mod planner;

pub mod network;

pub mod netgen;

pub mod scenario;

pub mod simulator;

pub mod bad_input;
pub mod outputs;

pub mod episode;

pub mod sumo;

pub mod runner;

pub mod report;

pub mod batch;

#[cfg(feature = "python")]
mod py;

#[cfg(test)]
mod test_support;

pub use episode::Outcome;
pub use report::row::EpisodeRow;
pub use runner::{run_scenario, EpisodeReport, RunOptions};
pub use scenario::{load as load_scenario, PolicyKind, PolicyVariant, Scenario, ScenarioError};
pub use simulator::SimError;
