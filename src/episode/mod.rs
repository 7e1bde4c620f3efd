//! One episode over a [`Simulator`]: an [`Episode`] whose [`Episode::tick`]
//! is sense → decide → actuate → step → judge. Rust integrates the ego
//! (kinematic bicycle) and places it into the simulator; the traffic model
//! overrides target-lane cars; contact is judged on Rust's own oriented boxes
//! (authoritative), beside the collisions the simulator reports. An ego on a
//! route first follows its approach (`EpisodeSetup::approach`, e.g. an
//! on-ramp) into the zone; its policy drives it from there. Whatever the policy
//! and the traffic model command, the step's safety filters (`safety`) make it
//! safe in the co-simulation: the ego keeps behind a car ahead in its path that
//! the policy does not see, no car SUMO drives moves into the ego's body, and
//! none changes lanes onto an ego crossing the marking.
//!
//! Tick order per step `k` (state at `t_k` → `t_{k+1}`): sense what the ego
//! sees at `t_k` → the policy and the traffic model decide → the ego is
//! integrated and the commands applied → the simulator steps and is observed
//! → the world at `t_{k+1}` is judged.

#[cfg(test)]
mod fake;
mod judge;
mod lane_change_hold;
mod metrics;
mod observer;
mod outcome;
mod road_area;
pub mod safety;
mod setup;
mod unseen_ahead;

pub use judge::{ending, judge, Verdict};
pub use lane_change_hold::cars_to_hold;
pub use metrics::{EpisodeMetrics, MetricStep, MetricsAccumulator};
pub use observer::{DecisionRecord, FnDecisionObserver, FnObserver, StepObserver, StepRecord};
pub use outcome::Outcome;
pub use road_area::{Approach, CarOnPath, RoadArea, OFF_ROAD_TOLERANCE_M};
pub use safety::{SafetyFilter, SafetyFilters, StepWorld};
pub use setup::EpisodeSetup;
pub use unseen_ahead::{keep_behind_unseen_car_ahead, KEEP_BEHIND_M};

use crate::geom::contact::{in_path, reach_d_m, EgoBody};
use crate::policy::EgoPolicy;
use crate::simulator::{Annotations, Commands, EgoPlacement, SimError, Simulator, Vehicle, WorldSnapshot};
use crate::traffic::feed::{CarInsertion, QueueFeed};
use crate::traffic::rear_car::{TrafficModel, TrafficStep};
use crate::traffic::threshold::Mode;
use crate::vehicle::bicycle::{BicycleInput, BicycleState};
use crate::world::{CarId, CarState, WorldView};
use std::collections::BTreeSet;
use std::rc::Rc;
use std::time::{Duration, Instant};

/// The binding limit of a step on which the approach follower drives the ego.
pub const APPROACH: &str = "approach";

/// The binding limit of a step on which the ego keeps behind a car ahead that
/// its policy does not see ([`keep_behind_unseen_car_ahead`]).
pub const UNSEEN_CAR_AHEAD: &str = "unseen_car_ahead";

/// Wall-clock cost of each part of every step, µs.
#[derive(Debug, Clone, Default)]
pub struct StepTimings {
    /// `Simulator::step`.
    pub sim_step_us: Vec<f64>,
    /// `Simulator::observe`.
    pub observe_us: Vec<f64>,
    /// Rust control: frame conversion, policy, integration, commands, checks.
    pub control_us: Vec<f64>,
    /// The policy's own time on the steps where it replanned.
    pub replan_us: Vec<f64>,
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
    /// Longest stall, s: the ego standing still (below [`STALL_SPEED_MPS`])
    /// across the marking while its policy falls back with nothing admissible.
    pub straddle_stall_s: f64,
    /// Longest stand across the marking, s: the ego standing still (below
    /// [`STALL_SPEED_MPS`]) with its body across the marking and in the path
    /// of the target-lane cars, whatever its policy is doing (an admissible
    /// intention that stands there counts too; a probe waiting short of their
    /// path does not).
    pub straddle_stand_s: f64,
    /// The largest distance of the ego's centre from its approach's lanes'
    /// centre line while it followed its approach, m (`None`: no approach).
    pub approach_max_dev_m: Option<f64>,
    /// What the merge cost the traffic and how critical it was.
    pub metrics: EpisodeMetrics,
    /// Where the time went.
    pub timings: StepTimings,
}

/// Who drives the ego.
pub enum EgoDriver<'a> {
    /// A Rust policy; the ego is integrated in Rust and placed into the simulator.
    Rust(&'a mut dyn EgoPolicy),
    /// The same, the policy owned by the episode.
    Owned(Box<dyn EgoPolicy + 'a>),
    /// The simulator's own models; Rust only observes the ego.
    Simulator,
}

/// Who drives the ego, as the episode holds it.
enum Driver<'a> {
    Rust(Box<dyn EgoPolicy + 'a>),
    Simulator,
}

/// The queue's leader, whose speed follows `traffic.leader_profile`/`leader_wave`.
pub const QUEUE_LEADER: CarId = CarId(0);

/// How far past its lane's end (as the road frame has it) an ego SUMO drives
/// may reach without counting as contact with the end, m: SUMO never drives a
/// vehicle off its lane's end, and the road frame's projection of a curved
/// road's lane end is exact only to a few centimetres per metre of width.
pub const SUMO_LANE_END_TOLERANCE_M: f64 = 0.5;

/// Below this speed the ego counts as standing still, m/s.
pub const STALL_SPEED_MPS: f64 = 0.1;

fn lost_ego() -> SimError {
    SimError::command("the simulator no longer has the ego", None)
}

/// An episode in progress: the simulator, who drives, and what has been seen so far.
pub struct Episode<'a> {
    sim: Box<dyn Simulator + 'a>,
    driver: Driver<'a>,
    traffic: Box<dyn TrafficModel + 'a>,
    filters: SafetyFilters,
    setup: Rc<EpisodeSetup>,
    observer: Box<dyn StepObserver + 'a>,
    /// The ego now (road frame as a Cartesian frame: x = s, y = d).
    ego: BicycleState,
    /// The simulator's world now, and its cars in the road frame sorted by `s`.
    snapshot: WorldSnapshot,
    cars: Vec<CarState>,
    /// Of `cars`, the target-lane cars within the sensing range: what the ego
    /// sees, for the judge's metrics now and the next tick's decisions.
    visible: Vec<CarState>,
    steps: u64,
    max_steps: u64,
    min_distance_m: f64,
    /// Distinct collisions involving the ego that the simulator reported.
    sim_pairs: BTreeSet<(Vehicle, Vehicle)>,
    /// Steps of the current stall, and of the longest.
    stall_steps: (u64, u64),
    /// Steps of the current stand across the marking, and of the longest.
    stand_steps: (u64, u64),
    timings: StepTimings,
    /// The queue's cars still to enter the simulation.
    feed: Option<QueueFeed>,
    /// Cars whose own IDM the traffic model has been told.
    met: BTreeSet<CarId>,
    /// The rear car and its mode as last decided.
    rear: Option<(CarId, Mode)>,
    metrics: MetricsAccumulator,
    /// How far along its approach the ego is, m of arc length.
    approach_along_m: f64,
    /// The ego in world coordinates while it follows its approach (the
    /// approach is driven there: a ramp far from a curved road is not
    /// distorted by the road frame), and whether this step does.
    approach_world: Option<BicycleState>,
    on_approach: bool,
    /// The ego's turn over this step in world coordinates, rad, on the approach.
    approach_turn_rad: Option<f64>,
    /// The largest distance from the approach's centre line while on it, m.
    approach_max_dev_m: Option<f64>,
}

impl<'a> Episode<'a> {
    /// Observes the simulator's first world and gets ready to tick. Each part
    /// may be owned or borrowed (`&mut` of a simulator, policy, traffic model
    /// or observer is one too).
    pub fn start<'d: 'a>(
        mut sim: Box<dyn Simulator + 'a>,
        driver: EgoDriver<'d>,
        traffic: Box<dyn TrafficModel + 'a>,
        filters: SafetyFilters,
        setup: Rc<EpisodeSetup>,
        observer: Box<dyn StepObserver + 'a>,
    ) -> Result<Self, SimError> {
        let snapshot = sim.observe()?;
        let cars = setup.cars_in_road_frame(&snapshot);
        let rust_driven = !matches!(driver, EgoDriver::Simulator);
        let ego = if rust_driven {
            setup.ego_start
        } else {
            setup.ego_from_snapshot(&snapshot).ok_or_else(lost_ego)?
        };
        let driver = match driver {
            EgoDriver::Rust(policy) => Driver::Rust(Box::new(policy)),
            EgoDriver::Owned(policy) => Driver::Rust(policy),
            EgoDriver::Simulator => Driver::Simulator,
        };
        let max_steps = (setup.timeout_s / setup.step_s).round() as u64;
        let feed = setup.feed.clone();
        let approach_along_m = setup.approach_start_m();
        // Only an ego Rust drives follows the approach (SUMO drives its own ego's route).
        let approach_max_dev_m = setup.approach.as_ref().filter(|_| rust_driven).map(|_| 0.0);
        let mut episode = Self {
            sim,
            driver,
            traffic,
            filters,
            setup,
            observer,
            ego,
            snapshot,
            cars,
            visible: Vec::new(),
            steps: 0,
            max_steps,
            min_distance_m: f64::INFINITY,
            sim_pairs: BTreeSet::new(),
            stall_steps: (0, 0),
            stand_steps: (0, 0),
            timings: StepTimings::default(),
            feed,
            met: BTreeSet::new(),
            rear: None,
            metrics: MetricsAccumulator::new(),
            approach_along_m,
            approach_world: None,
            on_approach: false,
            approach_turn_rad: None,
            approach_max_dev_m,
        };
        episode.meet_new_cars();
        episode.visible = episode.sense();
        Ok(episode)
    }

    /// Ticks until the episode ends.
    pub fn run(mut self) -> Result<EpisodeResult, SimError> {
        loop {
            if let Some(result) = self.tick()? {
                return Ok(result);
            }
        }
    }

    /// One step: sense → decide → actuate → step → judge. `Some` when the episode has ended.
    pub fn tick(&mut self) -> Result<Option<EpisodeResult>, SimError> {
        let t0 = Instant::now();
        let visible = std::mem::take(&mut self.visible);
        let (input, decided) = self.decide(&visible);
        let placement = self.actuate(input, decided, &visible)?;
        let t1 = Instant::now();
        self.sim.step()?;
        let t2 = Instant::now();
        self.observe_after_step(placement.is_some())?;
        let t3 = Instant::now();
        let verdict = self.judge_step(placement);
        let t4 = Instant::now();
        self.record_timings([t0, t1, t2, t3, t4]);
        let time_s = self.steps as f64 * self.setup.step_s;
        Ok(
            ending(&verdict, self.steps, self.max_steps, time_s).map(|(outcome, merge_time_s)| EpisodeResult {
                outcome,
                merge_time_s,
                min_distance_m: self.min_distance_m,
                collisions_own: verdict.contacts,
                collisions_sim: self.sim_pairs.len() as u32,
                sim_steps: self.steps,
                straddle_stall_s: self.stall_steps.1 as f64 * self.setup.step_s,
                straddle_stand_s: self.stand_steps.1 as f64 * self.setup.step_s,
                approach_max_dev_m: self.approach_max_dev_m,
                metrics: std::mem::take(&mut self.metrics).finish(),
                timings: std::mem::take(&mut self.timings),
            }),
        )
    }

    /// The world the policy is handed at the next tick: the ego now and the
    /// target-lane cars it sees, sorted by `s`.
    pub fn upcoming_view(&self) -> WorldView<'_> {
        self.view_of(&self.visible)
    }

    /// Whether the next tick hands the world to the policy (not when the
    /// simulator drives the ego, nor while the ego follows its approach).
    pub fn policy_acts_next(&self) -> bool {
        matches!(self.driver, Driver::Rust(_)) && !self.setup.approaching(&self.ego, self.approach_along_m)
    }

    /// Ends the simulation (its outputs flushed).
    pub fn end(mut self) -> Result<(), SimError> {
        self.sim.end()
    }

    /// The policy's view of the world now with `visible` the cars it sees.
    fn view_of<'v>(&self, visible: &'v [CarState]) -> WorldView<'v> {
        WorldView {
            time_s: self.steps as f64 * self.setup.step_s,
            ego: EpisodeSetup::ego_state(&self.ego),
            ego_length_m: self.setup.ego_length_m,
            ego_width_m: self.setup.ego_width_m,
            cars: visible,
            road: self.setup.road,
        }
    }

    /// Sense: the target-lane cars within the ego's sensing range.
    fn sense(&self) -> Vec<CarState> {
        self.setup.sensed(self.ego.x_m, &self.cars)
    }

    /// Decide: the policy's inputs (none when the simulator drives the ego) and
    /// the traffic model's overrides, from the world now; the observer hears them.
    fn decide(&mut self, visible: &[CarState]) -> (Option<BicycleInput>, TrafficStep) {
        let setup = Rc::clone(&self.setup);
        let setup = &*setup;
        let view = self.view_of(visible);
        self.on_approach =
            matches!(self.driver, Driver::Rust(_)) && setup.approaching(&self.ego, self.approach_along_m);
        let (input, binding) = match &mut self.driver {
            Driver::Rust(_) if self.on_approach => {
                let world = *self.approach_world.get_or_insert_with(|| setup.world_state(&self.ego));
                (self.approach_input(&world), Some(APPROACH))
            }
            Driver::Rust(policy) => {
                let started = Instant::now();
                let input = policy.act(&view);
                if policy.replanned() {
                    self.timings.replan_us.push(started.elapsed().as_secs_f64() * 1e6);
                }
                (Some(input), policy.binding_limit())
            }
            Driver::Simulator => (None, None),
        };
        // Whatever they command, the safety filters make the ego's input and
        // the traffic's overrides safe.
        let world = StepWorld {
            ego: view.ego,
            ego_length_m: setup.ego_length_m,
            ego_width_m: setup.ego_width_m,
            cars: &self.cars,
            visible,
            dt_s: setup.step_s,
        };
        let mut binding = binding;
        let input = input.map(|mut input| {
            let (accel, bound) = self.filters.ego_accel(&world, input.accel_mps2);
            binding = bound.or(binding);
            input.accel_mps2 = accel;
            input
        });
        let mut decided = self
            .traffic
            .control(&view.ego, setup.ego_length_m, setup.ego_width_m, visible, setup.step_s);
        self.filters.traffic(&world, &mut decided);
        self.rear = decided.rear.map(|r| (r.car, r.mode));
        self.observer.on_decision(&DecisionRecord {
            time_s: view.time_s,
            ego: view.ego,
            visible,
            traffic: &decided,
            binding_limit: binding,
        });
        (input, decided)
    }

    /// The approach follower's input for the ego at `world` (world
    /// coordinates): its path at its speed law, behind any car ahead on it.
    fn approach_input(&self, world: &BicycleState) -> Option<BicycleInput> {
        let setup = Rc::clone(&self.setup);
        let setup = &*setup;
        let a = setup.approach.as_ref()?;
        let along = self.approach_along_m;
        let gains = crate::vehicle::tracking::TrackingGains::default();
        let cap = setup.road.traffic_speed_mps;
        let mut input = a.path.input(&setup.bike, &gains, world, along, cap);
        let cars: Vec<CarOnPath> = self
            .snapshot
            .cars
            .iter()
            .map(|c| CarOnPath {
                x_m: c.pose.x_m,
                y_m: c.pose.y_m,
                length_m: c.length_m,
                speed_mps: c.speed_mps,
            })
            .collect();
        let ego = (setup.ego_length_m, world.speed_mps);
        input.accel_mps2 = a.follow(along, ego, a.path.speed_at(along, cap), &cars, input.accel_mps2);
        Some(input)
    }

    /// Actuate: integrate a Rust-driven ego over the step (on its approach in
    /// world coordinates) and hand the simulator its placement and the traffic overrides.
    fn actuate(
        &mut self,
        input: Option<BicycleInput>,
        decided: TrafficStep,
        visible: &[CarState],
    ) -> Result<Option<EgoPlacement>, SimError> {
        let setup = Rc::clone(&self.setup);
        let setup = &*setup;
        let on_approach = self.on_approach;
        let placement = input.map(|input| {
            let pose = match self.approach_world.as_mut().filter(|_| on_approach) {
                Some(world) => {
                    let before = world.heading_rad;
                    *world = setup.bike.step(world, input, setup.step_s);
                    self.approach_turn_rad = Some(crate::vehicle::bicycle::wrap_pi(world.heading_rad - before));
                    self.ego = setup.road_state(world);
                    crate::simulator::Pose {
                        x_m: world.x_m,
                        y_m: world.y_m,
                        heading_rad: world.heading_rad,
                    }
                }
                None => {
                    self.ego = setup.bike.step(&self.ego, input, setup.step_s);
                    setup.world_pose(&self.ego)
                }
            };
            if !on_approach {
                self.approach_world = None;
            }
            EgoPlacement {
                pose,
                speed_mps: self.ego.speed_mps,
            }
        });
        let annotations = if self.sim.wants_annotations() {
            Annotations {
                rear: decided.rear.map(|r| (r.car, r.mode)),
                handing_back: decided.handing_back,
                plan: match &self.driver {
                    Driver::Rust(policy) => policy.status(),
                    Driver::Simulator => None,
                },
            }
        } else {
            Annotations::default()
        };
        let next_s = (self.steps + 1) as f64 * setup.step_s;
        let car_speeds = match &setup.leader_speed {
            Some(profile) => vec![(QUEUE_LEADER, profile.speed_at(next_s))],
            None => Vec::new(),
        };
        let insertions = self.entering_cars()?;
        self.sim.apply(&Commands {
            ego: placement,
            car_accelerations: decided.accelerations,
            car_releases: decided.releases,
            car_speeds,
            insertions,
            lane_holds: self.filters.lane_holds(&StepWorld {
                ego: EpisodeSetup::ego_state(&self.ego),
                ego_length_m: setup.ego_length_m,
                ego_width_m: setup.ego_width_m,
                cars: &self.cars,
                visible,
                dt_s: setup.step_s,
            }),
            annotations,
        })?;
        Ok(placement)
    }

    /// The queue's cars that enter now, behind its tail as the simulator has it.
    fn entering_cars(&mut self) -> Result<Vec<CarInsertion>, SimError> {
        let Some(feed) = self.feed.as_mut().filter(|f| f.pending() > 0) else {
            return Ok(Vec::new());
        };
        let Some(tail) = self.sim.car(feed.tail())? else {
            feed.stop();
            return Ok(Vec::new());
        };
        let (centre_s, _) = self.setup.frame.to_road(tail.pose.x_m, tail.pose.y_m);
        let front_s = centre_s + self.setup.car_length_m / 2.0;
        Ok(feed.due(self.ego.x_m, front_s, tail.speed_mps))
    }

    /// Tells the traffic model what every car seen for the first time is.
    fn meet_new_cars(&mut self) {
        for c in &self.snapshot.cars {
            if let Some(kind) = c.kind.as_ref().filter(|_| !self.met.contains(&c.id)) {
                self.met.insert(c.id);
                self.traffic.meet(c.id, kind);
                self.filters.meet(c.id, kind);
                self.metrics.meet(c.id, kind.idm);
            }
        }
    }

    /// After the simulator's step: its new world, and the ego from it when the simulator drives.
    fn observe_after_step(&mut self, rust_driven: bool) -> Result<(), SimError> {
        self.snapshot = self.sim.observe()?;
        self.meet_new_cars();
        if !rust_driven {
            self.ego = self.setup.ego_from_snapshot(&self.snapshot).ok_or_else(lost_ego)?;
        }
        self.steps += 1;
        Ok(())
    }

    /// Judge the new world; tally distances and the simulator's collisions; the observer hears the step.
    fn judge_step(&mut self, placement: Option<EgoPlacement>) -> Verdict {
        let setup = Rc::clone(&self.setup);
        let setup = &*setup;
        self.cars = setup.cars_in_road_frame(&self.snapshot);
        let e = &self.ego;
        let body = EgoBody::new(e.x_m, e.y_m, e.heading_rad, setup.ego_length_m, setup.ego_width_m);
        let headings = setup.car_headings(&self.snapshot, &self.cars);
        // SUMO stops an ego it drives at its lane's end, which the road frame
        // may place a little beyond: that is no contact with the end.
        let lane_end = match self.driver {
            Driver::Rust(_) => setup.road.ego_lane_end_s_m,
            Driver::Simulator => setup.road.ego_lane_end_s_m + SUMO_LANE_END_TOLERANCE_M,
        };
        let mut verdict = judge(&body, &self.cars, &headings, lane_end);
        verdict.off_road = self.track_approach(&body);
        if !setup.near_zone(self.approach_along_m) {
            // Beyond the marking on its approach is not in the target lane (a
            // ramp over the road); and away from the target lane contact is
            // judged in world coordinates (far from a curved road the road
            // frame moves two nearby cars apart or together).
            verdict.merged = false;
            let pose = self.ego_world_pose().unwrap_or_else(|| setup.world_pose(&self.ego));
            let world = self.world_verdict(&pose);
            (verdict.contacts, verdict.min_distance_m) = (world.contacts, world.min_distance_m);
        }
        self.count_stall(&body);
        self.visible = self.sense();
        self.metrics.step(&MetricStep {
            dt_s: setup.step_s,
            ego: &self.ego,
            body: &body,
            ego_length_m: setup.ego_length_m,
            cars: &self.visible,
            rear: self.rear,
            reference_speed_mps: setup.reference_speed_mps,
            turn_rad: self.approach_turn_rad.take(),
        });
        self.min_distance_m = self.min_distance_m.min(verdict.min_distance_m);
        for (a, b) in &self.snapshot.reported_collisions {
            if *a == Vehicle::Ego || *b == Vehicle::Ego {
                self.sim_pairs.insert((a.clone(), b.clone()));
            }
        }
        self.observer.on_step(&StepRecord {
            time_s: self.steps as f64 * setup.step_s,
            ego: EpisodeSetup::ego_state(&self.ego),
            ego_pose: placement.map_or_else(|| setup.world_pose(&self.ego), |p| p.pose),
            ego_reported: self.snapshot.ego,
            cars: &self.cars,
            snapshot: &self.snapshot,
        });
        verdict
    }

    /// The ego's world pose as driven, where the road frame is not its
    /// source: its approach's world state, or SUMO's report of an ego SUMO drives.
    fn ego_world_pose(&self) -> Option<crate::simulator::Pose> {
        match (
            self.approach_world.filter(|_| self.on_approach),
            &self.driver,
            self.snapshot.ego,
        ) {
            (Some(w), _, _) => Some(crate::simulator::Pose {
                x_m: w.x_m,
                y_m: w.y_m,
                heading_rad: w.heading_rad,
            }),
            (None, Driver::Simulator, Some(p)) => Some(p),
            _ => None,
        }
    }

    /// Contact and the smallest distance between the ego at `pose` and every
    /// car, in world coordinates (no lane end: the ego is on its approach).
    fn world_verdict(&self, pose: &crate::simulator::Pose) -> Verdict {
        let setup = Rc::clone(&self.setup);
        let setup = &*setup;
        let body = EgoBody::new(
            pose.x_m,
            pose.y_m,
            pose.heading_rad,
            setup.ego_length_m,
            setup.ego_width_m,
        );
        let cars: Vec<CarState> = self
            .snapshot
            .cars
            .iter()
            .map(|c| CarState {
                id: c.id,
                s_m: c.pose.x_m,
                d_m: c.pose.y_m,
                speed_mps: c.speed_mps,
                accel_mps2: c.accel_mps2,
                length_m: c.length_m,
                width_m: c.width_m,
            })
            .collect();
        let headings: Vec<f64> = self.snapshot.cars.iter().map(|c| c.pose.heading_rad).collect();
        judge(&body, &cars, &headings, f64::INFINITY)
    }

    /// Advances the ego's progress along its approach (and the largest
    /// distance from it while the ego is before the zone); whether its body
    /// has left the lanes it may use.
    fn track_approach(&mut self, body: &EgoBody) -> bool {
        let setup = Rc::clone(&self.setup);
        let (e, setup) = (&self.ego, &*setup);
        let reach = setup.ego_length_m;
        // The ego in world coordinates as driven (the road frame distorts far
        // from a curved road), else from its road-frame state.
        let world_pose = self.ego_world_pose();
        let at = world_pose.map_or_else(|| setup.frame.to_world(e.x_m, e.y_m), |p| (p.x_m, p.y_m));
        if let Some(a) = &setup.approach {
            let step_m = e.speed_mps * setup.step_s;
            let (along, dev) = a.path.project_near(at.0, at.1, self.approach_along_m, step_m);
            self.approach_along_m = along;
            if along < a.zone_arc_m {
                self.approach_max_dev_m = self.approach_max_dev_m.map(|m| m.max(dev));
            }
        }
        let approach = setup.approach.as_ref();
        let world = match world_pose {
            Some(p) => EgoBody::new(p.x_m, p.y_m, p.heading_rad, setup.ego_length_m, setup.ego_width_m).corners(),
            None => body.corners().map(|(s, d)| setup.frame.to_world(s, d)),
        };
        let mut corners = [((0.0, 0.0), (0.0, 0.0)); 4];
        for (c, (road, world)) in corners.iter_mut().zip(body.corners().into_iter().zip(world)) {
            *c = (road, world);
        }
        setup
            .road_area
            .off_road(&corners, approach, self.approach_along_m, reach)
    }

    /// Extends or ends the current stall and stand across the marking (see
    /// [`EpisodeResult::straddle_stall_s`] and [`EpisodeResult::straddle_stand_s`]).
    fn count_stall(&mut self, body: &EgoBody) {
        let falling_back = match &self.driver {
            Driver::Rust(policy) => policy.falling_back(),
            Driver::Simulator => true,
        };
        let standing_across = self.ego.speed_mps < STALL_SPEED_MPS && body.straddles_marking();
        let setup = Rc::clone(&self.setup);
        let (e, setup) = (&self.ego, &*setup);
        let reach = reach_d_m(e.y_m, e.heading_rad, setup.ego_length_m, setup.ego_width_m);
        let in_their_path = in_path(reach, setup.road.target_lane_d_m, setup.ego_width_m);
        extend_run(&mut self.stand_steps, standing_across && in_their_path);
        extend_run(&mut self.stall_steps, standing_across && falling_back);
    }

    fn record_timings(&mut self, [t0, t1, t2, t3, t4]: [Instant; 5]) {
        let us = |d: Duration| d.as_secs_f64() * 1e6;
        self.timings.control_us.push(us((t1 - t0) + (t4 - t3)));
        self.timings.sim_step_us.push(us(t2 - t1));
        self.timings.observe_us.push(us(t3 - t2));
    }
}

/// A run of steps (current, longest) extended by one step where `on`, ended otherwise.
fn extend_run((current, longest): &mut (u64, u64), on: bool) {
    *current = if on { *current + 1 } else { 0 };
    *longest = (*longest).max(*current);
}

/// Runs one episode to its outcome.
pub fn run_episode(
    sim: &mut dyn Simulator,
    driver: EgoDriver,
    traffic: &mut dyn TrafficModel,
    filters: SafetyFilters,
    setup: &EpisodeSetup,
    observer: &mut dyn StepObserver,
) -> Result<EpisodeResult, SimError> {
    let setup = Rc::new(setup.clone());
    Episode::start(
        Box::new(sim),
        driver,
        Box::new(traffic),
        filters,
        setup,
        Box::new(observer),
    )?
    .run()
}

#[cfg(test)]
mod tests {
    use super::fake::{ego_hit_by, setup, FakeCar, FakeSimulator};
    use super::*;
    use crate::policy::Scripted;
    use crate::world::CarId;

    fn run(
        setup: &EpisodeSetup,
        sim: &mut FakeSimulator,
        policy: &mut dyn EgoPolicy,
        observer: &mut dyn StepObserver,
    ) -> EpisodeResult {
        run_episode(
            sim,
            EgoDriver::Rust(policy),
            &mut (),
            SafetyFilters::new(None),
            setup,
            observer,
        )
        .unwrap_or_else(|e| panic!("{e}"))
    }

    /// An ego on an on-ramp (`ego.route`) follows it to the zone; its policy
    /// drives it only from there, on the ego lane, nearly straight.
    #[test]
    fn an_ego_on_its_approach_follows_it_and_the_policy_takes_over_at_the_zone() {
        let mut setup = setup(0.0, 20.0);
        let lane = setup.road.ego_lane_d_m;
        let a = 15f64.to_radians();
        let path = crate::vehicle::path_follow::PathFollower::new(vec![
            (-60.0 * a.cos(), lane - 60.0 * a.sin()),
            (0.0, lane),
            (200.0, lane),
        ])
        .expect("path");
        let start = path.point_at(2.4);
        setup.ego_start = crate::vehicle::bicycle::BicycleState {
            x_m: start.x_m,
            y_m: start.y_m,
            heading_rad: start.heading_rad,
            speed_mps: 5.0,
            steer_rad: 0.0,
        };
        setup.approach = Some(Approach::new(path, (0.0, lane)));
        let mut first: Option<(f64, f64, f64)> = None;
        // From the zone on, it swerves over into the target lane.
        let mut policy = Scripted(|v: &WorldView| {
            first.get_or_insert((v.ego.s_m, v.ego.d_m, v.ego.heading_rad));
            BicycleInput {
                accel_mps2: 0.0,
                steer_rad: (0.4 * (v.road.target_lane_d_m - v.ego.d_m) - 1.5 * v.ego.heading_rad).clamp(-0.3, 0.3),
            }
        });
        let mut sim = FakeSimulator::new(&setup, Vec::new());
        let r = run(&setup, &mut sim, &mut policy, &mut ());
        assert_eq!(r.outcome, Outcome::Merged);
        let dev = r.approach_max_dev_m.expect("an approach");
        assert!(dev < 1.0, "the deviation counts before the zone only: {dev}");
        let (s, d, heading) = first.expect("the policy drove");
        assert!((0.0..2.0 * setup.ego_length_m).contains(&s), "in the zone's start: {s}");
        assert!(
            (d - lane).abs() < 0.3 && heading.abs() < 0.05,
            "settled on the ego lane: d {d}, heading {heading}"
        );
    }

    /// A cloverleaf's loop ramp as the approach of `setup`: the ego comes
    /// down a crossing road over the motorway (s = 10 m), turns off it into a
    /// 270° loop of 30 m radius and joins the ego lane 30 m upstream of where
    /// it crossed, its exit straight passing under the crossing road.
    fn on_a_loop_ramp(setup: &mut EpisodeSetup, speed_mps: f64) {
        use crate::vehicle::path_follow::{PathFollower, PathVertex};
        let lane = setup.road.ego_lane_d_m;
        let (cx, cy, r) = (-20.0, lane - 30.0, 30.0);
        let mut vertices = vec![PathVertex {
            at: (cx + r, lane + 25.0),
            limit_mps: 20.0,
            half_width_m: 1.6,
        }];
        vertices.extend((0..=54).map(|k| {
            let a = -(k as f64 * 5.0).to_radians();
            PathVertex {
                at: (cx + r * a.cos(), cy + r * a.sin()),
                limit_mps: 20.0,
                half_width_m: 1.6,
            }
        }));
        vertices.extend([(0.0, lane), (200.0, lane)].map(|at| PathVertex {
            at,
            limit_mps: 20.0,
            half_width_m: 1.85,
        }));
        let path = PathFollower::with_lanes(vertices).expect("path");
        let start = path.point_at(3.0);
        setup.ego_start = BicycleState {
            x_m: start.x_m,
            y_m: start.y_m,
            heading_rad: start.heading_rad,
            speed_mps,
            steer_rad: 0.0,
        };
        setup.approach = Some(Approach::new(path, (0.0, lane)));
        setup.road.traffic_speed_mps = 14.0;
    }

    /// On a tight loop the approach slows for the bend (lateral acceleration
    /// at most 2 m/s² in the plan) and keeps to the ramp's lane, and the row
    /// says how far it strayed; an ego that cannot steer round it (a broken
    /// approach) leaves the road, and the episode says so instead of running on.
    #[test]
    fn a_loop_ramp_is_followed_and_an_ego_that_leaves_it_is_off_road() {
        let mut setup = setup(0.0, 40.0);
        on_a_loop_ramp(&mut setup, 6.0);
        let mut sim = FakeSimulator::new(&setup, Vec::new());
        // From the zone on: keep to the ego lane and stop.
        let mut policy = Scripted(|v: &WorldView| BicycleInput {
            accel_mps2: -v.ego.speed_mps,
            steer_rad: (0.4 * (v.road.ego_lane_d_m - v.ego.d_m) - 1.5 * v.ego.heading_rad).clamp(-0.3, 0.3),
        });
        let wheelbase = setup.bike.lf_m + setup.bike.lr_m;
        let mut lat: f64 = 0.0;
        let mut on_approach = FnDecisionObserver(|d: &DecisionRecord| {
            if d.binding_limit == Some(APPROACH) {
                lat = lat.max(d.ego.speed_mps.powi(2) * d.ego.steer_rad.tan().abs() / wheelbase);
            }
        });
        let r = run(&setup, &mut sim, &mut policy, &mut on_approach);
        assert_eq!(r.outcome, Outcome::Timeout, "{:?}", (r.outcome, r.sim_steps));
        let dev = r.approach_max_dev_m.expect("an approach");
        assert!(dev > 0.0 && dev < 1.0, "within 1 m of the ramp's centre line: {dev}");
        assert!((1.0..2.6).contains(&lat), "slowed for the bend: {lat} m/s²");
        // The row's lateral acceleration measures the turn as driven in world coordinates.
        let measured = r.metrics.ego_max_lat_accel_mps2.expect("it drove");
        assert!((1.0..4.0).contains(&measured), "{measured} m/s²");

        let mut broken = setup.clone();
        broken.bike.max_steer_rad = 0.02;
        let mut sim = FakeSimulator::new(&broken, Vec::new());
        let r = run(&broken, &mut sim, &mut policy, &mut ());
        assert_eq!(r.outcome, Outcome::OffRoad, "{:?}", (r.outcome, r.sim_steps));
        assert!(r.sim_steps < 100, "ended where it left the road: {}", r.sim_steps);
    }

    /// Steers towards the target lane's centre.
    fn swerve() -> Scripted<impl FnMut(&WorldView) -> BicycleInput> {
        Scripted(|v: &WorldView| BicycleInput {
            accel_mps2: 0.0,
            steer_rad: (0.4 * (v.road.target_lane_d_m - v.ego.d_m) - 1.5 * v.ego.heading_rad).clamp(-0.3, 0.3),
        })
    }

    #[test]
    fn an_ego_that_crosses_into_an_empty_lane_merges_when_its_whole_body_is_over() {
        let s = setup(20.0, 30.0);
        let mut sim = FakeSimulator::new(&s, vec![]);
        let mut merged_at_step = None;
        let mut obs = FnObserver(|r: &StepRecord| {
            let body = EgoBody::new(r.ego.s_m, r.ego.d_m, r.ego.heading_rad, 4.8, 1.9);
            if body.beyond_marking() && merged_at_step.is_none() {
                merged_at_step = Some(r.time_s);
            }
        });
        let r = run(&s, &mut sim, &mut swerve(), &mut obs);
        assert_eq!(r.outcome, Outcome::Merged);
        assert_eq!(
            r.merge_time_s, merged_at_step,
            "the first step with the whole body over"
        );
        assert!(r.merge_time_s.is_some_and(|t| t > 1.0 && t < 10.0), "{r:?}");
        assert_eq!((r.collisions_own, r.collisions_sim), (0, 0));
        assert_eq!(r.min_distance_m, f64::INFINITY, "no car was ever seen");
        assert_eq!(sim.received.len() as u64, r.sim_steps);
        assert!(
            sim.received.iter().all(|c| c.ego.is_some()),
            "Rust places the ego every step"
        );
    }

    #[test]
    fn cars_off_the_target_lane_are_not_the_policys_and_the_ego_keeps_behind_one_ahead() {
        let s = setup(20.0, 30.0);
        let lane = 2.0 * s.road.target_lane_d_m;
        // One target-lane car, one on the lane beyond it, and one standing on the
        // ego's own lane 30 m ahead, towards which the policy (holding its lane,
        // never braking) drives: the ego stops behind it all the same.
        let car = |id, s_m, speed_mps, lane_shift_m| FakeCar {
            id: CarId(id),
            s_m,
            speed_mps,
            lane_shift_m,
        };
        let mut sim = FakeSimulator::new(
            &s,
            vec![
                car(1, 30.0, 5.0, 0.0),
                car(2, 25.0, 5.0, lane),
                car(3, 50.0, 0.0, -lane),
            ],
        );
        let mut hold = Scripted(|_: &WorldView| BicycleInput::default());
        let mut seen = Vec::new();
        let r = run(
            &s,
            &mut sim,
            &mut hold,
            &mut FnDecisionObserver(|d: &DecisionRecord| seen.extend(d.visible.iter().map(|c| c.id))),
        );
        assert!(!seen.is_empty() && seen.iter().all(|&c| c == CarId(1)), "{seen:?}");
        assert_ne!(r.outcome, Outcome::Collision, "{r:?}");
        assert!(r.min_distance_m >= 0.9, "kept behind the standing car: {r:?}");
    }

    #[test]
    fn a_scripted_episode_reports_its_metrics() {
        // 1 s (10 steps) holding the lane at 5 m/s beside a target-lane car at
        // 4 m/s, the traffic's own speed being 5 m/s: it loses 10 · 0.1 · (1 − 4/5)
        // = 0.2 s; the ego never reaches over the marking (no TTC, headway or
        // decelerations), nobody yields, and it drives straight at constant speed.
        let s = setup(20.0, 1.0);
        let mut sim = FakeSimulator::new(
            &s,
            vec![FakeCar {
                id: CarId(1),
                s_m: 30.0,
                speed_mps: 4.0,
                ..FakeCar::default()
            }],
        );
        let mut hold = Scripted(|_: &WorldView| BicycleInput::default());
        let m = run(&s, &mut sim, &mut hold, &mut ()).metrics;
        assert!((m.traffic_delay_s.expect("known") - 0.2).abs() < 1e-9, "{m:?}");
        assert_eq!(m.merged_headway_s, None, "never in the target lane");
        assert_eq!(
            (m.min_ttc_s, m.min_headway_s, m.rear_max_decel_mps2),
            (None, None, None)
        );
        assert_eq!(
            (m.cars_yielded, m.ego_max_jerk_mps3, m.ego_max_lat_accel_mps2),
            (0, Some(0.0), Some(0.0))
        );
    }

    #[test]
    fn swerving_into_a_car_alongside_is_a_collision_with_that_car() {
        let s = setup(20.0, 30.0);
        let mut sim = FakeSimulator::new(
            &s,
            vec![FakeCar {
                id: CarId(4),
                s_m: 20.0,
                speed_mps: 5.0,
                ..FakeCar::default()
            }],
        );
        let r = run(&s, &mut sim, &mut swerve(), &mut ());
        assert_eq!(r.outcome, Outcome::Collision);
        assert_eq!((r.collisions_own, r.min_distance_m, r.merge_time_s), (1, 0.0, None));
    }

    #[test]
    fn driving_on_past_the_end_of_the_ego_lane_hits_the_wall() {
        let s = setup(150.0, 60.0);
        let mut sim = FakeSimulator::new(&s, vec![]);
        let mut hold = Scripted(|_: &WorldView| BicycleInput::default());
        let r = run(&s, &mut sim, &mut hold, &mut ());
        assert_eq!(r.outcome, Outcome::Collision);
        assert_eq!(r.collisions_own, 1);
        // The front corners pass 200 m when the centre passes 197.6 m: 47.6 m at 5 m/s.
        let t = r.sim_steps as f64 * 0.1;
        assert!((t - 47.6 / 5.0).abs() <= 0.1 + 1e-9, "{t}");
    }

    /// Steers over until its centre is at `stop_d_m`, then brakes and stands.
    fn stop_over(stop_d_m: f64) -> Scripted<impl FnMut(&WorldView) -> BicycleInput> {
        Scripted(move |v: &WorldView| {
            let over = v.ego.d_m >= stop_d_m;
            BicycleInput {
                accel_mps2: if over { -6.0 } else { 0.0 },
                steer_rad: if over {
                    0.0
                } else {
                    (0.4 * (v.road.target_lane_d_m - v.ego.d_m) - 1.5 * v.ego.heading_rad).clamp(-0.3, 0.3)
                },
            }
        })
    }

    #[test]
    fn standing_across_the_marking_counts_as_a_stall_and_standing_in_lane_does_not() {
        let s = setup(20.0, 12.0);
        let mut sim = FakeSimulator::new(&s, vec![]);
        let mut stand_over = stop_over(-0.5);
        let mut stopped_at = None;
        let mut obs = FnObserver(|r: &StepRecord| {
            if r.ego.speed_mps < STALL_SPEED_MPS && stopped_at.is_none() {
                stopped_at = Some(r.time_s);
            }
        });
        let r = run(&s, &mut sim, &mut stand_over, &mut obs);
        assert_eq!(r.outcome, Outcome::Timeout, "{r:?}");
        let stopped_at = stopped_at.unwrap_or_else(|| panic!("never stopped: {r:?}"));
        assert!(
            (r.straddle_stall_s - (12.0 - stopped_at)).abs() < 0.1 + 1e-9,
            "stood from {stopped_at} s to the timeout, stall {} s",
            r.straddle_stall_s
        );
        assert_eq!(
            r.straddle_stand_s, r.straddle_stall_s,
            "a stall is a stand across the marking"
        );
        let mut sim = FakeSimulator::new(&s, vec![]);
        let mut stand_in_lane = stop_over(-1.8);
        let r = run(&s, &mut sim, &mut stand_in_lane, &mut ());
        assert_eq!((r.outcome, r.straddle_stall_s), (Outcome::Timeout, 0.0), "{r:?}");
        assert_eq!(r.straddle_stand_s, 0.0, "{r:?}");
    }

    /// A policy that stands across the marking while saying it is not falling
    /// back (its intention admissible) has no stall but a stand.
    #[test]
    fn standing_across_the_marking_with_an_admissible_intention_is_a_stand_not_a_stall() {
        struct Admissible<P>(P);
        impl<P: EgoPolicy> EgoPolicy for Admissible<P> {
            fn act(&mut self, view: &WorldView) -> BicycleInput {
                self.0.act(view)
            }
            fn falling_back(&self) -> bool {
                false
            }
        }
        let s = setup(20.0, 12.0);
        let mut sim = FakeSimulator::new(&s, vec![]);
        let mut policy = Admissible(stop_over(-0.5));
        let r = run(&s, &mut sim, &mut policy, &mut ());
        assert_eq!(r.straddle_stall_s, 0.0, "{r:?}");
        assert!(r.straddle_stand_s > 5.0, "it stood across the marking: {r:?}");
    }

    /// Standing is strictly below the stall speed: an ego creeping across the
    /// marking (short of the target-lane cars' path) at exactly that speed
    /// does not stall.
    #[test]
    fn creeping_across_the_marking_at_the_stall_speed_is_no_stand() {
        let mut s = setup(20.0, 2.0);
        s.ego_start.y_m = -0.5;
        s.ego_start.speed_mps = STALL_SPEED_MPS;
        let mut creep = Scripted(|_: &WorldView| BicycleInput::default());
        let mut sim = FakeSimulator::new(&s, vec![]);
        let r = run(&s, &mut sim, &mut creep, &mut ());
        assert_eq!((r.straddle_stand_s, r.straddle_stall_s), (0.0, 0.0), "{r:?}");
        s.ego_start.speed_mps = STALL_SPEED_MPS * 0.99;
        let mut sim = FakeSimulator::new(&s, vec![]);
        let r = run(&s, &mut sim, &mut creep, &mut ());
        assert!(r.straddle_stall_s > 1.5, "just below it, it stalls: {r:?}");
    }

    #[test]
    fn an_ego_that_stops_in_its_lane_times_out_at_the_timeout() {
        let s = setup(20.0, 12.0);
        let mut sim = FakeSimulator::new(&s, vec![]);
        let mut brake = Scripted(|_: &WorldView| BicycleInput {
            accel_mps2: -3.0,
            steer_rad: 0.0,
        });
        let r = run(&s, &mut sim, &mut brake, &mut ());
        assert_eq!(r.outcome, Outcome::Timeout);
        assert_eq!((r.sim_steps, r.merge_time_s, r.collisions_own), (120, None, 0));
    }

    #[test]
    fn simulator_collisions_with_the_ego_are_counted_once_per_pair() {
        let s = setup(20.0, 2.0);
        let car = FakeCar {
            id: CarId(7),
            s_m: 60.0,
            speed_mps: 5.0,
            ..FakeCar::default()
        };
        let mut sim = FakeSimulator::new(&s, vec![car]);
        let (a, b) = ego_hit_by(CarId(7));
        sim.collisions_after = vec![
            (3, a.clone(), b.clone()),
            (4, a, b),
            (5, Vehicle::Car(CarId(1)), Vehicle::Car(CarId(2))),
            (6, Vehicle::Car(CarId(3)), Vehicle::Car(CarId(4))),
        ];
        let mut hold = Scripted(|_: &WorldView| BicycleInput::default());
        let r = run(&s, &mut sim, &mut hold, &mut ());
        assert_eq!(r.outcome, Outcome::Timeout);
        assert_eq!(
            (r.collisions_sim, r.collisions_own),
            (1, 0),
            "traffic-only collisions are not the ego's"
        );
        assert!(
            (r.min_distance_m - (60.0 - 20.0 - 4.8f64).hypot(1.8)).abs() < 1e-6,
            "{}",
            r.min_distance_m
        );
    }

    #[test]
    fn observers_hear_every_decision_before_its_step_and_every_step_after_it() {
        let s = setup(20.0, 1.0);
        let mut sim = FakeSimulator::new(
            &s,
            vec![
                FakeCar {
                    id: CarId(1),
                    s_m: 40.0,
                    speed_mps: 5.0,
                    ..FakeCar::default()
                },
                FakeCar {
                    id: CarId(2),
                    s_m: 120.0,
                    speed_mps: 5.0,
                    ..FakeCar::default()
                },
            ],
        );
        let mut hold = Scripted(|_: &WorldView| BicycleInput::default());
        #[derive(Default)]
        struct Log(Vec<(char, f64, usize)>);
        impl StepObserver for Log {
            fn on_decision(&mut self, r: &DecisionRecord) {
                self.0.push(('d', r.time_s, r.visible.len()));
            }
            fn on_step(&mut self, r: &StepRecord) {
                self.0.push(('s', r.time_s, r.cars.len()));
            }
        }
        let mut log = Log::default();
        let r = run(&s, &mut sim, &mut hold, &mut log);
        assert_eq!(r.sim_steps, 10);
        assert_eq!(log.0.len(), 20);
        for (k, pair) in log.0.chunks(2).enumerate() {
            let t = k as f64 * 0.1;
            assert_eq!(pair[0].0, 'd');
            assert!((pair[0].1 - t).abs() < 1e-9 && (pair[1].1 - (t + 0.1)).abs() < 1e-9);
            assert_eq!(pair[0].2, 1, "only the car within 50 m is visible");
            assert_eq!(pair[1].2, 2, "every reported car is judged");
        }
    }

    /// An episode of `s` in `sim` with the ego the simulator drives, no
    /// traffic model and no guard.
    fn run_simulator_driven(sim: &mut FakeSimulator, s: &EpisodeSetup) -> Result<EpisodeResult, SimError> {
        run_episode(sim, EgoDriver::Simulator, &mut (), SafetyFilters::new(None), s, &mut ())
    }

    #[test]
    fn a_simulator_driven_ego_is_read_back_from_the_simulator() {
        let s = setup(150.0, 60.0);
        let mut sim = FakeSimulator::new(&s, vec![]);
        let r = run_simulator_driven(&mut sim, &s).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(r.outcome, Outcome::Collision, "it drove on into the end of its lane");
        assert!(sim.received.iter().all(|c| c.ego.is_none()), "Rust never places it");
        let mut lost = FakeSimulator::new(&s, vec![]);
        lost.ego = None;
        assert!(run_simulator_driven(&mut lost, &s).is_err());
    }

    #[test]
    fn the_imposed_braking_is_zero_when_no_car_reacts_to_the_ego() {
        // Three target-lane cars at constant speeds around an ego that holds
        // its lane: none brakes, so none is braking for the ego, though the
        // one 1.5 m behind its leader would brake on its own IDM.
        let s = setup(20.0, 2.0);
        let at = |id: u32, s_m: f64| FakeCar {
            id: CarId(id),
            s_m,
            speed_mps: 5.0,
            ..FakeCar::default()
        };
        let mut sim = FakeSimulator::new(&s, vec![at(1, 0.0), at(2, 6.3), at(3, 40.0)]);
        let mut hold = Scripted(|_: &WorldView| BicycleInput::default());
        let m = run(&s, &mut sim, &mut hold, &mut ()).metrics;
        assert_eq!(m.imposed_max_decel_mps2, Some(0.0), "{m:?}");
    }

    #[test]
    fn the_median_of_no_one_odd_and_even_samples() {
        assert_eq!(median(&[]), 0.0);
        assert_eq!(median(&[7.0]), 7.0);
        assert_eq!(median(&[3.0, 9.0, 1.0]), 3.0);
        assert_eq!(median(&[4.0, 1.0, 8.0, 2.0]), 3.0);
        assert_eq!(median(&[5.0, 2.0, 9.0, 1.0, 7.0]), 5.0);
        assert_eq!(median(&[6.0, 1.0, 5.0, 2.0, 4.0, 3.0]), 3.5);
    }

    /// Starts an episode of `setup` on `sim` with `driver`, no traffic model.
    fn start<'a>(setup: &EpisodeSetup, sim: &'a mut FakeSimulator, driver: EgoDriver<'a>) -> Episode<'a> {
        Episode::start(
            Box::new(sim),
            driver,
            Box::new(()),
            SafetyFilters::new(None),
            Rc::new(setup.clone()),
            Box::new(()),
        )
        .unwrap_or_else(|e| panic!("{e}"))
    }

    /// The policy is handed the world only once its approach is done, from
    /// the start without one, and never when the simulator drives the ego.
    #[test]
    fn the_policy_acts_next_only_past_the_approach_and_never_when_the_simulator_drives() {
        let mut ramp = setup(0.0, 40.0);
        on_a_loop_ramp(&mut ramp, 6.0);
        let mut sim = FakeSimulator::new(&ramp, Vec::new());
        let mut hold = Scripted(|_: &WorldView| BicycleInput::default());
        let mut episode = start(&ramp, &mut sim, EgoDriver::Rust(&mut hold));
        assert!(!episode.policy_acts_next(), "on its approach");
        let mut ticks = 0;
        while !episode.policy_acts_next() {
            assert!(
                episode.tick().expect("tick").is_none() && ticks < 1000,
                "never left the approach"
            );
            ticks += 1;
        }
        assert!(ticks > 100, "the loop takes a while: {ticks} steps");

        let plain = setup(20.0, 5.0);
        let mut sim = FakeSimulator::new(&plain, Vec::new());
        let mut hold = Scripted(|_: &WorldView| BicycleInput::default());
        assert!(start(&plain, &mut sim, EgoDriver::Rust(&mut hold)).policy_acts_next());
        let mut sim = FakeSimulator::new(&plain, Vec::new());
        assert!(!start(&plain, &mut sim, EgoDriver::Simulator).policy_acts_next());
    }

    #[test]
    fn ending_the_episode_reports_the_simulators_error() {
        let s = setup(20.0, 5.0);
        let mut sim = FakeSimulator::new(&s, Vec::new());
        assert!(start(&s, &mut sim, EgoDriver::Simulator).end().is_ok());
        let mut sim = FakeSimulator {
            fail_end: true,
            ..FakeSimulator::new(&s, Vec::new())
        };
        assert!(start(&s, &mut sim, EgoDriver::Simulator).end().is_err());
    }

    /// The policy's own time is recorded, in µs, on each step it replanned.
    #[test]
    fn the_replan_time_is_recorded_in_microseconds() {
        struct Slow;
        impl EgoPolicy for Slow {
            fn act(&mut self, _: &WorldView) -> BicycleInput {
                std::thread::sleep(Duration::from_millis(2));
                BicycleInput::default()
            }
            fn replanned(&self) -> bool {
                true
            }
        }
        let s = setup(20.0, 0.3);
        let mut sim = FakeSimulator::new(&s, Vec::new());
        let r = run(&s, &mut sim, &mut Slow, &mut ());
        let t = &r.timings;
        assert_eq!(t.replan_us.len(), 3);
        assert!(t.replan_us.iter().all(|us| (2000.0..1e6).contains(us)), "{t:?}");
        // Every step's parts, in µs: the control holds the policy's time.
        assert_eq!((t.control_us.len(), t.sim_step_us.len(), t.observe_us.len()), (3, 3, 3));
        assert!(t.control_us.iter().all(|us| (2000.0..1e6).contains(us)), "{t:?}");
        assert!(
            t.sim_step_us
                .iter()
                .chain(&t.observe_us)
                .all(|us| (0.0..1e6).contains(us)),
            "{t:?}"
        );
    }

    /// A varying leader speed is commanded for the end of each step.
    #[test]
    fn the_queue_leader_is_given_its_speed_for_the_end_of_each_step() {
        let mut s = setup(20.0, 0.5);
        s.leader_speed = Some(crate::traffic::leader::LeaderSpeed::Points {
            start_mps: 5.0,
            points: vec![(1.0, 10.0)],
        });
        let mut sim = FakeSimulator::new(&s, Vec::new());
        let mut hold = Scripted(|_: &WorldView| BicycleInput::default());
        run(&s, &mut sim, &mut hold, &mut ());
        let speeds: Vec<f64> = sim
            .received
            .iter()
            .map(|c| match c.car_speeds[..] {
                [(QUEUE_LEADER, v)] => v,
                ref other => panic!("the leader's speed alone: {other:?}"),
            })
            .collect();
        let expected = [5.5, 6.0, 6.5, 7.0, 7.5];
        assert_eq!(speeds.len(), expected.len());
        for (v, e) in speeds.iter().zip(expected) {
            assert!((v - e).abs() < 1e-9, "{speeds:?}");
        }
    }

    /// Cars of the queue still to enter are inserted behind its tail as the
    /// simulator has it, at their drawn gap, once they fit ahead of the entry point.
    #[test]
    fn waiting_queue_cars_enter_behind_the_tail_at_their_gap() {
        use crate::traffic::feed::{ChainLane, LaneChain, QueueFeed};
        use crate::traffic::queue::QueuedCar;
        let mut s = setup(20.0, 3.0);
        let queue: Vec<QueuedCar> = (0..12)
            .map(|k| QueuedCar {
                id: CarId(k),
                front_s_m: 60.0 - 6.8 * k as f64,
                gap_ahead_m: (k > 0).then_some(2.0),
                idm: crate::vehicle::idm::IdmParams::default(),
            })
            .collect();
        let lanes = LaneChain {
            start_s_m: -1000.0,
            lanes: vec![ChainLane {
                id: "target_0".into(),
                index: 0,
                drawn_length_m: 2000.0,
                length_m: 2000.0,
            }],
        };
        let (placed, feed) = QueueFeed::split(queue, 20.0, 20.0, 4.8, lanes);
        assert_eq!(
            placed.len(),
            9,
            "fronts at 5.6 m and ahead: rears ahead of the entry at 0 m"
        );
        s.feed = feed;
        let cars = placed
            .iter()
            .map(|c| FakeCar {
                id: c.id,
                s_m: c.front_s_m - 2.4,
                speed_mps: 5.0,
                ..FakeCar::default()
            })
            .collect();
        let mut sim = FakeSimulator::new(&s, cars);
        let mut stand = Scripted(|v: &WorldView| BicycleInput {
            accel_mps2: -v.ego.speed_mps * 10.0,
            steer_rad: 0.0,
        });
        run(&s, &mut sim, &mut stand, &mut ());
        let entered: Vec<&FakeCar> = sim.cars.iter().filter(|c| c.id.0 >= 9).collect();
        assert!(!entered.is_empty(), "the tail moved ahead far enough for one more");
        for c in &entered {
            let ahead = sim
                .cars
                .iter()
                .find(|a| a.id.0 == c.id.0 - 1)
                .expect("the car it followed");
            assert!(
                (ahead.s_m - c.s_m - 6.8).abs() < 1e-9,
                "car {} entered {} m behind car {}",
                c.id.0,
                ahead.s_m - c.s_m,
                ahead.id.0
            );
            assert_eq!(c.speed_mps, 5.0);
        }
    }

    /// The traffic model hears once of every car whose kind the simulator reports.
    #[test]
    fn the_traffic_model_meets_each_car_of_known_kind_once() {
        #[derive(Default)]
        struct Meets(Vec<CarId>);
        impl TrafficModel for Meets {
            fn control(&mut self, _: &crate::world::EgoState, _: f64, _: f64, _: &[CarState], _: f64) -> TrafficStep {
                TrafficStep::default()
            }
            fn meet(&mut self, car: CarId, _: &crate::traffic::CarKind) {
                self.0.push(car);
            }
        }
        let s = setup(20.0, 1.0);
        let at = |id: u32, s_m: f64| FakeCar {
            id: CarId(id),
            s_m,
            speed_mps: 5.0,
            ..FakeCar::default()
        };
        let mut sim = FakeSimulator::new(&s, vec![at(1, 0.0), at(2, 40.0)]);
        let kind = crate::traffic::CarKind {
            idm: crate::vehicle::idm::IdmParams::default(),
            vtype: Some("truck".into()),
        };
        sim.kinds.insert(CarId(2), std::sync::Arc::new(kind));
        let mut meets = Meets::default();
        let mut hold = Scripted(|_: &WorldView| BicycleInput::default());
        run_episode(
            &mut sim,
            EgoDriver::Rust(&mut hold),
            &mut meets,
            SafetyFilters::new(None),
            &s,
            &mut (),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(meets.0, vec![CarId(2)]);
    }

    /// SUMO stops an ego it drives at its lane's end, which the road frame
    /// may place a few decimetres beyond: no contact within the tolerance.
    #[test]
    fn a_simulator_driven_ego_just_past_its_lane_end_is_no_contact() {
        let mut s = setup(0.0, 1.0);
        let front = s.road.ego_lane_end_s_m + 0.6 * SUMO_LANE_END_TOLERANCE_M;
        s.ego_start.x_m = front - s.ego_length_m / 2.0;
        s.ego_start.speed_mps = 0.0;
        let run_sumo_driven = |s: &EpisodeSetup| {
            let mut sim = FakeSimulator::new(s, Vec::new());
            run_simulator_driven(&mut sim, s).unwrap_or_else(|e| panic!("{e}"))
        };
        assert_eq!(run_sumo_driven(&s).outcome, Outcome::Timeout);
        s.ego_start.x_m += 0.6 * SUMO_LANE_END_TOLERANCE_M;
        assert_eq!(run_sumo_driven(&s).outcome, Outcome::Collision, "beyond the tolerance");
    }

    /// A road that comes from the south and turns left to the west at the
    /// origin, its zone far along the west leg, and an approach ramp `path`
    /// east of the road's north leg that runs on into the wedge outside the
    /// bend (x > 0, y > 0). There the road frame cannot place a point: every
    /// point of the wedge has the road coordinates of a point on `y = 0`, so
    /// only the world pose as driven (or as the simulator reports it) keeps
    /// the ego on its ramp.
    fn beside_a_bend(path: Vec<(f64, f64)>, start: Pose, timeout_s: f64) -> EpisodeSetup {
        let mut s = setup(0.0, timeout_s);
        s.frame = crate::geom::RoadFrame::new(vec![(0.0, -1000.0), (0.0, 0.0), (-1000.0, 0.0)], 1500.0, true, 3.7)
            .expect("frame");
        let end = *path.last().expect("a path");
        let path = crate::vehicle::path_follow::PathFollower::with_lanes(
            path.into_iter()
                .map(|at| crate::vehicle::path_follow::PathVertex {
                    at,
                    limit_mps: 20.0,
                    half_width_m: 1.85,
                })
                .collect(),
        )
        .expect("path");
        s.approach = Some(Approach::new(path, end));
        s.ego_start = s.road_state(&BicycleState {
            x_m: start.x_m,
            y_m: start.y_m,
            heading_rad: start.heading_rad,
            speed_mps: 5.0,
            steer_rad: 0.0,
        });
        s
    }

    use crate::simulator::Pose;

    #[test]
    fn an_ego_following_its_approach_where_the_road_frame_cannot_place_it_stays_on_its_ramp() {
        let north = std::f64::consts::FRAC_PI_2;
        let start = Pose {
            x_m: 50.0,
            y_m: -30.0,
            heading_rad: north,
        };
        let s = beside_a_bend(vec![(50.0, -60.0), (50.0, 300.0)], start, 12.0);
        let (wedge_s, wedge_d) = s.frame.to_road(50.0, 40.0);
        assert_eq!(
            s.frame.to_world(wedge_s, wedge_d),
            (50.0, 0.0),
            "the frame folds the wedge onto y = 0"
        );
        let mut sim = FakeSimulator::new(&s, Vec::new());
        let mut never = Scripted(|_: &WorldView| panic!("the policy never drives here"));
        let r = run(&s, &mut sim, &mut never, &mut ());
        assert_eq!(r.outcome, Outcome::Timeout, "{r:?}");
        let dev = r.approach_max_dev_m.expect("an approach");
        assert!(dev < 0.1, "on the ramp's centre line: {dev}");
        let at = sim.ego.expect("placed");
        assert!(
            (at.x_m - 50.0).abs() < 0.1 && at.y_m > 20.0,
            "it drove on into the wedge: {at:?}"
        );
    }

    #[test]
    fn a_simulator_driven_ego_is_judged_where_the_simulator_has_it() {
        let start = Pose {
            x_m: 80.0,
            y_m: 20.0,
            heading_rad: 0.0,
        };
        let s = beside_a_bend(vec![(40.0, 20.0), (400.0, 20.0)], start, 3.0);
        let mut sim = FakeSimulator::new(&s, Vec::new());
        sim.ego = Some(start);
        let r = run_simulator_driven(&mut sim, &s).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(r.outcome, Outcome::Timeout, "on its ramp all along: {r:?}");
        assert!(sim.ego.expect("driven").x_m > 90.0, "the simulator drove it on");
    }
}
