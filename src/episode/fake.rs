//! A scripted [`Simulator`] for unit tests of the episode loop, no SUMO: a
//! straight road whose world frame is the road frame (`x = s`, `y = d`),
//! target-lane cars at constant speed unless Rust sets their acceleration, an
//! ego placed by Rust (or driven straight on when the simulator drives it),
//! and collisions reported at scripted steps.

use super::EpisodeSetup;
use crate::geom::RoadFrame;
use crate::simulator::{CarSnapshot, Commands, Pose, SimError, Simulator, Vehicle, WorldSnapshot};
use crate::test_support::road;
use crate::traffic::CarKind;
use crate::vehicle::bicycle::{BicycleParams, BicycleState};
use crate::world::CarId;
use std::collections::BTreeMap;
use std::sync::Arc;

/// A car of the scripted world: centre `s`, m, and speed, m/s, on the target
/// lane's centre (or `lane_shift_m` beside it), 4.8 m × 1.9 m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FakeCar {
    pub id: CarId,
    pub s_m: f64,
    pub speed_mps: f64,
    /// Lateral shift from the target lane's centre, m (another lane: ± a lane width).
    pub lane_shift_m: f64,
}

impl FakeCar {
    fn snapshot(&self, accel_mps2: f64) -> CarSnapshot {
        let model = crate::test_support::car_at(0, 0.0);
        CarSnapshot {
            id: self.id,
            pose: Pose {
                x_m: self.s_m,
                y_m: road().target_lane_d_m + self.lane_shift_m,
                heading_rad: 0.0,
            },
            speed_mps: self.speed_mps,
            accel_mps2,
            length_m: model.length_m,
            width_m: model.width_m,
            kind: None,
        }
    }
}

/// The scripted simulator.
#[derive(Debug, Clone, Default)]
pub struct FakeSimulator {
    pub step_s: f64,
    pub steps: u64,
    pub ego: Option<Pose>,
    pub ego_speed_mps: f64,
    pub cars: Vec<FakeCar>,
    /// Accelerations Rust has set, by car (held until released).
    pub overridden: BTreeMap<CarId, f64>,
    /// Collisions to report after the given step.
    pub collisions_after: Vec<(u64, Vehicle, Vehicle)>,
    /// Every command received, in order.
    pub received: Vec<Commands>,
    /// What the simulator says each car is (reported in every snapshot).
    pub kinds: BTreeMap<CarId, Arc<CarKind>>,
    /// Ending the simulation fails (as a simulator whose outputs cannot be flushed).
    pub fail_end: bool,
}

impl FakeSimulator {
    /// An ego at `ego_s_m` on the ego lane's centre at `speed_mps`, and `cars` on the target lane.
    pub fn new(setup: &EpisodeSetup, cars: Vec<FakeCar>) -> Self {
        Self {
            step_s: setup.step_s,
            ego: Some(setup.world_pose(&setup.ego_start)),
            ego_speed_mps: setup.ego_start.speed_mps,
            cars,
            ..Self::default()
        }
    }
}

impl Simulator for FakeSimulator {
    fn observe(&mut self) -> Result<WorldSnapshot, SimError> {
        let after = self.steps;
        Ok(WorldSnapshot {
            time_s: self.steps as f64 * self.step_s,
            ego: self.ego,
            ego_speed_mps: self.ego_speed_mps,
            cars: self
                .cars
                .iter()
                .map(|c| CarSnapshot {
                    kind: self.kinds.get(&c.id).cloned(),
                    ..c.snapshot(self.overridden.get(&c.id).copied().unwrap_or(0.0))
                })
                .collect(),
            reported_collisions: self
                .collisions_after
                .iter()
                .filter(|(k, _, _)| *k == after)
                .map(|(_, a, b)| (a.clone(), b.clone()))
                .collect(),
        })
    }

    fn apply(&mut self, commands: &Commands) -> Result<(), SimError> {
        if let Some(p) = commands.ego {
            self.ego = Some(p.pose);
            self.ego_speed_mps = p.speed_mps;
        } else if let Some(pose) = &mut self.ego {
            pose.x_m += self.ego_speed_mps * self.step_s;
        }
        for car in &commands.car_releases {
            self.overridden.remove(car);
        }
        self.overridden.extend(commands.car_accelerations.iter().copied());
        for ins in &commands.insertions {
            self.cars.push(FakeCar {
                id: ins.id,
                s_m: ins.front_s_m - crate::test_support::car_at(0, 0.0).length_m / 2.0,
                speed_mps: ins.speed_mps,
                ..FakeCar::default()
            });
        }
        self.received.push(commands.clone());
        Ok(())
    }

    fn car(&mut self, id: CarId) -> Result<Option<CarSnapshot>, SimError> {
        Ok(self.cars.iter().find(|c| c.id == id).map(|c| c.snapshot(0.0)))
    }

    fn step(&mut self) -> Result<(), SimError> {
        for c in &mut self.cars {
            let a = self.overridden.get(&c.id).copied().unwrap_or(0.0);
            let v = (c.speed_mps + a * self.step_s).max(0.0);
            c.s_m += 0.5 * (c.speed_mps + v) * self.step_s;
            c.speed_mps = v;
        }
        self.steps += 1;
        Ok(())
    }

    fn end(&mut self) -> Result<(), SimError> {
        if self.fail_end {
            return Err(SimError::command("flush the outputs", None));
        }
        Ok(())
    }
}

/// The setup of a scripted episode on [`road`]: a straight frame along the
/// target lane's centre, the ego in its lane's centre at `ego_s_m` and 5 m/s,
/// 4.8 m × 1.9 m bodies, 0.1 s steps, `timeout_s`.
pub fn setup(ego_s_m: f64, timeout_s: f64) -> EpisodeSetup {
    let r = road();
    let frame = RoadFrame::new(
        vec![(-1000.0, r.target_lane_d_m), (1000.0, r.target_lane_d_m)],
        1000.0,
        true,
        3.7,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    EpisodeSetup {
        step_s: 0.1,
        timeout_s,
        sensing_range_m: 50.0,
        frame,
        bike: BicycleParams::default(),
        ego_length_m: 4.8,
        ego_width_m: 1.9,
        ego_start: BicycleState {
            x_m: ego_s_m,
            y_m: r.ego_lane_d_m,
            heading_rad: 0.0,
            speed_mps: 5.0,
            steer_rad: 0.0,
        },
        car_length_m: 4.8,
        road: r,
        leader_speed: None,
        feed: None,
        reference_speed_mps: Some(r.traffic_speed_mps),
        approach: None,
        road_area: super::RoadArea {
            ego_lane_s_m: (-1000.0, r.ego_lane_end_s_m),
            ego_lane_width_m: 3.7,
            target_s_m: (-1000.0, 1000.0),
            target_lane_width_m: 3.7,
        },
    }
}

/// A collision in which car `car` hit the ego.
pub fn ego_hit_by(car: CarId) -> (Vehicle, Vehicle) {
    (Vehicle::Car(car), Vehicle::Ego)
}
