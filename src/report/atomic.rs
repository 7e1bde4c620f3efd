//! Files appear whole or not at all: written to a temporary file in the target's
//! folder, then renamed over the target.

use std::io::Write;
use std::path::{Path, PathBuf};

/// A file being written; [`AtomicFile::commit`] makes it appear at its target.
/// Dropped without commit, nothing is left behind.
pub struct AtomicFile {
    target: PathBuf,
    temp: tempfile::NamedTempFile,
}

impl AtomicFile {
    /// Starts writing `target` (its folder must exist).
    pub fn create(target: &Path) -> std::io::Result<Self> {
        let dir = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        // The temporary name keeps the extension: some writers (PNG) choose the format by it.
        let suffix = match target.extension() {
            Some(ext) => format!(".tmp.{}", ext.to_string_lossy()),
            None => ".tmp".to_string(),
        };
        let prefix = format!(".{name}.");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(&suffix);
        // An output file follows the umask as any file the user makes does (a
        // temporary file would be private, 0600, and keep that once renamed).
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
        let temp = builder.tempfile_in(dir)?;
        Ok(Self {
            target: target.to_path_buf(),
            temp,
        })
    }

    /// The temporary file's path (for writers that want a path, such as SUMO).
    pub fn temp_path(&self) -> &Path {
        self.temp.path()
    }

    /// Renames the temporary file over the target.
    pub fn commit(self) -> std::io::Result<()> {
        self.temp.as_file().sync_all()?;
        self.temp.persist(&self.target).map(|_| ()).map_err(|e| e.error)
    }
}

/// Several files that appear together or not at all: each is written to its
/// own temporary file first, and [`OutputSet::commit`] renames them into
/// place only once every one of them was written. Dropped without commit,
/// nothing is left behind and no existing file is touched.
#[derive(Default)]
pub struct OutputSet {
    files: Vec<AtomicFile>,
}

impl OutputSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a written (not yet committed) file.
    pub fn add(&mut self, file: AtomicFile) {
        self.files.push(file);
    }

    /// Adds several.
    pub fn extend(&mut self, files: impl IntoIterator<Item = AtomicFile>) {
        self.files.extend(files);
    }

    /// Renames every file into place, in the order added.
    pub fn commit(self) -> std::io::Result<()> {
        for f in self.files {
            let target = f.target.clone();
            f.commit()
                .map_err(|e| std::io::Error::new(e.kind(), format!("cannot write {}: {e}", target.display())))?;
        }
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.temp.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.temp.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nothing_appears_without_commit() {
        let dir = tempfile::tempdir().expect("dir");
        let target = dir.path().join("out.csv");
        {
            let mut f = AtomicFile::create(&target).expect("create");
            f.write_all(b"half").expect("write");
        }
        assert!(!target.exists());
        assert_eq!(std::fs::read_dir(dir.path()).expect("list").count(), 0);
        let mut f = AtomicFile::create(&target).expect("create");
        f.write_all(b"whole").expect("write");
        f.commit().expect("commit");
        assert_eq!(std::fs::read_to_string(&target).expect("read"), "whole");
    }

    /// The process's umask as Linux reports it (`Umask:` in /proc/self/status).
    #[cfg(target_os = "linux")]
    fn umask() -> u32 {
        let status = std::fs::read_to_string("/proc/self/status").expect("status");
        let line = status.lines().find(|l| l.starts_with("Umask:")).expect("a Umask line");
        u32::from_str_radix(line["Umask:".len()..].trim(), 8).expect("octal")
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_committed_file_follows_the_umask_not_the_temporary_files_0600() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().expect("dir");
        let target = dir.path().join("report.md");
        let mut f = AtomicFile::create(&target).expect("create");
        f.write_all(b"x").expect("write");
        f.commit().expect("commit");
        let mode = std::fs::metadata(&target).expect("meta").permissions().mode() & 0o777;
        assert_eq!(mode, 0o666 & !umask(), "mode {mode:o}");
    }
}
