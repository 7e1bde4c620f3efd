//! Output paths, checked before any work starts: a file path must not be a
//! folder, its folder must exist and take new files; a folder path must not be
//! a file; no two outputs and no output and input are one file (however each
//! is spelt). Every failure is bad input (exit 2) naming the flag and the path.

use crate::bad_input::bad_input;
use std::path::{Path, PathBuf};

/// The folder `path` would be written in.
fn folder_of(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// `dir` exists, is a folder and takes new files (a file is made there and removed).
fn writable_folder(flag: &str, path: &Path, dir: &Path) -> anyhow::Result<()> {
    if !dir.is_dir() {
        return Err(bad_input(format!(
            "{}: {flag}: expected an existing folder {}, there is none",
            path.display(),
            dir.display()
        )));
    }
    tempfile::Builder::new()
        .prefix(".densemerge-probe.")
        .tempfile_in(dir)
        .map(drop)
        .map_err(|e| {
            bad_input(format!(
                "{}: {flag}: cannot write in the folder {} ({e})",
                path.display(),
                dir.display()
            ))
        })
}

/// `path` can be written as a file: it is not a folder or anything but a
/// regular file, and its folder exists and takes new files; or it is a
/// stream (`-` for standard output, a character device such as `/dev/null`).
pub fn check_file(flag: &str, path: &Path) -> anyhow::Result<()> {
    if crate::files::is_stream(path) {
        // `-` (standard output) or a character device such as /dev/null: written as it goes.
        return Ok(());
    }
    if let Ok(meta) = std::fs::symlink_metadata(path) {
        if meta.is_dir() {
            return Err(bad_input(format!(
                "{}: {flag}: it is a folder, expected a file path",
                path.display()
            )));
        }
        if !meta.is_file() {
            return Err(bad_input(format!(
                "{}: {flag}: it exists and is not a regular file",
                path.display()
            )));
        }
    }
    writable_folder(flag, path, folder_of(path))
}

/// `dir` can hold output files: an existing folder that takes new files, or a
/// path whose folder exists and takes new ones (`dir` is made at the end).
pub fn check_folder(flag: &str, dir: &Path) -> anyhow::Result<()> {
    match std::fs::metadata(dir) {
        Ok(meta) if meta.is_dir() => writable_folder(flag, dir, dir),
        Ok(_) => Err(bad_input(format!(
            "{}: {flag}: it is a file, expected a folder",
            dir.display()
        ))),
        Err(_) => writable_folder(flag, dir, folder_of(dir)),
    }
}

/// The file `path` names, one spelling per file: its canonical path where it
/// exists, else its folder's canonical path joined with its name (so `a.csv`,
/// `./a.csv` and a symbolic link to it are one file).
fn identity(path: &Path) -> PathBuf {
    if let Ok(p) = path.canonicalize() {
        return p;
    }
    match (folder_of(path).canonicalize(), path.file_name()) {
        (Ok(dir), Some(name)) => dir.join(name),
        _ => path.to_path_buf(),
    }
}

/// `path` names no other file of the same command (two flags writing one file).
pub fn check_distinct(paths: &[(&str, &Path)]) -> anyhow::Result<()> {
    for (i, (flag_a, a)) in paths.iter().enumerate() {
        for (flag_b, b) in &paths[i + 1..] {
            if identity(a) == identity(b) {
                return Err(bad_input(format!(
                    "{}: {flag_a} and {flag_b} name the same file",
                    a.display()
                )));
            }
        }
    }
    Ok(())
}

/// No output (`flag`, path) is one of the files the command reads (`what`,
/// path), e.g. `--out` naming the scenario it runs.
pub fn check_not_inputs(outputs: &[(&str, &Path)], inputs: &[(&str, &Path)]) -> anyhow::Result<()> {
    for (flag, out) in outputs {
        let out_id = identity(out);
        if let Some((what, _)) = inputs.iter().find(|(_, input)| identity(input) == out_id) {
            return Err(bad_input(format!(
                "{}: {flag}: it is {what} this command reads, expected another file",
                out.display()
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_files_and_missing_parents_are_told_apart() {
        let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
        let file = dir.path().join("a.csv");
        std::fs::write(&file, "x").unwrap_or_else(|e| panic!("{e}"));
        assert!(check_file("--out", &file).is_ok(), "an existing file may be replaced");
        assert!(check_file("--out", dir.path()).is_err());
        assert!(check_file("--out", &dir.path().join("no/such/a.csv")).is_err());
        assert!(check_folder("--out-dir", &file).is_err());
        assert!(check_folder("--out-dir", &dir.path().join("new")).is_ok());
        assert!(check_folder("--out-dir", &dir.path().join("no/such")).is_err());
        assert!(check_distinct(&[("--out", &file), ("--trace", &file)]).is_err());
        let spelt_otherwise = dir.path().join(".").join("a.csv");
        assert!(check_distinct(&[("--out", &file), ("--trace", &spelt_otherwise)]).is_err());
        let new = dir.path().join("new.csv");
        let new_otherwise = dir.path().join(".").join("new.csv");
        assert!(check_distinct(&[("--out", &new), ("--trace", &new_otherwise)]).is_err());
        assert!(check_distinct(&[("--out", &file), ("--trace", &new)]).is_ok());
        let e = check_not_inputs(&[("--out", &spelt_otherwise)], &[("the scenario", &file)]).expect_err("refused");
        assert!(
            e.to_string().contains("--out: it is the scenario this command reads"),
            "{e}"
        );
        assert!(check_not_inputs(&[("--out", &new)], &[("the scenario", &file)]).is_ok());
    }
}
