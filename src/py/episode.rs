//! `densemerge.run` (one episode, its CSV row as a dict) and `_Episode`: an
//! episode in SUMO whose ego is driven from Python one step at a time (the
//! Gymnasium environment's engine). `_Episode` holds densemerge's own
//! [`Episode`] and steps its `tick` with Python's command as the policy's.

use super::scenario::PyScenario;
use super::values::{PyCar, PyEgo};
use super::{from_json, panic_err, to_py_err, SimulationError};
use crate::bad_input::sim_error_in;
use crate::episode::{EgoDriver, Episode, EpisodeSetup};
use crate::planner::intentions::{command, nearest_gap, Controller, EgoModel};
use crate::planner::open_road::with_open_road;
use crate::policy::EgoPolicy;
use crate::report::episode_outputs::{run_episode_with_files, EpisodeFiles};
use crate::report::row::{header_line, EpisodeRow};
use crate::runner::{
    make_planned_filters, make_planned_traffic, start_planned, EpisodePlan, EpisodeReport, RunOptions,
};
use crate::scenario::Scenario;
use crate::vehicle::bicycle::BicycleInput;
use crate::world::{CarState, EgoState, WorldView};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::cell::Cell;
use std::path::PathBuf;
use std::rc::Rc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Stepped episodes (`_Episode`) that still hold this process's SUMO.
static OPEN_EPISODES: AtomicUsize = AtomicUsize::new(0);

/// Counts an open stepped episode for as long as it lives.
struct OpenEpisode;

impl OpenEpisode {
    fn new() -> Self {
        OPEN_EPISODES.fetch_add(1, Ordering::SeqCst);
        Self
    }
}

impl Drop for OpenEpisode {
    fn drop(&mut self) {
        OPEN_EPISODES.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Refuses to start SUMO while a stepped episode holds it: it waits for
/// Python, which would wait for it (libsumo runs one simulation per process).
pub(crate) fn sumo_is_free(what: &str) -> PyResult<()> {
    if OPEN_EPISODES.load(Ordering::SeqCst) > 0 {
        return Err(SimulationError::new_err(format!(
            "{what}: an episode stepped from Python (a MergeEnv or _Episode) still holds this process's SUMO; \
             close it first (env.close()): libsumo runs one simulation per process"
        )));
    }
    Ok(())
}

/// `row` as a dict of its CSV columns, in the CSV's order (blank cells `None`).
pub(crate) fn row_dict(py: Python<'_>, row: &EpisodeRow) -> PyResult<Py<PyAny>> {
    let err = |e: String| PyRuntimeError::new_err(e);
    let header = header_line().map_err(|e| err(e.to_string()))?;
    let names: Vec<String> = csv::Reader::from_reader(header.as_slice())
        .headers()
        .map_err(|e| err(e.to_string()))?
        .iter()
        .map(str::to_string)
        .collect();
    let json = serde_json::to_string(row).map_err(|e| err(e.to_string()))?;
    let values = from_json(py, &json)?;
    let values = values.bind(py).cast::<PyDict>()?;
    let dict = PyDict::new(py);
    for name in names {
        let value = values.get_item(&name)?;
        // Measured columns (named with their unit) are numbers, written as
        // rounded decimal text in the CSV: give them as floats (blank: None).
        let text = value.as_ref().and_then(|v| v.extract::<String>().ok());
        match text {
            Some(t) if has_unit(&name) && t.is_empty() => dict.set_item(&name, py.None())?,
            Some(t) if has_unit(&name) => match t.parse::<f64>() {
                Ok(x) => dict.set_item(&name, x)?,
                Err(_) => dict.set_item(&name, t)?,
            },
            _ => dict.set_item(&name, value)?,
        }
    }
    Ok(dict.into_any().unbind())
}

/// Whether a column's name ends with a unit (`_s`, `_m`, `_mps`, …).
fn has_unit(name: &str) -> bool {
    ["_s", "_m", "_mps", "_mps2", "_mps3", "_us", "_rad", "_radps"]
        .iter()
        .any(|u| name.ends_with(u))
}

/// Runs one episode of `scenario` in SUMO (seed: the scenario's unless given)
/// and returns its CSV row as a dict. `trace`, `decisions`, `fcd` and `out`
/// name files to write, as `densemerge run --trace/--decisions/--fcd/--out`
/// do (all appear together, or none).
#[pyfunction]
#[pyo3(signature = (scenario, seed = None, trace = None, decisions = None, fcd = None, out = None))]
pub fn run(
    py: Python<'_>,
    scenario: &PyScenario,
    seed: Option<u64>,
    trace: Option<PathBuf>,
    decisions: Option<PathBuf>,
    fcd: Option<PathBuf>,
    out: Option<PathBuf>,
) -> PyResult<Py<PyAny>> {
    sumo_is_free("run")?;
    let sc = &scenario.inner;
    let seed = seed.unwrap_or(sc.seed());
    let files = EpisodeFiles {
        out,
        fcd,
        trace,
        decisions,
        ..EpisodeFiles::default()
    };
    let ran = py.detach(|| {
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            run_episode_with_files(sc, seed, &files, None, None)
        }))
    });
    let (row, _) = ran.map_err(|_| panic_err("run"))?.map_err(to_py_err)?;
    row_dict(py, &row)
}

/// The policy of a stepped episode: the command Python gave for this step.
struct PythonCommand(Rc<Cell<BicycleInput>>);

impl EgoPolicy for PythonCommand {
    fn act(&mut self, _view: &WorldView) -> BicycleInput {
        self.0.get()
    }
}

/// An episode in SUMO stepped from Python (used by `densemerge.gym.MergeEnv`).
/// Only one SUMO runs per process: a second episode is refused until the
/// first has ended or been closed.
#[pyclass(name = "_Episode", module = "densemerge", unsendable)]
pub struct PyEpisode {
    scenario: Scenario,
    setup: Rc<EpisodeSetup>,
    /// The episode while it runs (with the open-episode count it holds).
    running: Option<(Episode<'static>, OpenEpisode)>,
    /// Python's command for the next tick.
    command: Rc<Cell<BicycleInput>>,
    seed: u64,
    sumo_version: String,
    started: Instant,
    time_s: f64,
    ego: EgoState,
    cars: Vec<CarState>,
    ended: Option<EpisodeRow>,
}

impl PyEpisode {
    /// Ticks (with a tick's panic as a Python error) until the policy is to
    /// act or the episode has ended; keeps the view it will act on, or the row.
    fn advance(&mut self, first_tick: bool) -> PyResult<()> {
        let Some((episode, _)) = self.running.as_mut() else {
            return Err(PyRuntimeError::new_err("the episode is closed"));
        };
        let mut tick = first_tick;
        let ended = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            while tick || !episode.policy_acts_next() {
                tick = false;
                if let Some(result) = episode.tick()? {
                    return Ok(Some(result));
                }
            }
            Ok(None)
        }))
        .map_err(|_| panic_err("the episode"))?;
        let ended = ended.map_err(|e| self.sim_error(e))?;
        let (episode, _) = self.running.as_ref().expect("running");
        let view = episode.upcoming_view();
        (self.time_s, self.ego, self.cars) = (view.time_s, view.ego, view.cars.to_vec());
        if let Some(result) = ended {
            let (episode, open) = self.running.take().expect("running");
            episode.end().map_err(|e| self.sim_error(e))?;
            drop(open);
            let report = EpisodeReport {
                result,
                sumo_version: std::mem::take(&mut self.sumo_version),
                seed: self.seed,
                wall_s: self.started.elapsed().as_secs_f64(),
            };
            self.ended = Some(EpisodeRow::new(&self.scenario, &report));
        }
        Ok(())
    }

    fn sim_error(&self, e: crate::simulator::SimError) -> PyErr {
        SimulationError::new_err(format!("{:#}", sim_error_in(self.scenario.file(), e)))
    }
}

#[pymethods]
impl PyEpisode {
    /// Starts an episode of `scenario` under `seed` and runs it up to the
    /// first step its policy drives (the end of an approach).
    #[new]
    fn new(scenario: &PyScenario, seed: u64) -> PyResult<Self> {
        sumo_is_free("_Episode")?;
        let sc = scenario.inner.clone();
        let open = OpenEpisode::new();
        let started = Instant::now();
        let err = |e| SimulationError::new_err(format!("{:#}", sim_error_in(sc.file(), e)));
        let plan = EpisodePlan::new(&sc, seed);
        let traffic = make_planned_traffic(&sc, &plan);
        let filters = make_planned_filters(&sc, &plan);
        let (sim, setup) = start_planned(&sc, plan, &RunOptions::default()).map_err(err)?;
        let sumo_version = sim.sumo_version().to_string();
        let setup = Rc::new(setup);
        let command = Rc::new(Cell::new(BicycleInput::default()));
        let policy = Box::new(PythonCommand(Rc::clone(&command)));
        let episode = Episode::start(
            Box::new(sim),
            EgoDriver::Owned(policy),
            traffic,
            filters,
            Rc::clone(&setup),
            Box::new(()),
        )
        .map_err(err)?;
        let mut episode = Self {
            ego: EpisodeSetup::ego_state(&setup.ego_start),
            scenario: sc,
            setup,
            running: Some((episode, open)),
            command,
            seed,
            sumo_version,
            started,
            time_s: 0.0,
            cars: Vec::new(),
            ended: None,
        };
        episode.advance(false)?;
        Ok(episode)
    }

    /// Episode time of the current view, s.
    #[getter]
    fn time_s(&self) -> f64 {
        self.time_s
    }

    /// The ego now (road frame).
    #[getter]
    fn ego(&self) -> PyEgo {
        self.ego.into()
    }

    /// The target-lane cars the ego sees now, sorted by `s`.
    #[getter]
    fn cars(&self) -> Vec<PyCar> {
        self.cars.iter().copied().map(PyCar::from).collect()
    }

    /// The episode's row (a dict of its CSV columns) once it has ended, else `None`.
    fn row(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        self.ended.as_ref().map(|r| row_dict(py, r)).transpose()
    }

    /// Drives the ego one step with acceleration `accel_mps2` (m/s²) and
    /// front-wheel angle `steer_rad` (rad), both clamped by the bicycle model.
    /// Returns whether the episode has ended.
    fn step(&mut self, accel_mps2: f64, steer_rad: f64) -> PyResult<bool> {
        if self.ended.is_some() {
            return Ok(true);
        }
        if !(accel_mps2.is_finite() && steer_rad.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "step: expected finite numbers, got accel_mps2={accel_mps2}, steer_rad={steer_rad}"
            )));
        }
        self.command.set(BicycleInput { accel_mps2, steer_rad });
        self.advance(true)?;
        Ok(self.ended.is_some())
    }

    /// The command of the planner's intention `index` (the scenario's
    /// `intentions`; `len(intentions)` is the fallback) towards the gap nearest
    /// the ego, on the current view: `(accel_mps2, steer_rad)`.
    fn intention_command(&self, index: usize) -> PyResult<(f64, f64)> {
        let params = self.scenario.planner();
        let n = params.intentions.len();
        let controller = match index {
            i if i < n => Controller::Intention(i),
            i if i == n => Controller::Fallback,
            i => {
                return Err(PyValueError::new_err(format!(
                    "intention: expected 0 to {n} (the last is the fallback), got {i}"
                )))
            }
        };
        // The cars are the episode's own view: already the sensed ones, sorted.
        let view = WorldView {
            time_s: self.time_s,
            ego: self.ego,
            ego_length_m: self.setup.ego_length_m,
            ego_width_m: self.setup.ego_width_m,
            cars: &self.cars,
            road: self.setup.road,
        };
        let cars = with_open_road(params, &view);
        let model = EgoModel {
            bike: self.setup.bike,
            length_m: self.setup.ego_length_m,
            width_m: self.setup.ego_width_m,
            road: self.setup.road,
        };
        let state = EpisodeSetup::bicycle_state(&self.ego);
        let input = command(params, &model, controller, &state, nearest_gap(self.ego.s_m, &cars));
        Ok((input.accel_mps2, input.steer_rad))
    }

    /// Ends the episode where it is and closes SUMO (no row: it did not end).
    fn close(&mut self) -> PyResult<()> {
        if let Some((episode, open)) = self.running.take() {
            episode.end().map_err(|e| self.sim_error(e))?;
            drop(open);
        }
        Ok(())
    }
}
