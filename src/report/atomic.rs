//! Files appear whole or not at all: written to a temporary file in the target's
//! folder, then renamed over the target. A stream is written as it goes: a
//! character device (`/dev/null`, a terminal) and `-` (standard output) have
//! nothing to rename over.

use std::io::Write;
use std::path::{Path, PathBuf};

/// A file being written; [`AtomicFile::commit`] makes it appear at its target.
/// Dropped without commit, nothing is left behind.
pub struct AtomicFile {
    target: PathBuf,
    sink: Sink,
}

/// Where the bytes go until the commit.
enum Sink {
    /// A temporary file beside the target.
    Temp(tempfile::NamedTempFile),
    /// The target itself, a character device.
    Device(std::fs::File),
    /// Standard output (`-`).
    Stdout(std::io::Stdout),
}

pub use crate::files::{is_stream, STDOUT};

impl AtomicFile {
    /// Starts writing `target` (its folder must exist).
    pub fn create(target: &Path) -> std::io::Result<Self> {
        if target.as_os_str() == STDOUT {
            return Ok(Self {
                target: target.to_path_buf(),
                sink: Sink::Stdout(std::io::stdout()),
            });
        }
        if is_stream(target) {
            return Ok(Self {
                target: target.to_path_buf(),
                sink: Sink::Device(std::fs::OpenOptions::new().write(true).open(target)?),
            });
        }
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
            sink: Sink::Temp(temp),
        })
    }

    /// The path the file appears at.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The temporary file's path (for writers that want a path, such as SUMO;
    /// a stream's own path, `/dev/stdout` for `-`).
    pub fn temp_path(&self) -> &Path {
        match &self.sink {
            Sink::Temp(t) => t.path(),
            Sink::Device(_) => &self.target,
            Sink::Stdout(_) => Path::new("/dev/stdout"),
        }
    }

    /// Renames the temporary file over the target (a stream: flushes it).
    pub fn commit(mut self) -> std::io::Result<()> {
        match self.sink {
            Sink::Temp(temp) => {
                temp.as_file().sync_all()?;
                temp.persist(&self.target).map(|_| ()).map_err(|e| e.error)
            }
            _ => self.flush(),
        }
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
        match &mut self.sink {
            Sink::Temp(t) => t.write(buf),
            Sink::Device(f) => f.write(buf),
            Sink::Stdout(o) => o.write(buf),
        }
    }
    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.sink {
            Sink::Temp(t) => t.flush(),
            Sink::Device(f) => f.flush(),
            Sink::Stdout(o) => o.flush(),
        }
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

    #[cfg(unix)]
    #[test]
    fn a_character_device_is_written_in_place_and_never_renamed_over() {
        let null = Path::new("/dev/null");
        assert!(is_stream(null) && is_stream(Path::new("-")));
        let mut f = AtomicFile::create(null).expect("create");
        assert_eq!(f.temp_path(), null);
        f.write_all(b"row\n").expect("write");
        f.commit().expect("commit");
        use std::os::unix::fs::FileTypeExt;
        assert!(
            std::fs::metadata(null).expect("meta").file_type().is_char_device(),
            "still the device"
        );
        assert!(!is_stream(&std::env::temp_dir()), "a folder is no stream");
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
