//! The journal: every finished row is appended (and flushed) the moment it
//! arrives, so a batch killed mid-way keeps all of them. On resume it is read
//! back; a torn last line (a kill during the write) is dropped and that job
//! runs again.

use crate::report::row::EpisodeRow;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// An open journal.
pub struct Journal {
    path: PathBuf,
    writer: csv::Writer<File>,
}

/// The journal of batch output `out`.
pub fn journal_path(out: &Path) -> PathBuf {
    let mut name = out.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(".journal");
    out.with_file_name(name)
}

/// Rows of a CSV file in the row format; stops at the first record that does not parse.
pub fn read_rows(path: &Path) -> anyhow::Result<Vec<EpisodeRow>> {
    let text = std::fs::read_to_string(path)?;
    // A line without its newline was cut short by a kill: drop it.
    let complete = match text.rfind('\n') {
        Some(i) => &text[..=i],
        None => "",
    };
    let mut rows = Vec::new();
    for r in csv::Reader::from_reader(complete.as_bytes()).deserialize::<EpisodeRow>() {
        match r {
            Ok(row) => rows.push(row),
            Err(_) => break,
        }
    }
    Ok(rows)
}

impl Journal {
    /// Starts a new journal at `path` (header only).
    pub fn create(path: &Path) -> anyhow::Result<Self> {
        Self::rewrite(path, &[])
    }

    /// Rewrites `path` with exactly `rows` (atomically), then opens it for appending.
    pub fn rewrite(path: &Path, rows: &[EpisodeRow]) -> anyhow::Result<Self> {
        let mut atomic = crate::report::atomic::AtomicFile::create(path)?;
        atomic.write_all(&crate::report::row::to_csv(rows)?)?;
        if rows.is_empty() {
            atomic.write_all(&crate::report::row::header_line()?)?;
        }
        atomic.commit()?;
        let file = OpenOptions::new().append(true).open(path)?;
        Ok(Self {
            path: path.to_path_buf(),
            writer: csv::WriterBuilder::new().has_headers(false).from_writer(file),
        })
    }

    /// Appends one row and flushes it to the operating system.
    pub fn append(&mut self, row: &EpisodeRow) -> anyhow::Result<()> {
        self.writer.serialize(row)?;
        self.writer.flush()?;
        Ok(())
    }

    /// Removes the journal (after the final CSV is in place).
    pub fn remove(self) -> std::io::Result<()> {
        drop(self.writer);
        std::fs::remove_file(&self.path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::episode::Outcome;

    fn row(seed: u64) -> EpisodeRow {
        EpisodeRow {
            scenario: "s".into(),
            seed,
            outcome: Outcome::Merged,
            merge_time_s: Some(seed as f64),
            ..EpisodeRow::default()
        }
    }

    #[test]
    fn appended_rows_read_back_and_a_torn_last_line_is_dropped() {
        assert_eq!(journal_path(Path::new("out/x.csv")), PathBuf::from("out/x.csv.journal"));
        let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
        let path = dir.path().join("j.csv.journal");
        let mut j = Journal::rewrite(&path, &[row(1)]).unwrap_or_else(|e| panic!("{e}"));
        j.append(&row(2)).unwrap_or_else(|e| panic!("{e}"));
        j.append(&row(3)).unwrap_or_else(|e| panic!("{e}"));
        let seeds = |rows: Vec<EpisodeRow>| rows.iter().map(|r| (r.seed, r.merge_time_s)).collect::<Vec<_>>();
        let read = read_rows(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(seeds(read), [(1, Some(1.0)), (2, Some(2.0)), (3, Some(3.0))]);
        // A kill mid-write leaves a line without its newline: that row runs again.
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{e}"));
        std::fs::write(&path, &text[..text.len() - 5]).unwrap_or_else(|e| panic!("{e}"));
        let torn = read_rows(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(seeds(torn), [(1, Some(1.0)), (2, Some(2.0))]);
        j.remove().unwrap_or_else(|e| panic!("{e}"));
        assert!(!path.exists());
    }

    #[test]
    fn a_full_row_round_trips_through_the_journal_unchanged() {
        let full = EpisodeRow {
            scenario: "env1".into(),
            case: "regime=paper speed=1.0 gap=1.5".into(),
            seed_set: "3".into(),
            seed: 40_002,
            policy: crate::scenario::PolicyKind::GapAcceptance,
            depth: 3,
            interaction: crate::planner::params::InteractionMode::Joint,
            traffic_model: crate::scenario::TrafficModelKind::CIdm,
            gap_mean_m: Some(1.5),
            gap_noise_m: Some(0.25),
            traffic_speed_mps: 2.0,
            reaction_range_m: "-1.5:0.4".into(),
            yield_range_m: "-2.2:1.1".into(),
            block_idm: "0.5:0.1:2.5".into(),
            outcome: Outcome::Error,
            merge_time_s: Some(125.7),
            min_distance_m: Some(0.139),
            collisions_own: 1,
            collisions_sumo: 2,
            sim_steps: 1257,
            straddle_stall_s: Some(0.9),
            straddle_stand_s: Some(12.8),
            approach_max_dev_m: Some(0.321),
            min_ttc_s: Some(1.234),
            min_headway_s: Some(0.044),
            merged_headway_s: Some(0.512),
            rear_max_decel_mps2: Some(4.778),
            traffic_max_decel_mps2: Some(9.0),
            imposed_max_decel_mps2: Some(3.125),
            traffic_delay_s: Some(2.885),
            cars_yielded: 4,
            ego_max_jerk_mps3: Some(6.523),
            ego_max_lat_accel_mps2: Some(1.388),
            sumo_version: "1.28.0".into(),
            densemerge_version: "0.1.0".into(),
            config: "bd38ad4d28b3b675".into(),
            error: "env1.toml: SUMO said \"no\", twice\nand more".into(),
            wall_episode_s: Some(0.383),
            wall_sumo_step_us: Some(107.2),
            wall_observe_us: Some(26.5),
            wall_control_us: Some(28.1),
            wall_replan_p50_us: Some(158.7),
            wall_replan_p99_us: Some(204.4),
        };
        let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
        let (a, b) = (dir.path().join("a.journal"), dir.path().join("b.journal"));
        Journal::rewrite(&a, std::slice::from_ref(&full)).unwrap_or_else(|e| panic!("{e}"));
        let read = read_rows(&a).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(read.len(), 1);
        assert_eq!(read[0], full, "every field read back as written");
        Journal::rewrite(&b, &read).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            std::fs::read(&a).unwrap_or_else(|e| panic!("{e}")),
            std::fs::read(&b).unwrap_or_else(|e| panic!("{e}")),
            "and written again byte for byte"
        );
    }
}
