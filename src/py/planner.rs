//! `densemerge.Planner`: the scenario's own Rust policy (the game-tree planner,
//! or gap acceptance) in a loop of the user's: given the ego and the cars in
//! the road frame, the command for the next step.

use super::scenario::PyScenario;
use super::to_py_value;
use super::values::{PyCar, PyCommand, PyEgo};
use super::ScenarioError;
use crate::episode::EpisodeSetup;
use crate::policy::EgoPolicy;
use crate::report::decisions::SharedRows;
use crate::runner::make_policy_logging;
use crate::world::{CarState, WorldView};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The scenario's policy, stepped by the caller.
#[pyclass(name = "Planner", module = "densemerge", unsendable)]
pub struct PyPlanner {
    policy: Box<dyn EgoPolicy>,
    rows: SharedRows,
    setup: EpisodeSetup,
}

#[pymethods]
impl PyPlanner {
    /// The policy of `scenario` (`game-tree` or `gap-acceptance`; SUMO's own
    /// lane-change models have no Rust policy to step).
    #[new]
    fn new(scenario: &PyScenario) -> PyResult<Self> {
        let sc = &scenario.inner;
        let rows = SharedRows::default();
        let policy = make_policy_logging(sc, Box::new(rows.clone())).ok_or_else(|| {
            ScenarioError::new_err(format!(
                "{}: policy: expected \"game-tree\" or \"gap-acceptance\" for a Planner (\"{}\" is SUMO's own model)",
                sc.file().display(),
                sc.policy()
            ))
        })?;
        Ok(Self {
            policy,
            rows,
            setup: EpisodeSetup::from_scenario(sc),
        })
    }

    /// The command for the step after `time_s` (s, from the episode start; call
    /// once per simulation step of the scenario's `step_s`), given the `ego`
    /// and the traffic `cars` in the road frame. Cars off the target lane or
    /// beyond the sensing range are left out, as densemerge's loop does.
    fn step(&mut self, py: Python<'_>, time_s: f64, ego: PyEgo, cars: Vec<PyCar>) -> PyResult<PyCommand> {
        if !time_s.is_finite() {
            return Err(PyValueError::new_err(format!(
                "time_s: expected a finite number, got {time_s}"
            )));
        }
        let mut cars: Vec<CarState> = cars.into_iter().map(CarState::from).collect();
        cars.sort_by(|a, b| a.s_m.total_cmp(&b.s_m).then(a.id.cmp(&b.id)));
        let seen = self.setup.sensed(ego.s_m, &cars);
        let view = WorldView {
            time_s,
            ego: ego.into(),
            ego_length_m: self.setup.ego_length_m,
            ego_width_m: self.setup.ego_width_m,
            cars: &seen,
            road: self.setup.road,
        };
        let before = self.rows.0.borrow().len();
        let input = self.policy.act(&view);
        let decisions = to_py_value(py, &self.rows.0.borrow()[before..].to_vec())?;
        self.rows.0.borrow_mut().clear();
        let state = EpisodeSetup::bicycle_state(&ego.into());
        let next = self.setup.bike.step(&state, input, self.setup.step_s);
        let status = self.policy.status();
        Ok(PyCommand {
            accel_mps2: input.accel_mps2,
            steer_rad: input.steer_rad,
            intention: status.as_ref().map(|s| s.intention.clone()),
            target: status.and_then(|s| s.target).map(|(f, l)| (f.0, l.0)),
            replanned: self.policy.replanned(),
            decisions,
            next_ego: EpisodeSetup::ego_state(&next).into(),
        })
    }
}
