//! sumo-gui as a viewer of an episode: a window on the merge, the view
//! tracking the ego at a zoom that shows a few cars either side, cars coloured
//! by their role ([`crate::palette`]), the planner's intention as a label over
//! its target gap, the outcome at the end, and screenshots every N steps.
//! Only traci calls that change what is drawn; the simulation is untouched.

use super::ids::{vehicle_id, EGO_ID};
use crate::palette::{self, Rgb};
use crate::simulator::Annotations;
use crate::world::CarId;
use pyo3::prelude::*;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// How sumo-gui shows an episode.
#[derive(Debug, Clone, PartialEq)]
pub struct GuiOptions {
    /// Delay per step, ms (`None`: the step length, real time).
    pub delay_ms: Option<f64>,
    /// Close the window at the end (else it stays open until the user closes it).
    pub close_at_end: bool,
    /// Folder for screenshots, and every how many steps one is taken.
    pub screenshots: Option<(PathBuf, u32)>,
    /// Length of road the view shows across, m.
    pub view_width_m: f64,
}

impl Default for GuiOptions {
    fn default() -> Self {
        Self {
            delay_ms: None,
            close_at_end: false,
            screenshots: None,
            view_width_m: 70.0,
        }
    }
}

/// The view settings densemerge loads into sumo-gui (also in `sumo_nets/`).
pub const VIEW_SETTINGS: &str = include_str!("../../sumo_nets/densemerge.view.xml");

/// The scheme of [`VIEW_SETTINGS`].
const SCHEME: &str = "densemerge";
/// sumo-gui's view.
const VIEW: &str = "View #0";
/// The POI that labels the planner's target gap.
const PLAN_POI: &str = "densemerge-plan";

/// The traci functions the viewer calls, looked up once.
pub(crate) struct GuiView {
    opts: GuiOptions,
    set_color: Py<PyAny>,
    screenshot: Py<PyAny>,
    poi_add: Py<PyAny>,
    poi_set_position: Py<PyAny>,
    poi_set_type: Py<PyAny>,
    /// The colour each car has been given (cars absent here are neutral).
    colours: BTreeMap<CarId, Rgb>,
    plan_shown: bool,
    steps: u64,
}

fn rgba((r, g, b): Rgb) -> (u8, u8, u8, u8) {
    (r, g, b, 255)
}

impl GuiView {
    /// Looks the functions up in `traci`, tracks the ego and zooms onto it.
    pub(crate) fn start(traci: &Bound<'_, PyModule>, opts: GuiOptions) -> PyResult<Self> {
        let get = |domain: &str, f: &str| -> PyResult<Py<PyAny>> { Ok(traci.getattr(domain)?.getattr(f)?.unbind()) };
        let gui = traci.getattr("gui")?;
        gui.getattr("setSchema")?.call1((VIEW, SCHEME))?;
        gui.getattr("trackVehicle")?.call1((VIEW, EGO_ID))?;
        // Zoom so that the view spans about `view_width_m` of road, whatever the network's size.
        let ((x0, _), (x1, _)): ((f64, f64), (f64, f64)) = gui.getattr("getBoundary")?.call1((VIEW,))?.extract()?;
        let zoom: f64 = gui.getattr("getZoom")?.call1((VIEW,))?.extract()?;
        if x1 > x0 && opts.view_width_m > 0.0 {
            gui.getattr("setZoom")?
                .call1((VIEW, zoom * (x1 - x0) / opts.view_width_m))?;
        }
        get("vehicle", "setColor")?.call1(traci.py(), (EGO_ID, rgba(palette::EGO)))?;
        Ok(Self {
            set_color: get("vehicle", "setColor")?,
            screenshot: get("gui", "screenshot")?,
            poi_add: get("poi", "add")?,
            poi_set_position: get("poi", "setPosition")?,
            poi_set_type: get("poi", "setType")?,
            opts,
            colours: BTreeMap::new(),
            plan_shown: false,
            steps: 0,
        })
    }

    /// The colour of each car with a role this step.
    fn roles(a: &Annotations) -> BTreeMap<CarId, Rgb> {
        let mut roles = BTreeMap::new();
        if let Some((follower, leader)) = a.plan.as_ref().and_then(|p| p.target) {
            roles.insert(follower, palette::TARGET_FOLLOWER);
            roles.insert(leader, palette::TARGET_LEADER);
        }
        for &car in &a.handing_back {
            roles.insert(car, palette::HANDBACK);
        }
        if let Some((car, mode)) = a.rear {
            roles.insert(car, palette::mode(mode));
        }
        roles
    }

    /// Shows this step's annotations; `positions` are the cars' world centres.
    pub(crate) fn show(
        &mut self,
        py: Python<'_>,
        a: &Annotations,
        positions: &BTreeMap<CarId, (f64, f64)>,
    ) -> PyResult<()> {
        let roles = Self::roles(a);
        for (&car, &colour) in &roles {
            if self.colours.get(&car) != Some(&colour) && positions.contains_key(&car) {
                self.set_color.call1(py, (vehicle_id(car), rgba(colour)))?;
                self.colours.insert(car, colour);
            }
        }
        let stale: Vec<CarId> = self
            .colours
            .keys()
            .filter(|c| !roles.contains_key(c))
            .copied()
            .collect();
        for car in stale {
            self.colours.remove(&car);
            if positions.contains_key(&car) {
                self.set_color.call1(py, (vehicle_id(car), rgba(palette::NEUTRAL)))?;
            }
        }
        let Some(plan) = &a.plan else {
            return Ok(());
        };
        if let Some((f_id, l_id)) = plan.target {
            if let (Some(f), Some(l)) = (positions.get(&f_id), positions.get(&l_id)) {
                let (x, y) = ((f.0 + l.0) / 2.0, (f.1 + l.1) / 2.0);
                let label = format!("{}: gap {}/{}", plan.intention, vehicle_id(f_id), vehicle_id(l_id));
                self.label(py, x, y, &label)?;
            }
        }
        Ok(())
    }

    /// Puts the planner's label at (`x`, `y`).
    fn label(&mut self, py: Python<'_>, x: f64, y: f64, text: &str) -> PyResult<()> {
        if self.plan_shown {
            self.poi_set_position.call1(py, (PLAN_POI, x, y))?;
            self.poi_set_type.call1(py, (PLAN_POI, text))?;
        } else {
            self.poi_add
                .call1(py, (PLAN_POI, x, y, (255, 255, 255, 255), text, 10, "", 1.5, 1.5))?;
            self.plan_shown = true;
        }
        Ok(())
    }

    /// After each step: a screenshot every N steps, if asked for.
    pub(crate) fn after_step(&mut self, py: Python<'_>) -> PyResult<()> {
        self.steps += 1;
        if let Some((dir, every)) = &self.opts.screenshots {
            if self.steps % u64::from((*every).max(1)) == 0 {
                let file = dir.join(format!("step-{:05}.png", self.steps));
                self.screenshot.call1(py, (VIEW, file.to_string_lossy().into_owned()))?;
            }
        }
        Ok(())
    }

    /// The episode's outcome as a label at the ego's world position.
    pub(crate) fn outcome(&mut self, py: Python<'_>, at: (f64, f64), text: &str) -> PyResult<()> {
        self.label(py, at.0, at.1, text)
    }
}
