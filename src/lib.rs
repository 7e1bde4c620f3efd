//! densemerge: an autonomous car merging into dense traffic by game-tree
//! decision making (Isele), co-simulated with Eclipse SUMO through libsumo.
//!
//! Pure modules (`geom`, `vehicle`, `traffic`, `planner`, `policy`, `world`) know nothing
//! of SUMO; `sumo` is the only module that touches Python; `episode` runs the
//! step loop over the [`simulator::Simulator`] trait.

#![warn(missing_docs)]

pub mod batch;
pub mod episode;
pub mod geom;
pub mod netgen;
pub mod network;
pub mod planner;
pub mod policy;
pub mod report;
pub mod runner;
pub mod scenario;
pub mod seeds;
pub mod simulator;
pub mod sumo;
pub mod traffic;
pub mod vehicle;
pub mod world;

#[cfg(test)]
mod test_support;
