//! Reading the user's input files safely: only regular files (a FIFO or a
//! device would block or never end), of a bounded size, as UTF-8 text.

use std::io::{Error, ErrorKind};
use std::path::Path;

/// The largest input text file read (scenario, spec, SUMO configuration, network), bytes.
pub const MAX_TEXT_BYTES: u64 = 512 << 20;

/// The text of `file`, refusing anything but a regular file of at most `MAX_TEXT_BYTES`.
pub fn read_text(file: &Path) -> Result<String, Error> {
    let meta = std::fs::metadata(file)?;
    if meta.is_dir() {
        return Err(Error::new(ErrorKind::InvalidInput, "it is a folder, expected a file"));
    }
    if !meta.is_file() {
        return Err(Error::new(
            ErrorKind::InvalidInput,
            "not a regular file (a pipe or a device?)",
        ));
    }
    if meta.len() > MAX_TEXT_BYTES {
        return Err(Error::new(
            ErrorKind::InvalidInput,
            format!("{} bytes, expected at most {MAX_TEXT_BYTES}", meta.len()),
        ));
    }
    std::fs::read_to_string(file)
}

/// FNV-1a (64 bit) of `bytes`: a fixed, platform-independent fingerprint.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The output path that means standard output.
pub const STDOUT: &str = "-";

/// Whether `path` is a stream rather than a file: `-` or a character device.
pub fn is_stream(path: &Path) -> bool {
    #[cfg(unix)]
    use std::os::unix::fs::FileTypeExt;
    if path.as_os_str() == STDOUT {
        return true;
    }
    #[cfg(unix)]
    return std::fs::metadata(path).is_ok_and(|m| m.file_type().is_char_device());
    #[cfg(not(unix))]
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_are_refused_and_files_read() {
        let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
        assert!(read_text(dir.path()).is_err_and(|e| e.to_string().contains("folder")));
        let f = dir.path().join("a.txt");
        std::fs::write(&f, "x").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(read_text(&f).ok().as_deref(), Some("x"));
        assert_ne!(fnv1a64(b"a"), fnv1a64(b"b"));
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
    }
}
