//! [`LibsumoSimulator`]: one SUMO simulation, headless inside this process
//! through libsumo's C++ library ([`super::cpp_api`]), or in sumo-gui through
//! traci ([`super::py_api`]). libsumo is a process-wide singleton, so a
//! simulator holds a global lock for its whole life; a second one waits for
//! the first.

use super::api::{NewVehicle, RawPose, SumoApi};
use super::frame;
use super::gui::GuiView;
use super::ids::{car_of, reset_foreign_names, vehicle_id, vehicle_of, EGO_ID};
use super::launch::{check_display, cmd_err, prepare_episode, sumo_args, SumoOptions, GUI_CONNECT_RETRIES};
use super::py_api::PyApi;
use super::python::{check_installation, prepare_python};
use super::warmup::Warmup;
use crate::simulator::{CarSnapshot, Commands, SimError, Simulator, WorldSnapshot};
use crate::traffic::CarKind;
use crate::vehicle::idm::{CarFollowing, IdmParams};
use crate::world::CarId;
use pyo3::prelude::*;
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
    api: Box<dyn SumoApi>,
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
fn type_of<'t>(
    api: &mut dyn SumoApi,
    types: &'t mut BTreeMap<CarId, CarType>,
    (car, sumo_id): (CarId, &str),
    model: CarFollowing,
) -> super::api::CallResult<&'t CarType> {
    let slot = match types.entry(car) {
        std::collections::btree_map::Entry::Occupied(known) => return Ok(known.into_mut()),
        std::collections::btree_map::Entry::Vacant(slot) => slot,
    };
    let raw = api.vehicle_type(sumo_id)?;
    // SUMO's allowed speed is the lane's limit times the car's own speed
    // factor already ("regarding speed factor"): the factor applies once.
    let desired = raw.max_speed_mps.min(raw.allowed_speed_mps);
    Ok(slot.insert(CarType {
        length_m: raw.length_m,
        width_m: raw.width_m,
        kind: Arc::new(CarKind {
            idm: IdmParams {
                desired_speed_mps: desired,
                time_headway_s: raw.tau_s,
                min_gap_m: raw.min_gap_m,
                max_accel_mps2: raw.accel_mps2,
                comfort_decel_mps2: raw.decel_mps2,
                coolness: model.coolness(),
                ..IdmParams::default()
            },
            vtype: Some(raw.type_id),
        }),
    }))
}

/// The headless simulator's calls: libsumo's C++ library.
#[cfg(libsumo_cpp)]
fn headless_api() -> Result<Box<dyn SumoApi>, SimError> {
    Ok(Box::new(super::cpp_api::CppApi))
}

/// Without libsumo's C++ library at build time there is no headless simulator.
#[cfg(not(libsumo_cpp))]
fn headless_api() -> Result<Box<dyn SumoApi>, SimError> {
    Err(SimError::setup(
        "this densemerge was built without SUMO's C++ library (libsumocpp.so was not in the venv when it was built): run scripts/ensure-sumo.sh, then build it again",
    ))
}

/// The calls of a simulator, and the traci module when they go through it.
type OpenedApi = (Box<dyn SumoApi>, Option<Py<PyModule>>);

/// The simulator's calls for `opts`: headless, libsumo's C++ library; in
/// sumo-gui, traci through Python (with the traci module, for the view).
fn open_api(opts: &SumoOptions) -> Result<OpenedApi, SimError> {
    if opts.gui.is_none() {
        return Ok((headless_api()?, None));
    }
    Python::attach(|py| -> Result<_, SimError> {
        prepare_python(py)?;
        let traci = py.import("traci").map_err(cmd_err("import traci"))?;
        let api = PyApi::load(&traci, GUI_CONNECT_RETRIES).map_err(cmd_err("traci API"))?;
        Ok((Box::new(api) as Box<dyn SumoApi>, Some(traci.unbind())))
    })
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
        let (mut api, traci) = open_api(&opts)?;
        let counts = warmup.start_episode(api.as_mut(), &opts, &args, (&route_file, &settings_file))?;
        let version = prepare_episode(api.as_mut(), &opts, counts).map_err(|e| {
            let _ = api.close();
            if opts.route_files.is_empty() {
                SimError::command("episode setup", Some(Box::new(e)))
            } else {
                // Before the ego is in, what fails is the user's demand.
                SimError::rejected("the episode could not start with the route files' demand", e)
                    .blaming("traffic.route_files")
            }
        })?;
        let view = match (&opts.gui, traci) {
            (Some(g), Some(traci)) => Some(Python::attach(|py| GuiView::start(traci.bind(py), g.clone())).map_err(
                |e| {
                    let _ = api.close();
                    SimError::command("sumo-gui view", Some(Box::new(e)))
                },
            )?),
            _ => None,
        };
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
        let stepped = self.api.step();
        let closed = self.api.close();
        stepped.and(closed).map_err(cmd_err("close"))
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

    fn end(&mut self) -> Result<(), SimError> {
        self.shutdown()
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
        let sumo_id = vehicle_id(id);
        // SUMO raises for a vehicle it does not know (not yet in, or gone).
        let Ok(p) = self.api.pose(&sumo_id) else {
            return Ok(None);
        };
        let t = type_of(
            self.api.as_mut(),
            &mut self.sizes,
            (id, &sumo_id),
            self.opts.car_following,
        )
        .map_err(cmd_err("car state"))?;
        Ok(Some(CarSnapshot {
            id,
            pose: frame::from_sumo(p.x_m, p.y_m, p.angle_deg, t.length_m),
            speed_mps: p.speed_mps,
            accel_mps2: 0.0,
            length_m: t.length_m,
            width_m: t.width_m,
            kind: Some(t.kind.clone()),
        }))
    }

    fn step(&mut self) -> Result<(), SimError> {
        self.api.step().map_err(cmd_err("simulationStep"))?;
        if let Some(view) = self.view.as_mut() {
            Python::attach(|py| view.after_step(py)).map_err(cmd_err("sumo-gui view"))?;
        }
        Ok(())
    }
}

/// SUMO's lane-change mode that makes no change of its own (TraCI's requests only).
const LANE_CHANGE_MODE_HOLD: i32 = 0;

/// Keeps the cars of `hold` in their lanes and gives every other car of
/// `held` its own lane-change mode back (a car that has left is forgotten).
fn hold_lanes(api: &mut dyn SumoApi, held: &mut BTreeMap<CarId, i32>, hold: &[CarId]) -> super::api::CallResult<()> {
    let released: Vec<CarId> = held.keys().filter(|c| !hold.contains(c)).copied().collect();
    for car in released {
        if let Some(mode) = held.remove(&car) {
            // SUMO raises for a vehicle that has left; it needs nothing back.
            let _ = api.set_lane_change_mode(&vehicle_id(car), mode);
        }
    }
    for &car in hold {
        if let std::collections::btree_map::Entry::Vacant(slot) = held.entry(car) {
            let id = vehicle_id(car);
            let mode = api.lane_change_mode(&id)?;
            api.set_lane_change_mode(&id, LANE_CHANGE_MODE_HOLD)?;
            slot.insert(mode);
        }
    }
    Ok(())
}

impl LibsumoSimulator {
    fn observe_sumo(&mut self) -> Result<WorldSnapshot, SimError> {
        let model = self.opts.car_following;
        let view = self.api.observe(EGO_ID).map_err(cmd_err("observe"))?;
        let ego = view
            .ego
            .map(|p: RawPose| frame::from_sumo(p.x_m, p.y_m, p.angle_deg, self.opts.ego_length_m));
        let ego_speed_mps = view.ego.map_or(0.0, |p| p.speed_mps);
        let mut raw = view.cars;
        // In id order, so that foreign vehicles are numbered the same way every run.
        raw.sort_by(|a, b| a.id.cmp(&b.id));
        let mut cars = Vec::with_capacity(raw.len());
        for c in raw {
            let Some(car) = car_of(&c.id) else {
                continue;
            };
            let t = type_of(self.api.as_mut(), &mut self.sizes, (car, &c.id), model).map_err(cmd_err("observe"))?;
            cars.push(CarSnapshot {
                id: car,
                pose: frame::from_sumo(c.pose.x_m, c.pose.y_m, c.pose.angle_deg, t.length_m),
                speed_mps: c.pose.speed_mps,
                accel_mps2: c.accel_mps2,
                length_m: t.length_m,
                width_m: t.width_m,
                kind: Some(t.kind.clone()),
            });
        }
        cars.sort_by_key(|c| c.id);
        let reported_collisions = view
            .collisions
            .into_iter()
            .map(|(collider, victim)| (vehicle_of(collider), vehicle_of(victim)))
            .collect();
        Ok(WorldSnapshot {
            time_s: view.time_s,
            ego,
            ego_speed_mps,
            cars,
            reported_collisions,
        })
    }

    fn apply_sumo(&mut self, cmd: &Commands) -> Result<(), SimError> {
        self.apply_calls(cmd).map_err(cmd_err("apply"))
    }

    fn apply_calls(&mut self, cmd: &Commands) -> super::api::CallResult<()> {
        let api = self.api.as_mut();
        hold_lanes(api, &mut self.lane_held, &cmd.lane_holds)?;
        if let Some(e) = cmd.ego {
            let (fx, fy, deg) = frame::to_sumo(&e.pose, self.opts.ego_length_m);
            api.move_to_xy(EGO_ID, fx, fy, deg)?;
            api.set_speed(EGO_ID, e.speed_mps)?;
        }
        for &car in &cmd.car_releases {
            if self.overridden.remove(&car) {
                let id = vehicle_id(car);
                api.set_speed_mode(&id, SPEED_MODE_DEFAULT)?;
                api.set_speed(&id, -1.0)?;
            }
        }
        for ins in &cmd.insertions {
            let id = vehicle_id(ins.id);
            api.add_vehicle(NewVehicle {
                id: &id,
                route: &format!("chain{}", ins.chain_index),
                type_id: &format!("{id}_type"),
                lane_index: &ins.lane_index.to_string(),
                lane_id: &ins.lane_id,
                pos_m: ins.pos_m,
                speed_mps: ins.speed_mps,
            })?;
        }
        for &(car, speed) in &cmd.car_speeds {
            api.set_speed(&vehicle_id(car), speed)?;
        }
        for &(car, accel) in &cmd.car_accelerations {
            let id = vehicle_id(car);
            if self.overridden.insert(car) {
                api.set_speed_mode(&id, SPEED_MODE_OVERRIDE)?;
            }
            api.set_acceleration(&id, accel, self.opts.step_s)?;
        }
        Ok(())
    }
}
