//! [`PyApi`]: [`SumoApi`] through a Python module with libsumo's interface —
//! traci, which drives sumo-gui. Its function objects are looked up once.

use super::api::{depart_value, CallError, CallResult, NewVehicle, RawCar, RawPose, RawType, RawView, SumoApi};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyModule};

impl From<PyErr> for CallError {
    fn from(e: PyErr) -> Self {
        CallError(e.to_string())
    }
}

/// traci's function objects and constants, looked up once.
pub(super) struct PyApi {
    module: Py<PyModule>,
    /// How often `start` retries connecting to the SUMO it launched.
    connect_retries: u32,
    step: Py<PyAny>,
    close: Py<PyAny>,
    get_time: Py<PyAny>,
    get_collisions: Py<PyAny>,
    get_version: Py<PyAny>,
    get_loaded_number: Py<PyAny>,
    get_departed_number: Py<PyAny>,
    get_id_list: Py<PyAny>,
    subscribe_context: Py<PyAny>,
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
    get_allowed_speed: Py<PyAny>,
    get_tau: Py<PyAny>,
    get_min_gap: Py<PyAny>,
    get_accel: Py<PyAny>,
    get_decel: Py<PyAny>,
    get_type_id: Py<PyAny>,
    add_vehicle: Py<PyAny>,
    move_to: Py<PyAny>,
    context_results: Py<PyAny>,
    cmd_get_vehicle_variable: i32,
    var_position: i32,
    var_angle: i32,
    var_speed: i32,
    var_accel: i32,
}

impl PyApi {
    /// Looks every function object and constant up once, in module `ls`;
    /// `start` will retry connecting `connect_retries` times.
    pub(super) fn load(ls: &Bound<'_, PyModule>, connect_retries: u32) -> PyResult<PyApi> {
        let get = |path: &str| -> PyResult<Py<PyAny>> {
            let mut obj = ls.clone().into_any();
            for part in path.split('.') {
                obj = obj.getattr(part)?;
            }
            Ok(obj.unbind())
        };
        let constant = |name: &str| -> PyResult<i32> { ls.getattr("constants")?.getattr(name)?.extract() };
        Ok(PyApi {
            module: ls.clone().unbind(),
            connect_retries,
            step: get("simulationStep")?,
            close: get("close")?,
            get_time: get("simulation.getTime")?,
            get_collisions: get("simulation.getCollisions")?,
            get_version: get("getVersion")?,
            get_loaded_number: get("simulation.getLoadedNumber")?,
            get_departed_number: get("simulation.getDepartedNumber")?,
            get_id_list: get("vehicle.getIDList")?,
            subscribe_context: get("vehicle.subscribeContext")?,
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
            get_allowed_speed: get("vehicle.getAllowedSpeed")?,
            get_tau: get("vehicle.getTau")?,
            get_min_gap: get("vehicle.getMinGap")?,
            get_accel: get("vehicle.getAccel")?,
            get_decel: get("vehicle.getDecel")?,
            get_type_id: get("vehicle.getTypeID")?,
            add_vehicle: get("vehicle.add")?,
            move_to: get("vehicle.moveTo")?,
            context_results: get("vehicle.getContextSubscriptionResults")?,
            cmd_get_vehicle_variable: constant("CMD_GET_VEHICLE_VARIABLE")?,
            var_position: constant("VAR_POSITION")?,
            var_angle: constant("VAR_ANGLE")?,
            var_speed: constant("VAR_SPEED")?,
            var_accel: constant("VAR_ACCELERATION")?,
        })
    }

    fn pose_in(&self, py: Python<'_>, id: &str) -> PyResult<RawPose> {
        let (x_m, y_m): (f64, f64) = self.get_position.call1(py, (id,))?.extract(py)?;
        Ok(RawPose {
            x_m,
            y_m,
            angle_deg: self.get_angle.call1(py, (id,))?.extract(py)?,
            speed_mps: self.get_speed.call1(py, (id,))?.extract(py)?,
        })
    }

    fn call(
        &self,
        f: &Py<PyAny>,
        args: impl for<'py> FnOnce(Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyTuple>>,
    ) -> CallResult<()> {
        Python::attach(|py| -> PyResult<()> { f.call1(py, args(py)?).map(drop) }).map_err(CallError::from)
    }
}

impl SumoApi for PyApi {
    fn start(&mut self, args: &[String]) -> CallResult<()> {
        Python::attach(|py| -> PyResult<()> {
            // traci prints its connection retries on Python's standard output,
            // which may be a CSV: they go to standard error instead.
            let sys = py.import("sys")?;
            let saved_stdout = sys.getattr("stdout")?;
            sys.setattr("stdout", sys.getattr("stderr")?)?;
            let kwargs = PyDict::new(py);
            kwargs.set_item("numRetries", self.connect_retries)?;
            let started = self
                .module
                .bind(py)
                .getattr("start")
                .and_then(|f| f.call((args.to_vec(),), Some(&kwargs)));
            sys.getattr("stderr")?.getattr("flush")?.call0()?;
            sys.setattr("stdout", saved_stdout)?;
            started.map(drop)
        })
        .map_err(CallError::from)
    }

    fn close(&mut self) -> CallResult<()> {
        Python::attach(|py| self.close.call0(py).map(drop)).map_err(CallError::from)
    }

    fn step(&mut self) -> CallResult<()> {
        Python::attach(|py| self.step.call0(py).map(drop)).map_err(CallError::from)
    }

    fn version(&mut self) -> CallResult<String> {
        Python::attach(|py| -> PyResult<String> {
            let (_, v): (i32, String) = self.get_version.call0(py)?.extract(py)?;
            Ok(v)
        })
        .map_err(CallError::from)
    }

    fn loaded_and_departed(&mut self) -> CallResult<(i64, i64)> {
        Python::attach(|py| -> PyResult<(i64, i64)> {
            Ok((
                self.get_loaded_number.call0(py)?.extract(py)?,
                self.get_departed_number.call0(py)?.extract(py)?,
            ))
        })
        .map_err(CallError::from)
    }

    fn has_vehicle(&mut self, id: &str) -> CallResult<bool> {
        Python::attach(|py| -> PyResult<bool> {
            let ids: Vec<String> = self.get_id_list.call0(py)?.extract(py)?;
            Ok(ids.iter().any(|v| v == id))
        })
        .map_err(CallError::from)
    }

    fn subscribe_context(&mut self, ego: &str, range_m: f64) -> CallResult<()> {
        let vars = vec![self.var_position, self.var_angle, self.var_speed, self.var_accel];
        let domain = self.cmd_get_vehicle_variable;
        self.call(&self.subscribe_context, |py| {
            (ego, domain, range_m, vars).into_pyobject(py)
        })
    }

    fn observe(&mut self, ego: &str) -> CallResult<RawView> {
        Python::attach(|py| -> PyResult<RawView> {
            let time_s: f64 = self.get_time.call0(py)?.extract(py)?;
            // SUMO raises for a vehicle it does not know (not yet in, or gone).
            let ego_pose = self.pose_in(py, ego).ok();
            let results = self.context_results.call1(py, (ego,))?;
            let results = results.bind(py).cast::<PyDict>()?;
            let mut cars = Vec::with_capacity(results.len());
            for (id, vars) in results.iter() {
                let id: String = id.extract()?;
                let vars = vars.cast::<PyDict>()?;
                let var = |k: i32| -> PyResult<Bound<PyAny>> {
                    vars.get_item(k)?
                        .ok_or_else(|| pyo3::exceptions::PyKeyError::new_err(format!("{id}: variable {k}")))
                };
                let (x_m, y_m): (f64, f64) = var(self.var_position)?.extract()?;
                let pose = RawPose {
                    x_m,
                    y_m,
                    angle_deg: var(self.var_angle)?.extract()?,
                    speed_mps: var(self.var_speed)?.extract()?,
                };
                let accel_mps2 = var(self.var_accel)?.extract()?;
                cars.push(RawCar { id, pose, accel_mps2 });
            }
            let mut collisions = Vec::new();
            for c in self.get_collisions.call0(py)?.bind(py).try_iter()? {
                let c = c?;
                collisions.push((c.getattr("collider")?.extract()?, c.getattr("victim")?.extract()?));
            }
            Ok(RawView {
                time_s,
                ego: ego_pose,
                cars,
                collisions,
            })
        })
        .map_err(CallError::from)
    }

    fn pose(&mut self, id: &str) -> CallResult<RawPose> {
        Python::attach(|py| self.pose_in(py, id)).map_err(CallError::from)
    }

    fn vehicle_type(&mut self, id: &str) -> CallResult<RawType> {
        Python::attach(|py| -> PyResult<RawType> {
            let ask = |f: &Py<PyAny>| -> PyResult<f64> { f.call1(py, (id,))?.extract(py) };
            Ok(RawType {
                length_m: ask(&self.get_length)?,
                width_m: ask(&self.get_width)?,
                max_speed_mps: ask(&self.get_max_speed)?,
                allowed_speed_mps: ask(&self.get_allowed_speed)?,
                tau_s: ask(&self.get_tau)?,
                min_gap_m: ask(&self.get_min_gap)?,
                accel_mps2: ask(&self.get_accel)?,
                decel_mps2: ask(&self.get_decel)?,
                type_id: self.get_type_id.call1(py, (id,))?.extract(py)?,
            })
        })
        .map_err(CallError::from)
    }

    fn set_speed_mode(&mut self, id: &str, mode: i32) -> CallResult<()> {
        self.call(&self.set_speed_mode, |py| (id, mode).into_pyobject(py))
    }

    fn set_lane_change_mode(&mut self, id: &str, mode: i32) -> CallResult<()> {
        self.call(&self.set_lane_change_mode, |py| (id, mode).into_pyobject(py))
    }

    fn lane_change_mode(&mut self, id: &str) -> CallResult<i32> {
        Python::attach(|py| self.get_lane_change_mode.call1(py, (id,))?.extract(py)).map_err(CallError::from)
    }

    fn set_speed(&mut self, id: &str, speed_mps: f64) -> CallResult<()> {
        self.call(&self.set_speed, |py| (id, speed_mps).into_pyobject(py))
    }

    fn set_acceleration(&mut self, id: &str, accel_mps2: f64, duration_s: f64) -> CallResult<()> {
        self.call(&self.set_acceleration, |py| {
            (id, accel_mps2, duration_s).into_pyobject(py)
        })
    }

    fn move_to_xy(&mut self, id: &str, x_m: f64, y_m: f64, angle_deg: f64) -> CallResult<()> {
        self.call(&self.move_to_xy, |py| {
            (id, "", -1, x_m, y_m, angle_deg, 2).into_pyobject(py)
        })
    }

    fn add_vehicle(&mut self, v: NewVehicle<'_>) -> CallResult<()> {
        Python::attach(|py| -> PyResult<()> {
            let kwargs = PyDict::new(py);
            kwargs.set_item("typeID", v.type_id)?;
            kwargs.set_item("departLane", v.lane_index)?;
            kwargs.set_item("departPos", depart_value(v.pos_m))?;
            kwargs.set_item("departSpeed", depart_value(v.speed_mps))?;
            self.add_vehicle.call(py, (v.id, v.route), Some(&kwargs))?;
            self.move_to.call1(py, (v.id, v.lane_id, v.pos_m))?;
            Ok(())
        })
        .map_err(CallError::from)
    }
}
