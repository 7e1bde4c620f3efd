//! `densemerge.run` (one episode, its CSV row as a dict) and `_Episode`: an
//! episode in SUMO whose ego is driven from Python one step at a time (the
//! Gymnasium environment's engine). The episode runs densemerge's own loop on
//! a thread of its own; at each step its policy hands the view to Python and
//! waits for the command.

use super::scenario::PyScenario;
use super::values::{PyCar, PyEgo};
use super::{from_json, panic_err, to_py_err, SimulationError};
use crate::bad_input::sim_error_in;
use crate::episode::{EgoDriver, EpisodeSetup};
use crate::planner::intentions::{command, nearest_gap, Controller, EgoModel};
use crate::planner::open_road::with_open_road;
use crate::policy::EgoPolicy;
use crate::report::episode_outputs::{run_episode_with_files, EpisodeFiles};
use crate::report::row::{header_line, EpisodeRow};
use crate::runner::{make_planned_filters, make_planned_traffic, run_planned, EpisodePlan, RunOptions};
use crate::scenario::Scenario;
use crate::vehicle::bicycle::BicycleInput;
use crate::world::{CarState, EgoState, WorldView};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::{channel, Receiver, Sender};

/// Stepped episodes (`_Episode`) whose thread still holds this process's SUMO.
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

/// What the episode's thread tells Python.
enum Event {
    /// The policy's view of the world now; it waits for the command.
    View {
        time_s: f64,
        ego: EgoState,
        cars: Vec<CarState>,
    },
    /// The episode ended: its row, or why it failed.
    Ended(Box<Result<EpisodeRow, String>>),
}

/// The policy of a stepped episode: hands each view to Python and waits for
/// the command. When Python has gone it brakes until the episode times out.
struct ChannelPolicy {
    to_python: Sender<Event>,
    from_python: Receiver<BicycleInput>,
    gone: bool,
}

impl EgoPolicy for ChannelPolicy {
    fn act(&mut self, view: &WorldView) -> BicycleInput {
        let brake = BicycleInput {
            accel_mps2: -1e9,
            steer_rad: 0.0,
        };
        if self.gone {
            return brake;
        }
        let event = Event::View {
            time_s: view.time_s,
            ego: view.ego,
            cars: view.cars.to_vec(),
        };
        match self
            .to_python
            .send(event)
            .ok()
            .and_then(|_| self.from_python.recv().ok())
        {
            Some(input) => input,
            None => {
                self.gone = true;
                brake
            }
        }
    }
}

/// An episode in SUMO stepped from Python (used by `densemerge.gym.MergeEnv`).
/// Only one SUMO runs per process: a second episode waits for the first to end
/// or be closed.
#[pyclass(name = "_Episode", module = "densemerge", unsendable)]
pub struct PyEpisode {
    scenario: Scenario,
    setup: EpisodeSetup,
    commands: Option<Sender<BicycleInput>>,
    events: Option<Receiver<Event>>,
    thread: Option<std::thread::JoinHandle<()>>,
    time_s: f64,
    ego: EgoState,
    cars: Vec<CarState>,
    ended: Option<EpisodeRow>,
}

fn episode_thread(
    open: OpenEpisode,
    sc: Scenario,
    seed: u64,
    to_python: Sender<Event>,
    from_python: Receiver<BicycleInput>,
) {
    let last_word = to_python.clone();
    let ran = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let plan = EpisodePlan::new(&sc, seed);
        let mut traffic = make_planned_traffic(&sc, &plan);
        let filters = make_planned_filters(&sc, &plan);
        let mut policy = ChannelPolicy {
            to_python,
            from_python,
            gone: false,
        };
        run_planned(
            &sc,
            plan,
            &RunOptions::default(),
            EgoDriver::Rust(&mut policy),
            traffic.as_mut(),
            filters,
            &mut (),
        )
    }));
    let ended = match ran {
        Ok(Ok(report)) => Ok(EpisodeRow::new(&sc, &report)),
        Ok(Err(e)) => Err(format!("{:#}", sim_error_in(sc.file(), e))),
        Err(_) => Err("the episode panicked (a bug: please report it)".to_string()),
    };
    drop(open);
    let _ = last_word.send(Event::Ended(Box::new(ended)));
}

impl PyEpisode {
    /// Waits (without the GIL) for the episode's next event and takes it in.
    fn wait(&mut self, py: Python<'_>) -> PyResult<()> {
        let events = self
            .events
            .take()
            .ok_or_else(|| PyRuntimeError::new_err("the episode is closed"))?;
        let (event, events) = py.detach(move || (events.recv(), events));
        self.events = Some(events);
        match event {
            Ok(Event::View { time_s, ego, cars }) => {
                self.time_s = time_s;
                self.ego = ego;
                self.cars = cars;
                Ok(())
            }
            Ok(Event::Ended(ended)) => {
                self.commands = None;
                match *ended {
                    Ok(row) => {
                        self.ended = Some(row);
                        Ok(())
                    }
                    Err(message) => Err(SimulationError::new_err(message)),
                }
            }
            Err(_) => Err(SimulationError::new_err("the episode's thread ended without a word")),
        }
    }
}

#[pymethods]
impl PyEpisode {
    /// Starts an episode of `scenario` under `seed` and waits for its first view.
    #[new]
    fn new(py: Python<'_>, scenario: &PyScenario, seed: u64) -> PyResult<Self> {
        sumo_is_free("_Episode")?;
        let sc = scenario.inner.clone();
        let (to_python, events) = channel();
        let (commands, from_python) = channel();
        let for_thread = sc.clone();
        let open = OpenEpisode::new();
        let thread = std::thread::Builder::new()
            .name("densemerge-episode".into())
            .spawn(move || episode_thread(open, for_thread, seed, to_python, from_python))
            .map_err(|e| PyRuntimeError::new_err(format!("cannot start the episode's thread: {e}")))?;
        let setup = EpisodeSetup::from_scenario(&sc);
        let mut episode = Self {
            ego: EpisodeSetup::ego_state(&setup.ego_start),
            scenario: sc,
            setup,
            commands: Some(commands),
            events: Some(events),
            thread: Some(thread),
            time_s: 0.0,
            cars: Vec::new(),
            ended: None,
        };
        episode.wait(py)?;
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
    fn step(&mut self, py: Python<'_>, accel_mps2: f64, steer_rad: f64) -> PyResult<bool> {
        if self.ended.is_some() {
            return Ok(true);
        }
        if !(accel_mps2.is_finite() && steer_rad.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "step: expected finite numbers, got accel_mps2={accel_mps2}, steer_rad={steer_rad}"
            )));
        }
        let commands = self
            .commands
            .as_ref()
            .ok_or_else(|| PyRuntimeError::new_err("the episode is closed"))?;
        commands
            .send(BicycleInput { accel_mps2, steer_rad })
            .map_err(|_| SimulationError::new_err("the episode's thread has gone"))?;
        self.wait(py)?;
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

    /// Ends the episode (the ego brakes out the rest of it without waiting for
    /// Python) and waits for SUMO to close.
    fn close(&mut self, py: Python<'_>) -> PyResult<()> {
        self.commands = None;
        self.events = None;
        if let Some(thread) = self.thread.take() {
            py.detach(move || thread.join())
                .map_err(|_| panic_err("the episode's thread"))?;
        }
        Ok(())
    }
}
