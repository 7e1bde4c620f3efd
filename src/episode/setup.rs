//! What an episode needs from its scenario, and the conversions between the
//! simulator's world frame and the road frame the policies and checks work in.

use crate::geom::RoadFrame;
use crate::scenario::Scenario;
use crate::simulator::{Pose, WorldSnapshot};
use crate::traffic::feed::QueueFeed;
use crate::traffic::leader::LeaderSpeed;
use crate::vehicle::bicycle::{BicycleParams, BicycleState};
use crate::world::{CarState, EgoState, RoadInfo};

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
    /// The parametric queue's car length, m (where its cars enter; every car's
    /// own size comes from the simulator).
    pub car_length_m: f64,
    /// Road facts given to the policy.
    pub road: RoadInfo,
    /// The queue leader's speed over time, when it varies (`None`: it keeps
    /// the traffic speed on its own).
    pub leader_speed: Option<LeaderSpeed>,
    /// The queue's cars not yet in the simulation (`None`: all are in from t = 0).
    pub feed: Option<QueueFeed>,
    /// The traffic's own speed without the ego, m/s, where it is known (a
    /// queue whose leader keeps its speed): the reference of the traffic delay.
    pub reference_speed_mps: Option<f64>,
}

impl EpisodeSetup {
    /// The setup of `scenario`'s episode.
    pub fn from_scenario(sc: &Scenario) -> Self {
        let net = &sc.network;
        let half_ego_lane = net.ego_lane.width_m / 2.0;
        let half_target = net.target_lane().width_m / 2.0;
        Self {
            leader_speed: Some(sc.traffic.leader_speed()).filter(LeaderSpeed::varies),
            feed: None,
            reference_speed_mps: (!sc.traffic.from_routes() && !sc.traffic.leader_speed().varies())
                .then_some(sc.traffic.speed_mps),
            step_s: sc.step_s,
            timeout_s: sc.timeout_s,
            sensing_range_m: sc.sensing_range_m,
            frame: net.frame.clone(),
            bike: sc.ego.bicycle,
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

    /// The road-frame ego state of a bicycle state.
    pub fn ego_state(st: &BicycleState) -> EgoState {
        EgoState {
            s_m: st.x_m,
            d_m: st.y_m,
            heading_rad: st.heading_rad,
            speed_mps: st.speed_mps,
            steer_rad: st.steer_rad,
        }
    }

    /// Whether a car's centre is on the target lane (between the marking and the
    /// target lane's far side): the cars the ego merges among. Cars on other
    /// lanes are still checked for contact.
    pub fn on_target_lane(&self, car: &CarState) -> bool {
        car.d_m > 0.0 && car.d_m < 2.0 * self.road.target_lane_d_m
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
                    length_m: c.length_m,
                    width_m: c.width_m,
                }
            })
            .collect();
        cars.sort_by(|a, b| a.s_m.total_cmp(&b.s_m).then(a.id.cmp(&b.id)));
        cars
    }
}
