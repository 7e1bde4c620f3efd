//! `--trace`: one CSV row per step and visible target-lane car — time, car id,
//! role (rear/other), mode, its thresholds ρ and η, the ego's offset, the car's
//! position, gap, speed, acceleration and the acceleration Rust commanded. Each
//! row is the world at `time_s` and the decision taken on it for the next step.

use super::atomic::AtomicFile;
use crate::episode::{DecisionRecord, StepObserver, StepRecord};
use crate::sumo::ids::vehicle_id;
use crate::traffic::rear_car::ThresholdSource;
use crate::world::CarId;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// One row of the trace.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TraceRow {
    /// Episode time, s.
    pub time_s: String,
    /// SUMO id of the car.
    pub car: String,
    /// `rear` (overridden from Rust) or `other` (SUMO's IDM).
    pub role: &'static str,
    /// `ignore` / `block` / `yield` for the rear car; `handback` for a former rear
    /// car still on its own IDM from Rust; `sumo` for the others.
    pub mode: &'static str,
    /// The car's reaction threshold ρ, m (empty without the threshold model).
    pub reaction_m: String,
    /// The car's yield threshold η, m.
    pub yield_m: String,
    /// Ego centre `s`, m.
    pub ego_s_m: String,
    /// Ego centre offset from the marking, m.
    pub ego_d_m: String,
    /// Car centre `s`, m.
    pub car_s_m: String,
    /// Gap to the next visible car ahead, m (empty if none).
    pub gap_ahead_m: String,
    /// Speed, m/s.
    pub speed_mps: String,
    /// Acceleration SUMO reports over the last step, m/s².
    pub accel_mps2: String,
    /// Acceleration Rust commands for the next step, m/s² (overridden cars only).
    pub commanded_accel_mps2: String,
    /// What bound the ego's acceleration for the next step (`nominal`,
    /// `car_ahead`, `lane_end_wall`, …; empty when the policy does not say).
    pub binding_limit: &'static str,
}

/// Writes the trace while the episode runs; [`TraceWriter::finish`] hands back the file to commit.
pub struct TraceWriter {
    writer: csv::Writer<AtomicFile>,
    thresholds: Option<ThresholdSource>,
    /// Each car's SUMO vehicle type, once a step has shown it.
    vtypes: BTreeMap<CarId, String>,
    error: Option<csv::Error>,
}

fn f(v: f64, decimals: usize) -> String {
    format!("{v:.decimals$}")
}

impl TraceWriter {
    /// Starts a trace at `path`; `thresholds` gives every car's ρ and η (None: IDM only).
    pub fn create(path: &Path, thresholds: Option<ThresholdSource>) -> std::io::Result<Self> {
        Ok(Self {
            writer: csv::Writer::from_writer(AtomicFile::create(path)?),
            thresholds,
            vtypes: BTreeMap::new(),
            error: None,
        })
    }

    /// Flushes the trace and hands back its file, not yet committed, or the first write error.
    pub fn finish(self) -> anyhow::Result<AtomicFile> {
        if let Some(e) = self.error {
            return Err(e.into());
        }
        Ok(self.writer.into_inner().map_err(|e| e.into_error())?)
    }
}

impl StepObserver for TraceWriter {
    fn on_step(&mut self, r: &StepRecord) {
        for c in &r.snapshot.cars {
            if let Some(t) = c.kind.as_ref().and_then(|k| k.vtype.as_ref()) {
                self.vtypes.entry(c.id).or_insert_with(|| t.clone());
            }
        }
    }

    fn on_decision(&mut self, r: &DecisionRecord) {
        if self.error.is_some() {
            return;
        }
        for (i, car) in r.visible.iter().enumerate() {
            let rear = r.traffic.rear.filter(|d| d.car == car.id);
            // A car's thresholds depend on its type when types have ranges of
            // their own: until a step has shown its type, they are left out.
            let vtype = self.vtypes.get(&car.id).map(String::as_str);
            let th = rear.map(|d| d.thresholds).or_else(|| {
                self.thresholds
                    .as_ref()
                    .filter(|s| vtype.is_some() || !s.has_vtype_ranges())
                    .map(|s| s.of(car.id, vtype))
            });
            let row = TraceRow {
                time_s: f(r.time_s, 1),
                car: vehicle_id(car.id),
                role: if rear.is_some() { "rear" } else { "other" },
                mode: match rear {
                    Some(d) => d.mode.into(),
                    None if r.traffic.handing_back.contains(&car.id) => "handback",
                    None => "sumo",
                },
                reaction_m: th.map(|t| f(t.reaction_m, 4)).unwrap_or_default(),
                yield_m: th.map(|t| f(t.yield_m, 4)).unwrap_or_default(),
                ego_s_m: f(r.ego.s_m, 3),
                ego_d_m: f(r.ego.d_m, 3),
                car_s_m: f(car.s_m, 3),
                gap_ahead_m: r
                    .visible
                    .get(i + 1)
                    .map(|l| f(l.rear_s_m() - car.front_s_m(), 3))
                    .unwrap_or_default(),
                speed_mps: f(car.speed_mps, 3),
                accel_mps2: f(car.accel_mps2, 3),
                commanded_accel_mps2: r
                    .traffic
                    .accelerations
                    .iter()
                    .find(|(i, _)| *i == car.id)
                    .map(|(_, a)| f(*a, 3))
                    .unwrap_or_default(),
                binding_limit: r.binding_limit.unwrap_or_default(),
            };
            if let Err(e) = self.writer.serialize(&row) {
                self.error = Some(e);
                return;
            }
        }
    }
}
