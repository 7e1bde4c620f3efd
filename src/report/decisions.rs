//! `--decisions`: the planner's decision record as CSV, written atomically.

use super::atomic::AtomicFile;
use crate::planner::decisions::DecisionRow;
use std::path::Path;

/// Writes `rows` (header first) to `path` atomically.
pub fn write_decisions(path: &Path, rows: &[DecisionRow]) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_writer(AtomicFile::create(path)?);
    for r in rows {
        w.serialize(r)?;
    }
    if rows.is_empty() {
        w.write_record(["time_s"])?;
    }
    let file = w.into_inner().map_err(|e| e.into_error())?;
    file.commit()?;
    Ok(())
}
