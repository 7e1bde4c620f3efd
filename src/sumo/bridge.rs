//! [`LibsumoSimulator`]: one SUMO simulation inside this process through the
//! `libsumo` Python module. libsumo is a process-wide singleton, so a simulator
//! holds a global lock for its whole life; a second one waits for the first.
//! Function objects are looked up once and cached.

use super::api::Api;
use super::frame;
use super::gui::GuiView;
use super::ids::{car_of, reset_foreign_names, vehicle_id, vehicle_of, EGO_ID};
use super::launch::{check_display, cmd_err, prepare_episode, sumo_args, SumoOptions};
use super::python::check_installation;
use super::warmup::Warmup;
use crate::simulator::{CarSnapshot, Commands, SimError, Simulator, WorldSnapshot};
use crate::traffic::CarKind;
use crate::vehicle::idm::{CarFollowing, IdmParams};
use crate::world::CarId;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;
use std::sync::{Mutex, MutexGuard};

static LIBSUMO: Mutex<()> = Mutex::new(());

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
/// size, its type id, and IDM (or ACC, by `model`) with SUMO's desired speed (its speed factor times the
/// lane's limit, at most its maximum), `tau`, `minGap`, `accel` and `decel`.
fn type_of(
    py: Python<'_>,
    api: &Api,
    types: &mut BTreeMap<CarId, CarType>,
    (car, sumo_id): (CarId, &str),
    model: CarFollowing,
) -> PyResult<CarType> {
    if let Some(t) = types.get(&car) {
        return Ok(t.clone());
    }
    let ask = |f: &Py<PyAny>| -> PyResult<f64> { f.call1(py, (sumo_id,))?.extract(py) };
    // SUMO's allowed speed is the lane's limit times the car's own speed
    // factor already ("regarding speed factor"): the factor applies once.
    let desired = ask(&api.get_max_speed)?.min(ask(&api.get_allowed_speed)?);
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
                coolness: model.coolness(),
                ..IdmParams::default()
            },
            vtype: Some(api.get_type_id.call1(py, (sumo_id,))?.extract(py)?),
        }),
    };
    types.insert(car, t.clone());
    Ok(t)
}

impl LibsumoSimulator {
    /// Starts SUMO with `opts` and the route file `routes_xml`, performs the
    /// insertion step (t = 0 → one step) and subscribes to the ego's surroundings.
    pub fn start(opts: SumoOptions, routes_xml: &str) -> Result<Self, SimError> {
        let sumo_version = check_installation()?;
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
        let mut warmup = Warmup::prepare(&opts, (&route_file, routes_xml), &sumo_version, route_dir.path())?;
        let (api, version, view) = Python::attach(|py| -> Result<(Api, String, Option<GuiView>), SimError> {
            let module = if opts.gui.is_some() { "traci" } else { "libsumo" };
            let ls = py.import(module).map_err(cmd_err("import libsumo / traci"))?;
            let counts = warmup.start_episode((py, &ls), &opts, &args, (&route_file, &settings_file))?;
            let api = Api::load(&ls).map_err(cmd_err("libsumo API"))?;
            let version = prepare_episode(&ls, &api, &opts, counts).map_err(|e| {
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
        let model = self.opts.car_following;
        let sumo_id = vehicle_id(id);
        Python::attach(|py| -> PyResult<Option<CarSnapshot>> {
            // SUMO raises for a vehicle it does not know (not yet in, or gone).
            let Ok(p) = api.get_position.call1(py, (sumo_id.as_str(),)) else {
                return Ok(None);
            };
            let (x, y): (f64, f64) = p.extract(py)?;
            let angle: f64 = api.get_angle.call1(py, (sumo_id.as_str(),))?.extract(py)?;
            let t = type_of(py, api, sizes, (id, &sumo_id), model)?;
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
        let model = self.opts.car_following;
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
                let t = type_of(py, api, sizes, (car, &id), model)?;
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
