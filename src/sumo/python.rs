//! Embedded CPython: makes the pinned SUMO venv importable (traci, for
//! sumo-gui), points `SUMO_HOME` at it (SUMO keeps a stale value otherwise)
//! and checks libsumo's version. The `libsumo` Python module itself is never
//! imported: headless episodes use SUMO's C++ library, and a second copy of
//! SUMO in the same process would share its symbols.

use crate::simulator::SimError;
use pyo3::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The SUMO version densemerge is pinned to (`requirements-sumo.txt`).
pub const PINNED_SUMO_VERSION: &str = "1.28.0";

/// Environment variable naming the venv that holds the pinned SUMO.
pub const VENV_VAR: &str = "DENSEMERGE_VENV";

/// The venv: `$DENSEMERGE_VENV`; else, in the binary, `.venv` in the source
/// tree, and in the Python extension module the interpreter's own (`sys.prefix`).
fn venv_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os(VENV_VAR) {
        return PathBuf::from(dir);
    }
    if cfg!(feature = "python") && !cfg!(feature = "embed") {
        let prefix = Python::attach(|py| -> PyResult<String> { py.import("sys")?.getattr("prefix")?.extract() });
        if let Ok(prefix) = prefix {
            return PathBuf::from(prefix);
        }
    }
    Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv")
}

fn site_packages(venv: &Path) -> Option<PathBuf> {
    let lib = venv.join("lib");
    let mut found: Vec<PathBuf> = std::fs::read_dir(&lib)
        .ok()?
        .filter_map(|e| e.ok())
        .map(|e| e.path().join("site-packages"))
        .filter(|p| p.is_dir())
        .collect();
    found.sort();
    found.pop()
}

fn missing(venv: &Path, what: &str) -> SimError {
    SimError::setup(format!(
        "libsumo {what}: expected the pinned SUMO (libsumo {PINNED_SUMO_VERSION}) in the venv {} \
         (run scripts/ensure-sumo.sh, or set {VENV_VAR} to a venv with requirements-sumo.txt installed)",
        venv.display()
    ))
}

fn prepare(py: Python<'_>) -> Result<String, SimError> {
    let venv = venv_dir();
    let site_dir = site_packages(&venv).ok_or_else(|| missing(&venv, "not found"))?;
    let py_err = |e: PyErr| missing(&venv, &format!("not importable ({e})"));
    py.import("site")
        .and_then(|site| {
            site.getattr("addsitedir")?
                .call1((site_dir.to_string_lossy().as_ref(),))
        })
        .map_err(py_err)?;
    let sumo_home = site_dir.join("sumo");
    py.import("os")
        .and_then(|os| {
            os.getattr("environ")?
                .set_item("SUMO_HOME", sumo_home.to_string_lossy().as_ref())
        })
        .map_err(py_err)?;
    let version: String = py
        .import("importlib.metadata")
        .and_then(|m| m.getattr("version")?.call1(("libsumo",))?.extract())
        .map_err(py_err)?;
    if version != PINNED_SUMO_VERSION {
        return Err(SimError::setup(format!(
            "libsumo {version} found in {}, expected {PINNED_SUMO_VERSION} (run scripts/ensure-sumo.sh)",
            site_dir.display()
        )));
    }
    Ok(version)
}

/// Checks the pinned SUMO (once per process) and returns its version, or why not.
pub fn check_installation() -> Result<String, SimError> {
    static READY: OnceLock<Result<String, SimError>> = OnceLock::new();
    READY.get_or_init(|| Python::attach(prepare)).clone()
}

/// A SUMO program of the pinned installation (e.g. `netconvert`, `sumo-gui`).
pub fn sumo_program(name: &str) -> Result<PathBuf, SimError> {
    let venv = venv_dir();
    let bin = venv.join("bin").join(name);
    if bin.is_file() {
        Ok(bin)
    } else {
        Err(missing(&venv, &format!("has no {name}")))
    }
}
