//! The only place that drives SUMO: libsumo's C++ library in this process
//! (headless) or traci through Python (sumo-gui), the conversions at SUMO's
//! boundary (front bumper and navigation degrees), and the per-episode route
//! file. Neither `Bound<PyAny>` nor a C pointer leaves this module.

mod api;
pub(crate) mod bridge;
#[cfg(libsumo_cpp)]
mod cpp_api;
pub mod frame;
pub mod gui;
pub mod ids;
mod launch;
pub mod netconvert;
mod py_api;
mod python;
pub(crate) mod routes;
mod warmup;
pub mod warmup_cache;

pub(crate) use bridge::LibsumoSimulator;
pub use launch::{command_line, SumoOptions};
pub use python::{check_installation, sumo_program, PINNED_SUMO_VERSION};
