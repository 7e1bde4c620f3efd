//! Outputs: the per-episode CSV row, traces, decision records, batch
//! summaries with confidence intervals, Markdown tables, plots, and writing
//! files atomically.

pub mod atomic;
pub mod decisions;
pub mod groups;
pub mod plots;
pub mod row;
pub mod summary;
pub mod table;
pub mod trace;
