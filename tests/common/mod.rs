//! Helpers shared by the integration tests: paths and scenario loading.
#![allow(dead_code)]

use densemerge::scenario::{self, RawScenario, Scenario};
use std::path::{Path, PathBuf};

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A bundled scenario by file name, e.g. `gap-2.4.toml`.
pub fn bundled(name: &str) -> Scenario {
    scenario::load(&root().join("scenarios").join(name)).expect("bundled scenario loads")
}

/// A bundled scenario with a shorter timeout, s.
pub fn bundled_with_timeout(name: &str, timeout_s: f64) -> Scenario {
    with(&bundled(name), |raw| raw.timeout_s = timeout_s)
}

/// `sc` with `edit` applied to its file's contents, validated again.
pub fn with(sc: &Scenario, edit: impl FnOnce(&mut RawScenario)) -> Scenario {
    sc.with_raw(edit).unwrap_or_else(|e| panic!("{e}"))
}

/// Writes `text` as `name` into `dir` and returns the path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write test file");
    p
}

/// The rows of a CSV text as (column, value) pairs, header by header, leaving
/// out the columns `skip` names and every `wall_*` column (wall-clock times,
/// the only columns that differ between two runs of one episode).
pub fn rows_by_name(csv_text: &str, skip: &[&str]) -> Vec<Vec<(String, String)>> {
    let mut reader = csv::Reader::from_reader(csv_text.as_bytes());
    let header = reader.headers().expect("a header").clone();
    reader
        .records()
        .map(|r| {
            let r = r.expect("a row");
            header
                .iter()
                .zip(r.iter())
                .filter(|(h, _)| !h.starts_with("wall_") && !skip.contains(h))
                .map(|(h, v)| (h.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

/// Every file under `dir` (recursively) whose name ends with `.{ext}`, sorted.
pub fn files_with_extension(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display())) {
            let path = entry.expect("a folder entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == ext) {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}
