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
