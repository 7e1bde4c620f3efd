//! The only place that drives SUMO through Python: libsumo embedded through pyo3, the
//! conversions at SUMO's boundary (front bumper and navigation degrees), and
//! the per-episode route file. `Bound<PyAny>` never leaves this module.

mod api;
pub(crate) mod bridge;
pub mod frame;
pub mod gui;
pub mod ids;
mod launch;
pub mod netconvert;
mod python;
pub(crate) mod routes;
mod warmup;
pub mod warmup_cache;

pub(crate) use bridge::LibsumoSimulator;
pub use launch::{command_line, SumoOptions};
pub use python::{check_installation, sumo_program, PINNED_SUMO_VERSION};
