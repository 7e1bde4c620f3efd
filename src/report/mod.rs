//! Outputs: the per-episode CSV row, and writing files atomically.

pub mod atomic;
pub mod decisions;
pub mod row;
pub mod trace;
