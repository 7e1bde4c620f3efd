//! Plain road-frame values exchanged with Python: the ego, a traffic car, and
//! the command a policy gives for one step.

use crate::world::{CarId, CarState, EgoState};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The ego in the road frame (`s` along the target lane, 0 at the merge zone's
/// start; `d` from the marking, positive towards the target lane).
#[pyclass(name = "Ego", module = "densemerge", get_all, set_all, from_py_object, eq)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PyEgo {
    /// Centre along the road, m.
    pub s_m: f64,
    /// Centre offset from the marking, m.
    pub d_m: f64,
    /// Heading relative to the road, rad (positive towards the target lane).
    pub heading_rad: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Front-wheel angle, rad.
    pub steer_rad: f64,
}

#[pymethods]
impl PyEgo {
    #[new]
    #[pyo3(signature = (s_m, d_m, heading_rad = 0.0, speed_mps = 0.0, steer_rad = 0.0))]
    fn new(s_m: f64, d_m: f64, heading_rad: f64, speed_mps: f64, steer_rad: f64) -> PyResult<Self> {
        let ego = Self {
            s_m,
            d_m,
            heading_rad,
            speed_mps,
            steer_rad,
        };
        for (name, v) in [
            ("s_m", s_m),
            ("d_m", d_m),
            ("heading_rad", heading_rad),
            ("speed_mps", speed_mps),
            ("steer_rad", steer_rad),
        ] {
            finite("Ego", name, v)?;
        }
        Ok(ego)
    }

    fn __repr__(&self) -> String {
        format!(
            "Ego(s_m={:.3}, d_m={:.3}, heading_rad={:.4}, speed_mps={:.3}, steer_rad={:.4})",
            self.s_m, self.d_m, self.heading_rad, self.speed_mps, self.steer_rad
        )
    }
}

impl From<EgoState> for PyEgo {
    fn from(e: EgoState) -> Self {
        Self {
            s_m: e.s_m,
            d_m: e.d_m,
            heading_rad: e.heading_rad,
            speed_mps: e.speed_mps,
            steer_rad: e.steer_rad,
        }
    }
}

impl From<PyEgo> for EgoState {
    fn from(e: PyEgo) -> Self {
        Self {
            s_m: e.s_m,
            d_m: e.d_m,
            heading_rad: e.heading_rad,
            speed_mps: e.speed_mps,
            steer_rad: e.steer_rad,
        }
    }
}

/// The largest car id a user may give (larger ones are the planner's own stand-ins).
pub const MAX_USER_CAR_ID: u32 = 1 << 30;

/// A traffic car in the road frame.
#[pyclass(name = "Car", module = "densemerge", get_all, set_all, from_py_object, eq)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PyCar {
    /// The car's id for the whole episode (0 to 2^30).
    pub id: u32,
    /// Centre along the road, m.
    pub s_m: f64,
    /// Centre offset from the marking, m.
    pub d_m: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Acceleration, m/s².
    pub accel_mps2: f64,
    /// Length, m.
    pub length_m: f64,
    /// Width, m.
    pub width_m: f64,
}

#[pymethods]
impl PyCar {
    #[new]
    #[pyo3(signature = (id, s_m, d_m, speed_mps, accel_mps2 = 0.0, length_m = 5.0, width_m = 1.8))]
    fn new(
        id: u32,
        s_m: f64,
        d_m: f64,
        speed_mps: f64,
        accel_mps2: f64,
        length_m: f64,
        width_m: f64,
    ) -> PyResult<Self> {
        if id > MAX_USER_CAR_ID {
            return Err(PyValueError::new_err(format!(
                "Car.id: expected 0 to {MAX_USER_CAR_ID}, got {id}"
            )));
        }
        for (name, v) in [
            ("s_m", s_m),
            ("d_m", d_m),
            ("speed_mps", speed_mps),
            ("accel_mps2", accel_mps2),
        ] {
            finite("Car", name, v)?;
        }
        for (name, v) in [("length_m", length_m), ("width_m", width_m)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(PyValueError::new_err(format!(
                    "Car.{name}: expected a positive number of metres, got {v}"
                )));
            }
        }
        Ok(Self {
            id,
            s_m,
            d_m,
            speed_mps,
            accel_mps2,
            length_m,
            width_m,
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "Car(id={}, s_m={:.3}, d_m={:.3}, speed_mps={:.3}, accel_mps2={:.3}, length_m={}, width_m={})",
            self.id, self.s_m, self.d_m, self.speed_mps, self.accel_mps2, self.length_m, self.width_m
        )
    }
}

impl From<PyCar> for CarState {
    fn from(c: PyCar) -> Self {
        Self {
            id: CarId(c.id),
            s_m: c.s_m,
            d_m: c.d_m,
            speed_mps: c.speed_mps,
            accel_mps2: c.accel_mps2,
            length_m: c.length_m,
            width_m: c.width_m,
        }
    }
}

impl From<CarState> for PyCar {
    fn from(c: CarState) -> Self {
        Self {
            id: c.id.0,
            s_m: c.s_m,
            d_m: c.d_m,
            speed_mps: c.speed_mps,
            accel_mps2: c.accel_mps2,
            length_m: c.length_m,
            width_m: c.width_m,
        }
    }
}

/// `v` is finite, else a `ValueError` naming `class.name` and the value.
pub(super) fn finite(class: &str, name: &str, v: f64) -> PyResult<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "{class}.{name}: expected a finite number, got {v}"
        )))
    }
}

/// What a policy commands for one step, and what it is doing.
#[pyclass(name = "Command", module = "densemerge", frozen, get_all)]
#[derive(Debug)]
pub struct PyCommand {
    /// Acceleration command, m/s² (the bicycle model clamps it to its limits).
    pub accel_mps2: f64,
    /// Front-wheel angle command, rad (reached at the bounded steering rate).
    pub steer_rad: f64,
    /// The intention being driven (e.g. `probe`, `fallback`), if the policy says.
    pub intention: Option<String>,
    /// The target gap as (follower id, leader id), if any.
    pub target: Option<(u32, u32)>,
    /// Whether this step replanned.
    pub replanned: bool,
    /// The planner's decision rows of this step's replan (dicts, as `--decisions` writes them).
    pub decisions: Py<PyAny>,
    /// The ego after one step of the scenario's bicycle model under this command.
    pub next_ego: PyEgo,
}

#[pymethods]
impl PyCommand {
    /// `(accel_mps2, steer_rad)`: the action of `MergeEnv(action="continuous")`.
    #[getter]
    fn action(&self) -> (f64, f64) {
        (self.accel_mps2, self.steer_rad)
    }

    fn __repr__(&self) -> String {
        let intention = self.intention.as_ref().map_or("None".to_string(), |i| format!("'{i}'"));
        let target = self.target.map_or("None".to_string(), |(f, l)| format!("({f}, {l})"));
        let replanned = if self.replanned { "True" } else { "False" };
        format!(
            "Command(accel_mps2={:.3}, steer_rad={:.4}, intention={intention}, target={target}, replanned={replanned})",
            self.accel_mps2, self.steer_rad
        )
    }
}
