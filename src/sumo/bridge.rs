//! [`LibsumoSimulator`]: one SUMO simulation inside this process through the
//! `libsumo` Python module. libsumo is a process-wide singleton, so a simulator
//! holds a global lock for its whole life; a second one waits for the first.
//! Function objects are looked up once and cached.

use super::frame;
use super::gui::{GuiOptions, GuiView};
use super::ids::{car_of, reset_foreign_names, vehicle_id, vehicle_of, EGO_ID};
use super::python::check_installation;
use crate::simulator::{CarSnapshot, Commands, SimError, Simulator, WorldSnapshot};
use crate::traffic::CarKind;
use crate::vehicle::idm::IdmParams;
use crate::world::CarId;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::{Mutex, MutexGuard};

static LIBSUMO: Mutex<()> = Mutex::new(());

/// How to start SUMO for an episode.
#[derive(Debug, Clone)]
pub struct SumoOptions {
    /// Base configuration (`.sumocfg`).
    pub sumocfg: PathBuf,
    /// Step length, s.
    pub step_s: f64,
    /// SUMO's `--seed`.
    pub seed: u32,
    /// The user's route files, after the episode's own (traffic from SUMO's demand).
    pub route_files: Vec<PathBuf>,
    /// When the ego departs, s (the demand's warm-up before it).
    pub ego_depart_s: f64,
    /// Where SUMO writes its FCD output, if anywhere (format by extension).
    pub fcd_output: Option<PathBuf>,
    /// Where SUMO writes its trip information, if anywhere.
    pub tripinfo_output: Option<PathBuf>,
    /// Where SUMO writes the collisions it detects, if anywhere.
    pub collision_output: Option<PathBuf>,
    /// Radius around the ego within which cars are reported, m.
    pub observe_range_m: f64,
    /// Ego length, m (front bumper ↔ centre).
    pub ego_length_m: f64,
    /// SUMO drives the ego itself (its speed and lane-change modes stay SUMO's).
    pub ego_driven_by_sumo: bool,
    /// `--lateral-resolution` (the sublane model), m; `None`: off.
    pub lateral_resolution_m: Option<f64>,
    /// Run in sumo-gui through `traci` (the same API) instead of headless libsumo.
    pub gui: Option<GuiOptions>,
}

struct Api {
    step: Py<PyAny>,
    close: Py<PyAny>,
    get_time: Py<PyAny>,
    get_collisions: Py<PyAny>,
    move_to_xy: Py<PyAny>,
    set_speed: Py<PyAny>,
    set_acceleration: Py<PyAny>,
    set_speed_mode: Py<PyAny>,
    set_lane_change_mode: Py<PyAny>,
    get_lane_change_mode: Py<PyAny>,
    get_position: Py<PyAny>,
    get_angle: Py<PyAny>,
    get_speed: Py<PyAny>,
    get_length: Py<PyAny>,
    get_width: Py<PyAny>,
    get_max_speed: Py<PyAny>,
    get_speed_factor: Py<PyAny>,
    get_allowed_speed: Py<PyAny>,
    get_tau: Py<PyAny>,
    get_min_gap: Py<PyAny>,
    get_accel: Py<PyAny>,
    get_decel: Py<PyAny>,
    get_type_id: Py<PyAny>,
    add_vehicle: Py<PyAny>,
    move_to: Py<PyAny>,
    context_results: Py<PyAny>,
    var_position: i32,
    var_angle: i32,
    var_speed: i32,
    var_accel: i32,
}

impl Api {
    /// Looks every function object and constant up once, in module `ls`.
    fn load(ls: &Bound<'_, PyModule>) -> PyResult<Api> {
        let get = |path: &str| -> PyResult<Py<PyAny>> {
            let mut obj = ls.clone().into_any();
            for part in path.split('.') {
                obj = obj.getattr(part)?;
            }
            Ok(obj.unbind())
        };
        let constant = |name: &str| -> PyResult<i32> { ls.getattr("constants")?.getattr(name)?.extract() };
        Ok(Api {
            step: get("simulationStep")?,
            close: get("close")?,
            get_time: get("simulation.getTime")?,
            get_collisions: get("simulation.getCollisions")?,
            move_to_xy: get("vehicle.moveToXY")?,
            set_speed: get("vehicle.setSpeed")?,
            set_acceleration: get("vehicle.setAcceleration")?,
            set_speed_mode: get("vehicle.setSpeedMode")?,
            set_lane_change_mode: get("vehicle.setLaneChangeMode")?,
            get_lane_change_mode: get("vehicle.getLaneChangeMode")?,
            get_position: get("vehicle.getPosition")?,
            get_angle: get("vehicle.getAngle")?,
            get_speed: get("vehicle.getSpeed")?,
            get_length: get("vehicle.getLength")?,
            get_width: get("vehicle.getWidth")?,
            get_max_speed: get("vehicle.getMaxSpeed")?,
            get_speed_factor: get("vehicle.getSpeedFactor")?,
            get_allowed_speed: get("vehicle.getAllowedSpeed")?,
            get_tau: get("vehicle.getTau")?,
            get_min_gap: get("vehicle.getMinGap")?,
            get_accel: get("vehicle.getAccel")?,
            get_decel: get("vehicle.getDecel")?,
            get_type_id: get("vehicle.getTypeID")?,
            add_vehicle: get("vehicle.add")?,
            move_to: get("vehicle.moveTo")?,
            context_results: get("vehicle.getContextSubscriptionResults")?,
            var_position: constant("VAR_POSITION")?,
            var_angle: constant("VAR_ANGLE")?,
            var_speed: constant("VAR_SPEED")?,
            var_accel: constant("VAR_ACCELERATION")?,
        })
    }
}

/// sumo-gui needs an X display: `DISPLAY` set, and for a local one (`:N`) its
/// socket present. Checked before starting it, which would otherwise wait.
fn check_display() -> Result<(), SimError> {
    let headless = "sumo-gui needs a display; on a headless machine run the command under xvfb-run -a (apt-get install xvfb), see the README";
    let display = std::env::var("DISPLAY").unwrap_or_default();
    if display.is_empty() {
        return Err(SimError::setup(format!("{headless} (DISPLAY is not set)")));
    }
    let local = display.strip_prefix("unix:").unwrap_or(&display);
    if let Some(n) = local.strip_prefix(':') {
        let number = n.split('.').next().unwrap_or_default();
        let socket = std::path::Path::new("/tmp/.X11-unix").join(format!("X{number}"));
        if !socket.exists() {
            return Err(SimError::setup(format!(
                "{headless} (DISPLAY={display}, but there is no X server at {})",
                socket.display()
            )));
        }
    }
    Ok(())
}

/// Runs `f` with the process's standard error (file descriptor 2, where SUMO
/// writes its complaints) sent to a temporary file, and Python's `sys.stdout`
/// (where traci prints its retries) sent there too, so that nothing lands in a
/// CSV on standard output; returns `f`'s result and what was written.
fn with_stderr_captured<T>(py: Python<'_>, f: impl FnOnce() -> PyResult<T>) -> PyResult<(PyResult<T>, String)> {
    let sys = py.import("sys")?;
    let saved_stdout = sys.getattr("stdout")?;
    sys.setattr("stdout", sys.getattr("stderr")?)?;
    let captured = capture_fd2(py, f);
    sys.getattr("stderr")?.getattr("flush")?.call0()?;
    sys.setattr("stdout", saved_stdout)?;
    captured
}

fn capture_fd2<T>(py: Python<'_>, f: impl FnOnce() -> PyResult<T>) -> PyResult<(PyResult<T>, String)> {
    let os = py.import("os")?;
    let sink = py.import("tempfile")?.getattr("TemporaryFile")?.call1(("w+b",))?;
    let saved = os.getattr("dup")?.call1((2,))?;
    os.getattr("dup2")?.call1((sink.getattr("fileno")?.call0()?, 2))?;
    let result = f();
    py.import("sys")?.getattr("stderr")?.getattr("flush")?.call0()?;
    os.getattr("dup2")?.call1((&saved, 2))?;
    os.getattr("close")?.call1((saved,))?;
    sink.getattr("seek")?.call1((0,))?;
    let bytes: Vec<u8> = sink.getattr("read")?.call0()?.extract()?;
    sink.getattr("close")?.call0()?;
    Ok((result, String::from_utf8_lossy(&bytes).into_owned()))
}

/// `start` of libsumo or traci with `args`; SUMO's complaints on standard error
/// are kept in the error (one line), and repeated on standard error otherwise.
fn start_sumo(py: Python<'_>, ls: &Bound<'_, PyModule>, args: Vec<String>, opts: &SumoOptions) -> Result<(), SimError> {
    let (started, said) = with_stderr_captured(py, || {
        if opts.gui.is_some() {
            let kwargs = PyDict::new(py);
            kwargs.set_item("numRetries", GUI_CONNECT_RETRIES)?;
            ls.getattr("start")
                .and_then(|f| f.call((args,), Some(&kwargs)))
                .map(drop)
        } else {
            ls.getattr("start").and_then(|f| f.call1((args,))).map(drop)
        }
    })
    .map_err(cmd_err("capturing SUMO's messages"))?;
    started.map_err(|e| {
        let reason = said
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect::<Vec<_>>()
            .join(" ");
        let reason = if reason.is_empty() {
            String::new()
        } else {
            format!(" ({reason})")
        };
        SimError::rejected(
            format!("SUMO refused to start with {}{reason}", opts.sumocfg.display()),
            e,
        )
    })?;
    if !said.is_empty() {
        eprint!("{said}");
    }
    Ok(())
}

/// A refusal with the user's route files blames them (`traffic.route_files`)
/// when SUMO takes the same start without them.
fn blame_route_files(
    py: Python<'_>,
    ls: &Bound<'_, PyModule>,
    refused: SimError,
    opts: &SumoOptions,
    route_file: &std::path::Path,
    settings_file: &std::path::Path,
) -> SimError {
    if opts.route_files.is_empty() || refused.key().is_none() {
        return refused;
    }
    let without = SumoOptions {
        route_files: Vec::new(),
        gui: None,
        fcd_output: None,
        tripinfo_output: None,
        collision_output: None,
        ..opts.clone()
    };
    let Ok(args) = sumo_args(&without, route_file, settings_file) else {
        return refused;
    };
    match start_sumo(py, ls, args, &without) {
        Ok(()) => {
            let _ = ls.getattr("close").and_then(|c| c.call0());
            refused.blaming("traffic.route_files")
        }
        Err(_) => refused,
    }
}

/// How often traci retries connecting to sumo-gui (waits 1 + 2 + … s).
const GUI_CONNECT_RETRIES: u32 = 4;

/// SUMO's command line for `opts` with the episode's `route_file`.
/// SUMO's command line for `opts` with the episode's route file `route_file`
/// (headless; what `libsumo.start` or `traci.start` take).
pub fn command_line(opts: &SumoOptions, route_file: &std::path::Path) -> Result<Vec<String>, SimError> {
    let headless = SumoOptions {
        gui: None,
        ..opts.clone()
    };
    let mut args = sumo_args(&headless, route_file, route_file)?;
    if let Ok(program) = super::python::sumo_program("sumo") {
        args[0] = program.to_string_lossy().into_owned();
    }
    Ok(args)
}

fn sumo_args(
    opts: &SumoOptions,
    route_file: &std::path::Path,
    settings_file: &std::path::Path,
) -> Result<Vec<String>, SimError> {
    let program = if opts.gui.is_some() {
        super::python::sumo_program("sumo-gui")?.to_string_lossy().into_owned()
    } else {
        "sumo".into()
    };
    let mut args: Vec<String> = vec![
        program,
        "-c".into(),
        opts.sumocfg.to_string_lossy().into_owned(),
        "--route-files".into(),
        std::iter::once(route_file)
            .chain(opts.route_files.iter().map(PathBuf::as_path))
            .map(|f| f.to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join(","),
        "--step-length".into(),
        format!("{}", opts.step_s),
        "--seed".into(),
        opts.seed.to_string(),
        "--no-warnings".into(),
        "true".into(),
        "--no-step-log".into(),
        "true".into(),
    ];
    if let Some(g) = &opts.gui {
        let delay_ms = g.delay_ms.unwrap_or(opts.step_s * 1000.0);
        args.extend(["--start".to_string(), "--window-size".into(), "1280,800".into()]);
        args.extend(["--delay".to_string(), format!("{delay_ms}")]);
        args.extend([
            "--gui-settings-file".to_string(),
            settings_file.to_string_lossy().into_owned(),
        ]);
        if g.close_at_end {
            args.push("--quit-on-end".into());
        }
    }
    if !opts.route_files.is_empty() {
        // Every route read at the start, so that a bad one is refused there
        // and not when its vehicle is due.
        args.extend(["--route-steps".to_string(), "0".into()]);
    }
    if let Some(res) = opts.lateral_resolution_m {
        args.push("--lateral-resolution".into());
        args.push(format!("{res}"));
    }
    if let Some(fcd) = &opts.fcd_output {
        args.push("--fcd-output".into());
        args.push(fcd.to_string_lossy().into_owned());
    }
    if let Some(trips) = &opts.tripinfo_output {
        // The episode ends before the traffic arrives: unfinished trips too.
        args.extend(["--tripinfo-output".to_string(), trips.to_string_lossy().into_owned()]);
        args.extend(["--tripinfo-output.write-unfinished".to_string(), "true".into()]);
    }
    if let Some(collisions) = &opts.collision_output {
        args.extend([
            "--collision-output".to_string(),
            collisions.to_string_lossy().into_owned(),
        ]);
    }
    Ok(args)
}

/// Steps SUMO until the ego is in (its departure step, after any warm-up, or
/// later while the user's own vehicles hold its place, at most
/// [`MAX_DEPARTURE_WAIT_S`]).
/// A warm-up of the user's demand in which SUMO inserted none of the vehicles
/// it loaded is an error: the demand cannot enter the network.
fn step_until_ego_departs(ls: &Bound<'_, PyModule>, api: &Api, opts: &SumoOptions) -> PyResult<()> {
    let py = ls.py();
    let id_list = ls.getattr("vehicle")?.getattr("getIDList")?;
    let simulation = ls.getattr("simulation")?;
    let (loaded_now, departed_now) = (
        simulation.getattr("getLoadedNumber")?,
        simulation.getattr("getDepartedNumber")?,
    );
    let (mut loaded, mut departed) = (0i64, 0i64);
    let wait_s = MAX_DEPARTURE_WAIT_S;
    let steps = ((opts.ego_depart_s + wait_s) / opts.step_s).ceil() as u64 + 1;
    for _ in 0..steps {
        api.step.call0(py)?;
        loaded += loaded_now.call0()?.extract::<i64>()?;
        departed += departed_now.call0()?.extract::<i64>()?;
        let ids: Vec<String> = id_list.call0()?.extract()?;
        if ids.iter().any(|id| id == EGO_ID) {
            // The ego itself is one of the loaded and departed.
            if loaded > 1 && departed <= 1 && opts.ego_depart_s >= MIN_WARMUP_TO_JUDGE_S {
                return Err(pyo3::exceptions::PyValueError::new_err(format!(
                    "SUMO inserted none of the {} vehicles the route files loaded in the {} s warm-up (is their depart lane, position or speed possible?)",
                    loaded - 1,
                    opts.ego_depart_s
                )));
            }
            return Ok(());
        }
    }
    Err(pyo3::exceptions::PyRuntimeError::new_err(format!(
        "SUMO did not insert the ego within {wait_s} s of its departure ({} s): its place on the ego lane stayed occupied (by the route files' vehicles?)",
        opts.ego_depart_s
    )))
}

/// How long after its departure time SUMO may hold the ego back while its
/// place is taken by the user's own vehicles, s (the episode starts when it is in).
const MAX_DEPARTURE_WAIT_S: f64 = 60.0;

/// The shortest warm-up after which a demand with no inserted vehicle is refused, s.
const MIN_WARMUP_TO_JUDGE_S: f64 = 10.0;

/// The insertion step, the ego's modes (Rust drives it unless SUMO does), the
/// context subscription around the ego; returns SUMO's version.
fn prepare_episode(ls: &Bound<'_, PyModule>, api: &Api, opts: &SumoOptions) -> PyResult<String> {
    step_until_ego_departs(ls, api, opts)?;
    let vehicle = ls.getattr("vehicle")?;
    if !opts.ego_driven_by_sumo {
        vehicle.getattr("setSpeedMode")?.call1((EGO_ID, 0))?;
        vehicle.getattr("setLaneChangeMode")?.call1((EGO_ID, 0))?;
    }
    let c = ls.getattr("constants")?;
    let vars = vec![api.var_position, api.var_angle, api.var_speed, api.var_accel];
    vehicle.getattr("subscribeContext")?.call1((
        EGO_ID,
        c.getattr("CMD_GET_VEHICLE_VARIABLE")?,
        opts.observe_range_m,
        vars,
    ))?;
    let (_, v): (i32, String) = ls.getattr("getVersion")?.call0()?.extract()?;
    Ok(v.trim_start_matches("SUMO ").to_string())
}

/// SUMO's default speed mode: all safety checks on.
const SPEED_MODE_DEFAULT: i32 = 31;
/// No checks: the commanded acceleration is applied as it is (Rust bounds it).
const SPEED_MODE_OVERRIDE: i32 = 0;

/// A running SUMO episode.
pub struct LibsumoSimulator {
    api: Api,
    opts: SumoOptions,
    version: String,
    closed: bool,
    /// Cars currently under Rust's acceleration control.
    overridden: BTreeSet<CarId>,
    /// Cars kept in their lane, with the lane-change mode each had before.
    lane_held: BTreeMap<CarId, i32>,
    /// Each car's type as SUMO has it, asked once.
    sizes: BTreeMap<CarId, CarType>,
    /// The viewer, in sumo-gui.
    view: Option<GuiView>,
    /// Where the last observation had each car and the ego (world centres, m), for the viewer.
    positions: BTreeMap<CarId, (f64, f64)>,
    ego_position: Option<(f64, f64)>,
    _route_dir: tempfile::TempDir,
    _lock: MutexGuard<'static, ()>,
}

/// A car's size, m, and car-following parameters as SUMO has them.
#[derive(Debug, Clone)]
struct CarType {
    length_m: f64,
    width_m: f64,
    kind: Arc<CarKind>,
}

/// Car `car`'s type as its SUMO vehicle `sumo_id` has it, asked once: its
/// size, its type id, and IDM with SUMO's desired speed (its speed factor times the
/// lane's limit, at most its maximum), `tau`, `minGap`, `accel` and `decel`.
fn type_of(
    py: Python<'_>,
    api: &Api,
    types: &mut BTreeMap<CarId, CarType>,
    car: CarId,
    sumo_id: &str,
) -> PyResult<CarType> {
    if let Some(t) = types.get(&car) {
        return Ok(t.clone());
    }
    let ask = |f: &Py<PyAny>| -> PyResult<f64> { f.call1(py, (sumo_id,))?.extract(py) };
    let desired = ask(&api.get_max_speed)?.min(ask(&api.get_speed_factor)? * ask(&api.get_allowed_speed)?);
    let t = CarType {
        length_m: ask(&api.get_length)?,
        width_m: ask(&api.get_width)?,
        kind: Arc::new(CarKind {
            idm: IdmParams {
                desired_speed_mps: desired,
                time_headway_s: ask(&api.get_tau)?,
                min_gap_m: ask(&api.get_min_gap)?,
                max_accel_mps2: ask(&api.get_accel)?,
                comfort_decel_mps2: ask(&api.get_decel)?,
                ..IdmParams::default()
            },
            vtype: Some(api.get_type_id.call1(py, (sumo_id,))?.extract(py)?),
        }),
    };
    types.insert(car, t.clone());
    Ok(t)
}

fn cmd_err(what: &str) -> impl Fn(PyErr) -> SimError + '_ {
    move |e| SimError::command(what, Some(Box::new(e)))
}

impl LibsumoSimulator {
    /// Starts SUMO with `opts` and the route file `routes_xml`, performs the
    /// insertion step (t = 0 → one step) and subscribes to the ego's surroundings.
    pub fn start(opts: SumoOptions, routes_xml: &str) -> Result<Self, SimError> {
        check_installation()?;
        if opts.gui.is_some() {
            check_display()?;
        }
        let lock = LIBSUMO.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        reset_foreign_names();
        let route_dir = tempfile::Builder::new()
            .prefix("densemerge-")
            .tempdir()
            .map_err(|e| SimError::setup(format!("cannot create a temporary folder: {e}")))?;
        let route_file = route_dir.path().join("episode.rou.xml");
        std::fs::write(&route_file, routes_xml)
            .map_err(|e| SimError::setup(format!("cannot write {}: {e}", route_file.display())))?;
        let settings_file = route_dir.path().join("densemerge.view.xml");
        if opts.gui.is_some() {
            std::fs::write(&settings_file, super::gui::VIEW_SETTINGS)
                .map_err(|e| SimError::setup(format!("cannot write {}: {e}", settings_file.display())))?;
        }
        let args = sumo_args(&opts, &route_file, &settings_file)?;
        let (api, version, view) = Python::attach(|py| -> Result<(Api, String, Option<GuiView>), SimError> {
            let module = if opts.gui.is_some() { "traci" } else { "libsumo" };
            let ls = py.import(module).map_err(cmd_err("import libsumo / traci"))?;
            if let Err(e) = start_sumo(py, &ls, args, &opts) {
                return Err(blame_route_files(py, &ls, e, &opts, &route_file, &settings_file));
            }
            let api = Api::load(&ls).map_err(cmd_err("libsumo API"))?;
            let version = prepare_episode(&ls, &api, &opts).map_err(|e| {
                let _ = api.close.call0(py);
                if opts.route_files.is_empty() {
                    SimError::command("episode setup", Some(Box::new(e)))
                } else {
                    // Before the ego is in, what fails is the user's demand.
                    SimError::rejected("the episode could not start with the route files' demand", e)
                        .blaming("traffic.route_files")
                }
            })?;
            let view = match &opts.gui {
                Some(g) => Some(GuiView::start(&ls, g.clone()).map_err(|e| {
                    let _ = api.close.call0(py);
                    SimError::command("sumo-gui view", Some(Box::new(e)))
                })?),
                None => None,
            };
            Ok((api, version, view))
        })?;
        Ok(Self {
            api,
            opts,
            version,
            closed: false,
            overridden: BTreeSet::new(),
            lane_held: BTreeMap::new(),
            sizes: BTreeMap::new(),
            view,
            positions: BTreeMap::new(),
            ego_position: None,
            _route_dir: route_dir,
            _lock: lock,
        })
    }

    /// In sumo-gui, the episode's outcome as a label at the ego.
    pub fn show_outcome(&mut self, text: &str) -> Result<(), SimError> {
        let (Some(view), Some(at)) = (self.view.as_mut(), self.ego_position) else {
            return Ok(());
        };
        Python::attach(|py| view.outcome(py, at, text)).map_err(cmd_err("sumo-gui label"))
    }

    /// SUMO's version as it reports itself, e.g. `1.28.0`.
    pub fn sumo_version(&self) -> &str {
        &self.version
    }

    /// Ends the simulation (one last step first: a pending `moveToXY` at
    /// `close()` crashes the next simulation), flushing its outputs.
    pub fn close(mut self) -> Result<(), SimError> {
        self.shutdown()
    }

    fn shutdown(&mut self) -> Result<(), SimError> {
        if self.closed {
            return Ok(());
        }
        self.closed = true;
        Python::attach(|py| {
            let stepped = self.api.step.call0(py);
            let closed = self.api.close.call0(py);
            stepped.and(closed).map(|_| ()).map_err(cmd_err("close"))
        })
    }
}

impl Drop for LibsumoSimulator {
    fn drop(&mut self) {
        let _ = self.shutdown();
    }
}

impl Simulator for LibsumoSimulator {
    fn wants_annotations(&self) -> bool {
        self.view.is_some()
    }

    fn observe(&mut self) -> Result<WorldSnapshot, SimError> {
        let snapshot = self.observe_sumo()?;
        if self.view.is_some() {
            self.positions = snapshot.cars.iter().map(|c| (c.id, (c.pose.x_m, c.pose.y_m))).collect();
            self.ego_position = snapshot.ego.map(|p| (p.x_m, p.y_m));
        }
        Ok(snapshot)
    }

    fn apply(&mut self, cmd: &Commands) -> Result<(), SimError> {
        self.apply_sumo(cmd)?;
        if let Some(view) = self.view.as_mut() {
            let positions = &self.positions;
            Python::attach(|py| view.show(py, &cmd.annotations, positions)).map_err(cmd_err("sumo-gui view"))?;
        }
        Ok(())
    }

    fn car(&mut self, id: CarId) -> Result<Option<CarSnapshot>, SimError> {
        let api = &self.api;
        let sizes = &mut self.sizes;
        let sumo_id = vehicle_id(id);
        Python::attach(|py| -> PyResult<Option<CarSnapshot>> {
            // SUMO raises for a vehicle it does not know (not yet in, or gone).
            let Ok(p) = api.get_position.call1(py, (sumo_id.as_str(),)) else {
                return Ok(None);
            };
            let (x, y): (f64, f64) = p.extract(py)?;
            let angle: f64 = api.get_angle.call1(py, (sumo_id.as_str(),))?.extract(py)?;
            let t = type_of(py, api, sizes, id, &sumo_id)?;
            Ok(Some(CarSnapshot {
                id,
                pose: frame::from_sumo(x, y, angle, t.length_m),
                speed_mps: api.get_speed.call1(py, (sumo_id.as_str(),))?.extract(py)?,
                accel_mps2: 0.0,
                length_m: t.length_m,
                width_m: t.width_m,
                kind: Some(t.kind.clone()),
            }))
        })
        .map_err(cmd_err("car state"))
    }

    fn step(&mut self) -> Result<(), SimError> {
        Python::attach(|py| -> PyResult<()> {
            self.api.step.call0(py)?;
            if let Some(view) = self.view.as_mut() {
                view.after_step(py)?;
            }
            Ok(())
        })
        .map_err(cmd_err("simulationStep"))
    }
}

/// SUMO's lane-change mode that makes no change of its own (TraCI's requests only).
const LANE_CHANGE_MODE_HOLD: i32 = 0;

/// Keeps the cars of `hold` in their lanes and gives every other car of
/// `held` its own lane-change mode back (a car that has left is forgotten).
fn hold_lanes(py: Python<'_>, api: &Api, held: &mut BTreeMap<CarId, i32>, hold: &[CarId]) -> PyResult<()> {
    let released: Vec<CarId> = held.keys().filter(|c| !hold.contains(c)).copied().collect();
    for car in released {
        if let Some(mode) = held.remove(&car) {
            // SUMO raises for a vehicle that has left; it needs nothing back.
            let _ = api.set_lane_change_mode.call1(py, (vehicle_id(car).as_str(), mode));
        }
    }
    for &car in hold {
        if let std::collections::btree_map::Entry::Vacant(slot) = held.entry(car) {
            let id = vehicle_id(car);
            let mode: i32 = api.get_lane_change_mode.call1(py, (id.as_str(),))?.extract(py)?;
            api.set_lane_change_mode
                .call1(py, (id.as_str(), LANE_CHANGE_MODE_HOLD))?;
            slot.insert(mode);
        }
    }
    Ok(())
}

impl LibsumoSimulator {
    fn observe_sumo(&mut self) -> Result<WorldSnapshot, SimError> {
        let api = &self.api;
        let sizes = &mut self.sizes;
        Python::attach(|py| -> PyResult<WorldSnapshot> {
            let time_s: f64 = api.get_time.call0(py)?.extract(py)?;
            let (ego, ego_speed_mps) = match api.get_position.call1(py, (EGO_ID,)) {
                Ok(p) => {
                    let (x, y): (f64, f64) = p.extract(py)?;
                    let angle: f64 = api.get_angle.call1(py, (EGO_ID,))?.extract(py)?;
                    let speed: f64 = api.get_speed.call1(py, (EGO_ID,))?.extract(py)?;
                    (Some(frame::from_sumo(x, y, angle, self.opts.ego_length_m)), speed)
                }
                Err(_) => (None, 0.0),
            };
            let results = api.context_results.call1(py, (EGO_ID,))?;
            let results = results.bind(py).cast::<PyDict>()?;
            let mut cars = Vec::with_capacity(results.len());
            // In id order, so that foreign vehicles are numbered the same way every run.
            let mut entries: Vec<(String, Bound<PyAny>)> = Vec::with_capacity(results.len());
            for (id, vars) in results.iter() {
                entries.push((id.extract()?, vars));
            }
            entries.sort_by(|a, b| a.0.cmp(&b.0));
            for (id, vars) in entries {
                let Some(car) = car_of(&id) else {
                    continue;
                };
                let t = type_of(py, api, sizes, car, &id)?;
                let vars = vars.cast::<PyDict>()?;
                let var = |k: i32| -> PyResult<Bound<PyAny>> {
                    vars.get_item(k)?
                        .ok_or_else(|| pyo3::exceptions::PyKeyError::new_err(format!("{id}: variable {k}")))
                };
                let (x, y): (f64, f64) = var(api.var_position)?.extract()?;
                let angle: f64 = var(api.var_angle)?.extract()?;
                cars.push(CarSnapshot {
                    id: car,
                    pose: frame::from_sumo(x, y, angle, t.length_m),
                    speed_mps: var(api.var_speed)?.extract()?,
                    accel_mps2: var(api.var_accel)?.extract()?,
                    length_m: t.length_m,
                    width_m: t.width_m,
                    kind: Some(t.kind.clone()),
                });
            }
            cars.sort_by_key(|c| c.id);
            let mut reported_collisions = Vec::new();
            for c in api.get_collisions.call0(py)?.bind(py).try_iter()? {
                let c = c?;
                let (collider, victim): (String, String) =
                    (c.getattr("collider")?.extract()?, c.getattr("victim")?.extract()?);
                reported_collisions.push((vehicle_of(collider), vehicle_of(victim)));
            }
            Ok(WorldSnapshot {
                time_s,
                ego,
                ego_speed_mps,
                cars,
                reported_collisions,
            })
        })
        .map_err(cmd_err("observe"))
    }

    fn apply_sumo(&mut self, cmd: &Commands) -> Result<(), SimError> {
        let api = &self.api;
        let placement = cmd
            .ego
            .map(|e| (frame::to_sumo(&e.pose, self.opts.ego_length_m), e.speed_mps));
        let step_s = self.opts.step_s;
        let overridden = &mut self.overridden;
        let lane_held = &mut self.lane_held;
        Python::attach(|py| -> PyResult<()> {
            hold_lanes(py, api, lane_held, &cmd.lane_holds)?;
            if let Some(((fx, fy, deg), speed)) = placement {
                api.move_to_xy.call1(py, (EGO_ID, "", -1, fx, fy, deg, 2))?;
                api.set_speed.call1(py, (EGO_ID, speed))?;
            }
            for &car in &cmd.car_releases {
                if overridden.remove(&car) {
                    let id = vehicle_id(car);
                    api.set_speed_mode.call1(py, (id.as_str(), SPEED_MODE_DEFAULT))?;
                    api.set_speed.call1(py, (id.as_str(), -1.0))?;
                }
            }
            for ins in &cmd.insertions {
                // `vehicle.add` alone would meet SUMO's insertion checks (a
                // dense queue fails them); `moveTo` places the car as it is.
                let id = vehicle_id(ins.id);
                let kwargs = PyDict::new(py);
                kwargs.set_item("typeID", format!("{id}_type"))?;
                kwargs.set_item("departLane", ins.lane_index.to_string())?;
                kwargs.set_item("departPos", format!("{:.6}", ins.pos_m))?;
                kwargs.set_item("departSpeed", format!("{:.6}", ins.speed_mps))?;
                api.add_vehicle
                    .call(py, (id.as_str(), format!("chain{}", ins.chain_index)), Some(&kwargs))?;
                api.move_to.call1(py, (id.as_str(), ins.lane_id.as_str(), ins.pos_m))?;
            }
            for &(car, speed) in &cmd.car_speeds {
                api.set_speed.call1(py, (vehicle_id(car).as_str(), speed))?;
            }
            for &(car, accel) in &cmd.car_accelerations {
                let id = vehicle_id(car);
                if overridden.insert(car) {
                    api.set_speed_mode.call1(py, (id.as_str(), SPEED_MODE_OVERRIDE))?;
                }
                api.set_acceleration.call1(py, (id.as_str(), accel, step_s))?;
            }
            Ok(())
        })
        .map_err(cmd_err("apply"))
    }
}
