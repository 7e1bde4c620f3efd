//! Outputs: the per-episode CSV row, traces, decision records, batch
//! summaries with confidence intervals, Markdown tables, plots (merge times
//! per cell; an episode's time-space diagram; titles wrapped to the picture),
//! and writing files atomically.

pub mod atomic;
pub mod box_stats;
pub mod cell_labels;
pub mod decisions;
pub mod episode_outputs;
pub mod groups;
pub mod merge_plots;
pub mod plots;
pub mod row;
pub mod summary;
pub mod table;
pub mod title;
pub mod trace;
