//! The pinned SUMO venv: checks libsumo's version (from its package
//! metadata, without starting Python), points `SUMO_HOME` at it (SUMO keeps a
//! stale value otherwise) and, for sumo-gui only, makes it importable in the
//! embedded CPython (traci). The `libsumo` Python module itself is never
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

/// The version in the `METADATA` of the venv's `libsumo-*.dist-info` (what
/// `importlib.metadata.version("libsumo")` reads), or why there is none.
fn installed_libsumo_version(venv: &Path, site_dir: &Path) -> Result<String, SimError> {
    let mut infos: Vec<PathBuf> = std::fs::read_dir(site_dir)
        .map_err(|e| missing(venv, &format!("not readable ({e})")))?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("libsumo-") && n.ends_with(".dist-info"))
        })
        .collect();
    infos.sort();
    let info = infos.first().ok_or_else(|| missing(venv, "not installed"))?;
    let metadata = std::fs::read_to_string(info.join("METADATA"))
        .map_err(|e| missing(venv, &format!("has an unreadable {} ({e})", info.display())))?;
    metadata
        .lines()
        .find_map(|l| l.strip_prefix("Version:"))
        .map(|v| v.trim().to_owned())
        .ok_or_else(|| missing(venv, &format!("has no version in {}", info.join("METADATA").display())))
}

fn prepare() -> Result<(String, PathBuf), SimError> {
    let venv = venv_dir();
    let site_dir = site_packages(&venv).ok_or_else(|| missing(&venv, "not found"))?;
    let version = installed_libsumo_version(&venv, &site_dir)?;
    if version != PINNED_SUMO_VERSION {
        return Err(SimError::setup(format!(
            "libsumo {version} found in {}, expected {PINNED_SUMO_VERSION} (run scripts/ensure-sumo.sh)",
            site_dir.display()
        )));
    }
    // SUMO reads its data (and sumo-gui its settings) from here; a stale
    // value from the environment would point at another installation.
    std::env::set_var("SUMO_HOME", site_dir.join("sumo"));
    point_proj_at_sumos_data(&site_dir.join("sumo"));
    Ok((version, site_dir))
}

/// The coordinate library inside SUMO (PROJ) looks for its database through
/// `PROJ_DATA` (`PROJ_LIB` in older releases); unset, every SUMO that loads a
/// geo-referenced network (an OSM import) prints "Cannot find proj.db". As the
/// `eclipse-sumo` package does for its own programs, both are pointed at the
/// database SUMO ships, unless the user has set either.
fn point_proj_at_sumos_data(sumo_home: &Path) {
    let proj = sumo_home.join("data").join("proj");
    let user_set = ["PROJ_DATA", "PROJ_LIB"]
        .iter()
        .any(|v| std::env::var_os(v).is_some_and(|s| !s.is_empty()));
    if !user_set && proj.join("proj.db").is_file() {
        std::env::set_var("PROJ_DATA", &proj);
        std::env::set_var("PROJ_LIB", &proj);
    }
}

fn prepared() -> Result<(String, PathBuf), SimError> {
    static READY: OnceLock<Result<(String, PathBuf), SimError>> = OnceLock::new();
    READY.get_or_init(prepare).clone()
}

/// Checks the pinned SUMO (once per process) and returns its version, or why
/// not. No Python is started: the headless episodes never need it.
pub fn check_installation() -> Result<String, SimError> {
    prepared().map(|(version, _)| version)
}

/// [`check_installation`], then makes the venv's packages (traci)
/// importable in the embedded Python, with `SUMO_HOME` in its `os.environ`.
pub fn prepare_python(py: Python<'_>) -> Result<(), SimError> {
    let (_, site_dir) = prepared()?;
    let venv = venv_dir();
    let py_err = |e: PyErr| missing(&venv, &format!("not importable ({e})"));
    py.import("site")
        .and_then(|site| {
            site.getattr("addsitedir")?
                .call1((site_dir.to_string_lossy().as_ref(),))
        })
        .map_err(py_err)?;
    py.import("os")
        .and_then(|os| {
            os.getattr("environ")?
                .set_item("SUMO_HOME", site_dir.join("sumo").to_string_lossy().as_ref())
        })
        .map_err(py_err)?;
    Ok(())
}

/// A SUMO program of the pinned installation (e.g. `netconvert`, `sumo-gui`).
/// Checks the installation first, so the program inherits `SUMO_HOME` and PROJ's data.
pub fn sumo_program(name: &str) -> Result<PathBuf, SimError> {
    prepared()?;
    let venv = venv_dir();
    let bin = venv.join("bin").join(name);
    if bin.is_file() {
        Ok(bin)
    } else {
        Err(missing(&venv, &format!("has no {name}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_libsumo_version_is_read_from_its_package_metadata() {
        let venv = tempfile::tempdir().expect("dir");
        let site = venv.path().join("lib/python3.11/site-packages");
        std::fs::create_dir_all(site.join("libsumo_helpers-2.0.dist-info")).expect("dirs");
        let err = installed_libsumo_version(venv.path(), &site).expect_err("no libsumo yet");
        assert!(err.to_string().contains("not installed"), "{err}");
        let info = site.join("libsumo-1.28.0.dist-info");
        std::fs::create_dir_all(&info).expect("dirs");
        std::fs::write(
            info.join("METADATA"),
            "Metadata-Version: 2.1\nName: libsumo\nVersion: 1.28.0\n",
        )
        .expect("write");
        assert_eq!(installed_libsumo_version(venv.path(), &site).expect("read"), "1.28.0");
        std::fs::write(info.join("METADATA"), "Name: libsumo\n").expect("write");
        let err = installed_libsumo_version(venv.path(), &site).expect_err("no version line");
        assert!(err.to_string().contains("no version"), "{err}");
    }
}
