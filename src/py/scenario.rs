//! `densemerge.Scenario` (a loaded, validated scenario) and `densemerge.Road`
//! (its road frame and lanes, with SUMO's vehicle-frame conversions).

use super::values::{finite, PyEgo};
use super::{to_py_err, ScenarioError};
use crate::episode::EpisodeSetup;
use crate::geom::contact::EgoBody;
use crate::geom::RoadFrame;
use crate::scenario::{self, Override, Scenario};
use crate::simulator::Pose;
use crate::sumo::frame;
use crate::world::RoadInfo;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// A scenario file, loaded and validated exactly as `densemerge check` does.
#[pyclass(name = "Scenario", module = "densemerge", frozen)]
#[derive(Clone)]
pub struct PyScenario {
    pub(crate) inner: Scenario,
}

/// `overrides` (a dict of dotted scenario keys → values) as scenario overrides.
fn overrides_of(file: &std::path::Path, overrides: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<Override>> {
    let Some(dict) = overrides else {
        return Ok(Vec::new());
    };
    let json = dict.py().import("json")?;
    let mut out = Vec::new();
    for (key, value) in dict.iter() {
        let key: String = key.extract()?;
        if let Ok(x) = value.cast::<pyo3::types::PyFloat>().map(|f| f.value()) {
            if !x.is_finite() {
                return Err(ScenarioError::new_err(format!(
                    "{}: override '{key}': expected a finite number, got {x}",
                    file.display()
                )));
            }
        }
        let text: String = json
            .call_method1("dumps", (&value,))
            .and_then(|t| t.extract())
            .map_err(|e| ScenarioError::new_err(format!("{}: override '{key}': {e}", file.display())))?;
        let parsed: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| ScenarioError::new_err(format!("{}: override '{key}': {e}", file.display())))?;
        let value = toml::Value::try_from(parsed).map_err(|e| {
            ScenarioError::new_err(format!(
                "{}: override '{key}': expected a number, string, boolean, list or table ({e})",
                file.display()
            ))
        })?;
        out.push((key, value));
    }
    Ok(out)
}

#[pymethods]
impl PyScenario {
    /// Loads and validates the scenario at `path`; `overrides` sets scenario keys
    /// (dotted, as a batch spec's `[[vary]]` does: `{"traffic.gap_m": 4.8}`).
    /// Bad input raises `ScenarioError` with the command line's one-line message.
    #[staticmethod]
    #[pyo3(signature = (path, overrides = None))]
    fn load(path: PathBuf, overrides: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let overrides = overrides_of(&path, overrides)?;
        scenario::load_with(&path, &overrides)
            .map(|inner| Self { inner })
            .map_err(|e| ScenarioError::new_err(e.to_string().replace('\n', " ")))
    }

    /// The scenario file.
    #[getter]
    fn file(&self) -> PathBuf {
        self.inner.file().to_path_buf()
    }

    /// The scenario's name (as in rows).
    #[getter]
    fn name(&self) -> String {
        self.inner.name().to_string()
    }

    /// Its default seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.seed()
    }

    /// Its policy (`game-tree`, `gap-acceptance`, `sumo-lc2013`, `sumo-sl2015`).
    #[getter]
    fn policy(&self) -> String {
        self.inner.policy().to_string()
    }

    /// The planner's search depth.
    #[getter]
    fn depth(&self) -> u32 {
        self.inner.depth()
    }

    /// Simulation step, s.
    #[getter]
    fn step_s(&self) -> f64 {
        self.inner.step_s()
    }

    /// Episode timeout, s.
    #[getter]
    fn timeout_s(&self) -> f64 {
        self.inner.timeout_s()
    }

    /// Sensing range along the road, m.
    #[getter]
    fn sensing_range_m(&self) -> f64 {
        self.inner.sensing_range_m()
    }

    /// Names of the planner's ego intentions, in order (the discrete actions of
    /// `MergeEnv(action="intention")`, before `fallback`).
    #[getter]
    fn intentions(&self) -> Vec<String> {
        self.inner.planner().intentions.iter().map(|i| i.name.clone()).collect()
    }

    /// The ego's bicycle limits: `max_accel_mps2`, `max_brake_mps2` (positive),
    /// `max_steer_rad`, `max_steer_rate_radps`, `max_speed_mps`.
    #[getter]
    fn ego_limits(&self) -> std::collections::BTreeMap<&'static str, f64> {
        let b = &self.inner.ego().bicycle;
        [
            ("max_accel_mps2", b.max_accel_mps2),
            ("max_brake_mps2", b.max_brake_mps2),
            ("max_steer_rad", b.max_steer_rad),
            ("max_steer_rate_radps", b.max_steer_rate_radps),
            ("max_speed_mps", b.max_speed_mps),
        ]
        .into_iter()
        .collect()
    }

    /// The road frame and lanes of the merge.
    fn road(&self) -> PyRoad {
        PyRoad::of(&self.inner)
    }

    /// The ego at the episode's start, as densemerge places it.
    fn ego_start(&self) -> PyEgo {
        EpisodeSetup::ego_state(&EpisodeSetup::from_scenario(&self.inner).ego_start).into()
    }

    /// For a SUMO loop of your own: writes the episode's route file for `seed`
    /// (default: the scenario's) into the existing folder `folder` and returns
    /// SUMO's command line, for `traci.start(...)` or `libsumo.start(...)`. The
    /// ego is the vehicle `ego`; every car of the queue is in from t = 0.
    #[pyo3(signature = (folder, seed = None))]
    fn sumo_command(&self, py: Python<'_>, folder: PathBuf, seed: Option<u64>) -> PyResult<Vec<String>> {
        let seed = seed.unwrap_or(self.inner.seed());
        let sc = &self.inner;
        py.detach(|| crate::runner::sumo_command(sc, seed, &folder))
            .map_err(|e| to_py_err(crate::bad_input::sim_error_in(sc.file(), e)))
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?}, policy={:?}, depth={}, seed={})",
            self.inner.file().display().to_string(),
            self.inner.policy().to_string(),
            self.inner.depth(),
            self.inner.seed()
        )
    }
}

/// The road frame `(s, d)` of a scenario's merge and its lanes, with the
/// conversions to SUMO's world frame and vehicle frame (front bumper,
/// navigation degrees: clockwise from north).
#[pyclass(name = "Road", module = "densemerge", frozen)]
#[derive(Clone)]
pub struct PyRoad {
    frame: RoadFrame,
    info: RoadInfo,
    ego_length_m: f64,
    ego_width_m: f64,
    sensing_range_m: f64,
}

impl PyRoad {
    pub(crate) fn of(sc: &Scenario) -> Self {
        let setup = EpisodeSetup::from_scenario(sc);
        Self {
            frame: setup.frame,
            info: setup.road,
            ego_length_m: setup.ego_length_m,
            ego_width_m: setup.ego_width_m,
            sensing_range_m: setup.sensing_range_m,
        }
    }
}

#[pymethods]
impl PyRoad {
    /// Centre offset of the ego lane, m (negative).
    #[getter]
    fn ego_lane_d_m(&self) -> f64 {
        self.info.ego_lane_d_m
    }

    /// Centre offset of the target lane, m (positive).
    #[getter]
    fn target_lane_d_m(&self) -> f64 {
        self.info.target_lane_d_m
    }

    /// Where the ego lane ends, m along the road.
    #[getter]
    fn ego_lane_end_s_m(&self) -> f64 {
        self.info.ego_lane_end_s_m
    }

    /// The traffic's speed, m/s.
    #[getter]
    fn traffic_speed_mps(&self) -> f64 {
        self.info.traffic_speed_mps
    }

    /// The ego's sensing range along the road, m.
    #[getter]
    fn sensing_range_m(&self) -> f64 {
        self.sensing_range_m
    }

    /// The ego's length, m.
    #[getter]
    fn ego_length_m(&self) -> f64 {
        self.ego_length_m
    }

    /// The ego's width, m.
    #[getter]
    fn ego_width_m(&self) -> f64 {
        self.ego_width_m
    }

    /// `(s, d)` of the world point `(x, y)`, m.
    fn to_road(&self, x_m: f64, y_m: f64) -> PyResult<(f64, f64)> {
        finite_args("to_road", &[("x_m", x_m), ("y_m", y_m)])?;
        Ok(self.frame.to_road(x_m, y_m))
    }

    /// `(x, y)` of the road point `(s, d)`, m.
    fn to_world(&self, s_m: f64, d_m: f64) -> PyResult<(f64, f64)> {
        finite_args("to_world", &[("s_m", s_m), ("d_m", d_m)])?;
        Ok(self.frame.to_world(s_m, d_m))
    }

    /// The heading relative to the road at `s` of a world heading (rad, counter-clockwise from +x).
    fn heading_to_road(&self, s_m: f64, world_rad: f64) -> PyResult<f64> {
        finite_args("heading_to_road", &[("s_m", s_m), ("world_rad", world_rad)])?;
        Ok(self.frame.heading_to_road(s_m, world_rad))
    }

    /// The world heading (rad, counter-clockwise from +x) of a heading relative to the road at `s`.
    fn heading_to_world(&self, s_m: f64, relative_rad: f64) -> PyResult<f64> {
        finite_args("heading_to_world", &[("s_m", s_m), ("relative_rad", relative_rad)])?;
        Ok(self.frame.heading_to_world(s_m, relative_rad))
    }

    /// Whether a car whose centre is `d_m` from the marking is on the target lane.
    fn on_target_lane(&self, d_m: f64) -> PyResult<bool> {
        finite_args("on_target_lane", &[("d_m", d_m)])?;
        Ok(d_m > 0.0 && d_m < 2.0 * self.info.target_lane_d_m)
    }

    /// Whether the ego's whole body is beyond the marking (what densemerge counts as merged).
    fn merged(&self, ego: PyEgo) -> bool {
        EgoBody::new(ego.s_m, ego.d_m, ego.heading_rad, self.ego_length_m, self.ego_width_m).beyond_marking()
    }

    /// SUMO's `(x, y, angle_deg)` for the ego: its front-bumper point and
    /// navigation degrees, as `traci.vehicle.moveToXY` takes them.
    fn ego_to_sumo(&self, ego: PyEgo) -> (f64, f64, f64) {
        let (x, y) = self.frame.to_world(ego.s_m, ego.d_m);
        let pose = Pose {
            x_m: x,
            y_m: y,
            heading_rad: self.frame.heading_to_world(ego.s_m, ego.heading_rad),
        };
        frame::to_sumo(&pose, self.ego_length_m)
    }

    /// `(s, d, heading_rad)` of a vehicle `length_m` long that SUMO reports at
    /// front-bumper point `(x, y)` with navigation angle `angle_deg`.
    fn sumo_to_road(&self, x_m: f64, y_m: f64, angle_deg: f64, length_m: f64) -> PyResult<(f64, f64, f64)> {
        finite_args(
            "sumo_to_road",
            &[
                ("x_m", x_m),
                ("y_m", y_m),
                ("angle_deg", angle_deg),
                ("length_m", length_m),
            ],
        )?;
        let pose = frame::from_sumo(x_m, y_m, angle_deg, length_m);
        let (s, d) = self.frame.to_road(pose.x_m, pose.y_m);
        Ok((s, d, self.frame.heading_to_road(s, pose.heading_rad)))
    }

    fn __repr__(&self) -> String {
        format!(
            "Road(ego_lane_d_m={}, target_lane_d_m={}, ego_lane_end_s_m={})",
            self.info.ego_lane_d_m, self.info.target_lane_d_m, self.info.ego_lane_end_s_m
        )
    }
}

/// Every argument of `Road.method` is finite, else a `ValueError` naming it.
fn finite_args(method: &str, args: &[(&str, f64)]) -> PyResult<()> {
    args.iter()
        .try_for_each(|&(name, v)| finite(&format!("Road.{method}"), name, v))
}
