//! Outputs: the per-episode CSV row, traces, decision records, batch
//! summaries with confidence intervals, Markdown tables, a digest that fits a
//! terminal, plots (merge times per cell; small multiples along a sweep's axes;
//! an episode's time-space diagram; titles wrapped to the picture), a
//! self-contained HTML page, and writing files atomically.

pub mod atomic;
pub mod axes;
pub mod box_stats;
pub mod cell_labels;
pub mod decisions;
pub mod digest;
pub mod episode_outputs;
pub mod facet_plots;
pub mod facets;
pub mod groups;
pub mod html;
pub mod merge_plots;
pub mod plots;
pub mod row;
pub mod summary;
pub mod table;
pub mod title;
pub mod trace;
