//! The Python extension module `densemerge._densemerge` (cargo feature
//! `python`, built by maturin from `pyproject.toml`; the package around it is
//! `python/densemerge`). Every function calls the crate's own code: scenario
//! loading and validation, episodes in SUMO, batches, the planner, and an
//! episode stepped from Python (the Gymnasium environment). This module only
//! converts values; `sumo` stays the only one that drives SUMO.

mod batch;
mod episode;
mod planner;
mod scenario;
mod values;

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyRuntimeError};
use pyo3::prelude::*;

create_exception!(
    densemerge,
    ScenarioError,
    PyException,
    "Bad input: a scenario, spec, override or output path that is the user's to fix. The message is the command line's one-line error."
);
create_exception!(
    densemerge,
    SimulationError,
    PyException,
    "SUMO failed while running an episode (not the user's input)."
);

/// An error of the library as a Python exception: [`ScenarioError`] for bad
/// input, [`SimulationError`] otherwise; one line either way.
pub(crate) fn to_py_err(e: anyhow::Error) -> PyErr {
    let message = format!("{e:#}").replace('\n', " ");
    if crate::bad_input::is_bad_input(&e) {
        ScenarioError::new_err(message)
    } else {
        SimulationError::new_err(message)
    }
}

/// A panic inside the library as a Python exception.
pub(crate) fn panic_err(what: &str) -> PyErr {
    PyRuntimeError::new_err(format!("densemerge: {what} panicked (a bug: please report it)"))
}

/// Python's value of the JSON text `json` (`json.loads`).
pub(crate) fn from_json(py: Python<'_>, json: &str) -> PyResult<Py<PyAny>> {
    Ok(py.import("json")?.call_method1("loads", (json,))?.unbind())
}

/// Python's value of `value` through JSON.
pub(crate) fn to_py_value(py: Python<'_>, value: &impl serde::Serialize) -> PyResult<Py<PyAny>> {
    let text = serde_json::to_string(value).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    from_json(py, &text)
}

#[pymodule]
fn _densemerge(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("SUMO_VERSION", crate::sumo::PINNED_SUMO_VERSION)?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<scenario::PyRoad>()?;
    m.add_class::<values::PyEgo>()?;
    m.add_class::<values::PyCar>()?;
    m.add_class::<values::PyCommand>()?;
    m.add_class::<planner::PyPlanner>()?;
    m.add_class::<episode::PyEpisode>()?;
    m.add_class::<batch::PyBatchRun>()?;
    m.add_function(wrap_pyfunction!(episode::run, m)?)?;
    m.add_function(wrap_pyfunction!(batch::batch, m)?)?;
    m.add_function(wrap_pyfunction!(batch::run_job, m)?)?;
    m.add_function(wrap_pyfunction!(batch::serve_worker, m)?)?;
    Ok(())
}
