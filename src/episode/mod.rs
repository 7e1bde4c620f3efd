//! The step loop of one episode over a [`Simulator`]: observe, let the policy
//! act, integrate the ego in Rust, place it into the simulator, step; then check
//! contact (own oriented boxes, authoritative), merge and timeout.
//!
//! Tick order per step `k` (state at `t_k` → `t_{k+1}`): observe → policy →
//! bicycle integration → commands → simulator step → checks on `t_{k+1}`.

mod outcome;

pub use outcome::Outcome;

use crate::geom::{OrientedBox, RoadFrame};
use crate::policy::EgoPolicy;
use crate::scenario::Scenario;
use crate::simulator::{Commands, EgoPlacement, Pose, SimError, Simulator, WorldSnapshot};
use crate::traffic::rear_car::{TrafficModel, TrafficStep};
use crate::vehicle::bicycle::{BicycleParams, BicycleState};
use crate::world::{CarState, EgoState, RoadInfo, WorldView};
use std::collections::BTreeSet;
use std::time::Instant;

/// Everything the loop needs, taken from a scenario.
#[derive(Debug, Clone)]
pub struct EpisodeSetup {
    /// Step, s.
    pub step_s: f64,
    /// Timeout, s.
    pub timeout_s: f64,
    /// Sensing range along `s`, m.
    pub sensing_range_m: f64,
    /// Road frame.
    pub frame: RoadFrame,
    /// Ego bicycle limits.
    pub bike: BicycleParams,
    /// Ego length, m.
    pub ego_length_m: f64,
    /// Ego width, m.
    pub ego_width_m: f64,
    /// Ego state at t = 0 (road frame as a Cartesian frame: x = s, y = d).
    pub ego_start: BicycleState,
    /// Traffic car length, m.
    pub car_length_m: f64,
    /// Traffic car width, m.
    pub car_width_m: f64,
    /// Road facts given to the policy.
    pub road: RoadInfo,
}

impl EpisodeSetup {
    /// The setup of `scenario`'s episode.
    pub fn from_scenario(sc: &Scenario) -> Self {
        let net = &sc.network;
        let half_ego_lane = net.ego_lane.width_m / 2.0;
        let half_target = net.target_lane().width_m / 2.0;
        Self {
            step_s: sc.step_s,
            timeout_s: sc.timeout_s,
            sensing_range_m: sc.sensing_range_m,
            frame: net.frame.clone(),
            bike: sc.ego.bicycle(),
            ego_length_m: sc.ego.length_m,
            ego_width_m: sc.ego.width_m,
            ego_start: BicycleState {
                x_m: net.ego_lane_start_s_m + sc.ego.start_offset_m + sc.ego.length_m / 2.0,
                y_m: -half_ego_lane,
                heading_rad: 0.0,
                speed_mps: sc.traffic.speed_mps,
                steer_rad: 0.0,
            },
            car_length_m: sc.traffic.car_length_m,
            car_width_m: sc.traffic.car_width_m,
            road: RoadInfo {
                ego_lane_d_m: -half_ego_lane,
                target_lane_d_m: half_target,
                ego_lane_end_s_m: net.ego_lane_end_s_m,
                traffic_speed_mps: sc.traffic.speed_mps,
            },
        }
    }

    /// World pose of a road-frame bicycle state.
    pub fn world_pose(&self, st: &BicycleState) -> Pose {
        let (x, y) = self.frame.to_world(st.x_m, st.y_m);
        Pose {
            x_m: x,
            y_m: y,
            heading_rad: self.frame.heading_to_world(st.x_m, st.heading_rad),
        }
    }

    /// The ego as the simulator reports it, in the road frame (steering unknown: 0).
    pub fn ego_from_snapshot(&self, snap: &WorldSnapshot) -> Option<BicycleState> {
        let pose = snap.ego?;
        let (s, d) = self.frame.to_road(pose.x_m, pose.y_m);
        Some(BicycleState {
            x_m: s,
            y_m: d,
            heading_rad: self.frame.heading_to_road(s, pose.heading_rad),
            speed_mps: snap.ego_speed_mps,
            steer_rad: 0.0,
        })
    }

    fn ego_state(st: &BicycleState) -> EgoState {
        EgoState {
            s_m: st.x_m,
            d_m: st.y_m,
            heading_rad: st.heading_rad,
            speed_mps: st.speed_mps,
            steer_rad: st.steer_rad,
        }
    }

    /// Every reported car in the road frame, sorted by `s`.
    pub fn cars_in_road_frame(&self, snap: &WorldSnapshot) -> Vec<CarState> {
        let mut cars: Vec<CarState> = snap
            .cars
            .iter()
            .map(|c| {
                let (s, d) = self.frame.to_road(c.pose.x_m, c.pose.y_m);
                CarState {
                    id: c.id,
                    s_m: s,
                    d_m: d,
                    speed_mps: c.speed_mps,
                    accel_mps2: c.accel_mps2,
                    length_m: self.car_length_m,
                    width_m: self.car_width_m,
                }
            })
            .collect();
        cars.sort_by(|a, b| a.s_m.total_cmp(&b.s_m).then(a.id.cmp(&b.id)));
        cars
    }
}

/// Wall-clock cost of each part of every step, µs.
#[derive(Debug, Clone, Default)]
pub struct StepTimings {
    /// `Simulator::step`.
    pub sim_step_us: Vec<f64>,
    /// `Simulator::observe`.
    pub observe_us: Vec<f64>,
    /// Rust control: frame conversion, policy, integration, commands, checks.
    pub control_us: Vec<f64>,
}

/// Median of `v` (0 when empty).
pub fn median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        (s[n / 2 - 1] + s[n / 2]) / 2.0
    }
}

/// The result of one episode.
#[derive(Debug, Clone)]
pub struct EpisodeResult {
    /// How it ended.
    pub outcome: Outcome,
    /// Merge time from the episode start, s (merged episodes only).
    pub merge_time_s: Option<f64>,
    /// Smallest box distance between the ego and any car, m.
    pub min_distance_m: f64,
    /// Cars (or the lane end) the own check found in contact.
    pub collisions_own: u32,
    /// Distinct collisions involving the ego that the simulator reported.
    pub collisions_sim: u32,
    /// Steps simulated.
    pub sim_steps: u64,
    /// Where the time went.
    pub timings: StepTimings,
}

/// What happened in one step, for observers (traces, tests).
#[derive(Debug, Clone, Copy)]
pub struct StepRecord<'a> {
    /// Episode time after the step, s.
    pub time_s: f64,
    /// The ego as Rust integrated it.
    pub ego: EgoState,
    /// The ego's world pose as Rust placed it.
    pub ego_pose: Pose,
    /// The ego's world pose as the simulator reports it.
    pub ego_reported: Option<Pose>,
    /// Observed cars in the road frame, sorted by `s`.
    pub cars: &'a [CarState],
    /// The raw snapshot.
    pub snapshot: &'a WorldSnapshot,
}

/// What was decided at the start of a step, from the world at `time_s`.
#[derive(Debug, Clone, Copy)]
pub struct DecisionRecord<'a> {
    /// Episode time of the observation the decisions were made on, s.
    pub time_s: f64,
    /// The ego then.
    pub ego: EgoState,
    /// The cars the ego could see then, sorted by `s`.
    pub visible: &'a [CarState],
    /// The traffic model's overrides for the coming step.
    pub traffic: &'a TrafficStep,
}

/// Receives every step; `()` ignores them.
pub trait StepObserver {
    /// Called before each step, once the policy and the traffic model have decided.
    fn on_decision(&mut self, _record: &DecisionRecord) {}
    /// Called after each step's checks.
    fn on_step(&mut self, _record: &StepRecord) {}
}

impl StepObserver for () {}

/// Who drives the ego.
pub enum EgoDriver<'a> {
    /// A Rust policy; the ego is integrated in Rust and placed into the simulator.
    Rust(&'a mut dyn EgoPolicy),
    /// The simulator's own models; Rust only observes the ego.
    Simulator,
}

fn lost_ego() -> SimError {
    SimError::Command("the simulator no longer has the ego".into())
}

/// Runs one episode to its outcome.
pub fn run_episode(
    sim: &mut dyn Simulator,
    mut driver: EgoDriver,
    traffic: &mut dyn TrafficModel,
    setup: &EpisodeSetup,
    observer: &mut dyn StepObserver,
) -> Result<EpisodeResult, SimError> {
    let mut ego = setup.ego_start;
    let mut timings = StepTimings::default();
    let mut min_distance = f64::INFINITY;
    let mut sim_pairs: BTreeSet<(String, String)> = BTreeSet::new();
    let mut steps: u64 = 0;
    let max_steps = (setup.timeout_s / setup.step_s).round() as u64;
    let mut snapshot = sim.observe()?;
    let mut cars = setup.cars_in_road_frame(&snapshot);
    if let EgoDriver::Simulator = driver {
        ego = setup.ego_from_snapshot(&snapshot).ok_or_else(lost_ego)?;
    }
    loop {
        let t0 = Instant::now();
        // `cars` is the road-frame view of `snapshot`, carried over from the last step.
        let visible: Vec<CarState> = cars
            .iter()
            .filter(|c| (c.s_m - ego.x_m).abs() <= setup.sensing_range_m)
            .copied()
            .collect();
        let view = WorldView {
            time_s: steps as f64 * setup.step_s,
            ego: EpisodeSetup::ego_state(&ego),
            ego_length_m: setup.ego_length_m,
            ego_width_m: setup.ego_width_m,
            cars: &visible,
            road: setup.road,
        };
        let input = match &mut driver {
            EgoDriver::Rust(policy) => Some(policy.act(&view)),
            EgoDriver::Simulator => None,
        };
        let decided = traffic.control(&view.ego, setup.ego_length_m, setup.ego_width_m, &visible, setup.step_s);
        observer.on_decision(&DecisionRecord {
            time_s: view.time_s,
            ego: view.ego,
            visible: &visible,
            traffic: &decided,
        });
        let placement = input.map(|input| {
            ego = setup.bike.step(&ego, input, setup.step_s);
            EgoPlacement {
                pose: setup.world_pose(&ego),
                speed_mps: ego.speed_mps,
            }
        });
        sim.apply(&Commands {
            ego: placement,
            car_accelerations: decided.accelerations,
            car_releases: decided.releases,
        })?;
        let t1 = Instant::now();
        sim.step()?;
        let t2 = Instant::now();
        snapshot = sim.observe()?;
        if placement.is_none() {
            ego = setup.ego_from_snapshot(&snapshot).ok_or_else(lost_ego)?;
        }
        let ego_pose = placement.map_or_else(|| setup.world_pose(&ego), |p| p.pose);
        let t3 = Instant::now();
        steps += 1;
        let time_s = steps as f64 * setup.step_s;

        cars = setup.cars_in_road_frame(&snapshot);
        let ego_box = OrientedBox {
            x_m: ego.x_m,
            y_m: ego.y_m,
            heading_rad: ego.heading_rad,
            length_m: setup.ego_length_m,
            width_m: setup.ego_width_m,
        };
        let mut contacts = 0u32;
        for c in &cars {
            let b = OrientedBox {
                x_m: c.s_m,
                y_m: c.d_m,
                heading_rad: 0.0,
                length_m: c.length_m,
                width_m: c.width_m,
            };
            let dist = ego_box.distance(&b);
            min_distance = min_distance.min(dist);
            if dist == 0.0 {
                contacts += 1;
            }
        }
        let corners = ego_box.corners();
        let past_lane_end = corners.iter().any(|&(s, d)| s > setup.road.ego_lane_end_s_m && d < 0.0);
        if past_lane_end {
            contacts += 1;
        }
        for (a, b) in &snapshot.reported_collisions {
            if a == "ego" || b == "ego" {
                sim_pairs.insert((a.clone(), b.clone()));
            }
        }
        let merged = corners.iter().all(|&(_, d)| d >= 0.0);
        observer.on_step(&StepRecord {
            time_s,
            ego: EpisodeSetup::ego_state(&ego),
            ego_pose,
            ego_reported: snapshot.ego,
            cars: &cars,
            snapshot: &snapshot,
        });
        let t4 = Instant::now();
        timings.control_us.push(((t1 - t0) + (t4 - t3)).as_secs_f64() * 1e6);
        timings.sim_step_us.push((t2 - t1).as_secs_f64() * 1e6);
        timings.observe_us.push((t3 - t2).as_secs_f64() * 1e6);

        let ended = if contacts > 0 {
            Some((Outcome::Collision, None))
        } else if merged {
            Some((Outcome::Merged, Some(time_s)))
        } else if steps >= max_steps {
            Some((Outcome::Timeout, None))
        } else {
            None
        };
        if let Some((outcome, merge_time_s)) = ended {
            return Ok(EpisodeResult {
                outcome,
                merge_time_s,
                min_distance_m: min_distance,
                collisions_own: contacts,
                collisions_sim: sim_pairs.len() as u32,
                sim_steps: steps,
                timings,
            });
        }
    }
}

/// An observer of steps made of a closure.
pub struct FnObserver<F: FnMut(&StepRecord)>(pub F);

impl<F: FnMut(&StepRecord)> StepObserver for FnObserver<F> {
    fn on_step(&mut self, record: &StepRecord) {
        (self.0)(record)
    }
}

/// An observer of decisions made of a closure.
pub struct FnDecisionObserver<F: FnMut(&DecisionRecord)>(pub F);

impl<F: FnMut(&DecisionRecord)> StepObserver for FnDecisionObserver<F> {
    fn on_decision(&mut self, record: &DecisionRecord) {
        (self.0)(record)
    }
}

/// Two observers in one.
impl<A: StepObserver, B: StepObserver> StepObserver for (A, B) {
    fn on_decision(&mut self, record: &DecisionRecord) {
        self.0.on_decision(record);
        self.1.on_decision(record);
    }
    fn on_step(&mut self, record: &StepRecord) {
        self.0.on_step(record);
        self.1.on_step(record);
    }
}
