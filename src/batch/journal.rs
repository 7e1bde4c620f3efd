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
}
