//! The libsumo (or traci) functions the simulator calls, looked up once per
//! simulation and kept as Python objects: no attribute lookup per step.

use pyo3::prelude::*;

/// libsumo's (or traci's) function objects and constants, looked up once.
pub(super) struct Api {
    pub(super) step: Py<PyAny>,
    pub(super) close: Py<PyAny>,
    pub(super) get_time: Py<PyAny>,
    pub(super) get_collisions: Py<PyAny>,
    pub(super) move_to_xy: Py<PyAny>,
    pub(super) set_speed: Py<PyAny>,
    pub(super) set_acceleration: Py<PyAny>,
    pub(super) set_speed_mode: Py<PyAny>,
    pub(super) set_lane_change_mode: Py<PyAny>,
    pub(super) get_lane_change_mode: Py<PyAny>,
    pub(super) get_position: Py<PyAny>,
    pub(super) get_angle: Py<PyAny>,
    pub(super) get_speed: Py<PyAny>,
    pub(super) get_length: Py<PyAny>,
    pub(super) get_width: Py<PyAny>,
    pub(super) get_max_speed: Py<PyAny>,
    pub(super) get_allowed_speed: Py<PyAny>,
    pub(super) get_tau: Py<PyAny>,
    pub(super) get_min_gap: Py<PyAny>,
    pub(super) get_accel: Py<PyAny>,
    pub(super) get_decel: Py<PyAny>,
    pub(super) get_type_id: Py<PyAny>,
    pub(super) add_vehicle: Py<PyAny>,
    pub(super) move_to: Py<PyAny>,
    pub(super) context_results: Py<PyAny>,
    pub(super) var_position: i32,
    pub(super) var_angle: i32,
    pub(super) var_speed: i32,
    pub(super) var_accel: i32,
}

impl Api {
    /// Looks every function object and constant up once, in module `ls`.
    pub(super) fn load(ls: &Bound<'_, PyModule>) -> PyResult<Api> {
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
