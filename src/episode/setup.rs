//! What an episode needs from its scenario, and the conversions between the
//! simulator's world frame and the road frame the policies and checks work in.

use super::road_area::{keep_off_the_marking, Approach, RoadArea, ALONG_THE_ROAD_RAD};
use crate::geom::contact::reach_d_m;
use crate::geom::RoadFrame;
use crate::scenario::Scenario;
use crate::simulator::{Pose, WorldSnapshot};
use crate::traffic::feed::QueueFeed;
use crate::traffic::leader::LeaderSpeed;
use crate::vehicle::bicycle::{BicycleParams, BicycleState};
use crate::vehicle::path_follow::PathFollower;
use crate::world::{CarState, EgoState, RoadInfo};

/// How near the ego lane's centre the ego has settled at the end of its approach, m.
pub const SETTLED_D_M: f64 = 0.3;
/// How near the road's direction it has settled, rad.
pub const SETTLED_HEADING_RAD: f64 = 0.05;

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
    /// The ego's approach to the merge zone along its route (`ego.route`, e.g.
    /// an on-ramp), in the road frame, continuing along the ego lane: until the
    /// ego's centre reaches the zone the ego follows it, and its policy drives
    /// it from there (`None`: it starts in the zone).
    pub approach: Option<Approach>,
    /// The lanes the ego may drive on besides its approach's.
    pub road_area: RoadArea,
}

impl EpisodeSetup {
    /// The setup of `scenario`'s episode.
    pub fn from_scenario(sc: &Scenario) -> Self {
        let net = &sc.network;
        let mut vertices = net.approach_vertices();
        let before_zone = (net.frame.start_s_m(), net.ego_lane_start_s_m);
        keep_off_the_marking(&mut vertices, &net.frame, sc.ego.width_m / 2.0, before_zone);
        let approach = PathFollower::with_lanes(vertices).map(|p| Approach::new(p, net.ego_lane_start()));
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
            ego_start: Self::ego_start_of(sc, &net.frame, approach.as_ref()),
            approach,
            road_area: RoadArea {
                ego_lane_s_m: (net.ego_lane_start_s_m, net.ego_lane_end_s_m),
                ego_lane_width_m: net.ego_lane.width_m,
                target_s_m: (net.frame.start_s_m(), net.frame.end_s_m()),
                target_lane_width_m: net.target_lane().width_m,
            },
            car_length_m: sc.traffic.car_length_m,
            road: RoadInfo {
                ego_lane_d_m: -half_ego_lane,
                target_lane_d_m: half_target,
                ego_lane_end_s_m: net.ego_lane_end_s_m,
                traffic_speed_mps: sc.traffic.speed_mps,
                speed_limit_mps: net.ego_lane.speed_mps,
            },
        }
    }

    /// The ego at t = 0: `ego.depart_pos_m` along its approach (front bumper;
    /// default: its length) at `ego.depart_speed_mps`, else `ego.start_offset_m`
    /// into the zone in the middle of the ego lane at the traffic's speed.
    fn ego_start_of(sc: &Scenario, frame: &RoadFrame, approach: Option<&Approach>) -> BicycleState {
        let e = &sc.ego;
        match approach {
            Some(a) => {
                let at = a.path.point_at(Self::approach_start_arc_m(sc));
                let (s, d) = frame.to_road(at.x_m, at.y_m);
                BicycleState {
                    x_m: s,
                    y_m: d,
                    heading_rad: frame.heading_to_road(s, at.heading_rad),
                    speed_mps: e.depart_speed_mps.unwrap_or(sc.traffic.speed_mps),
                    steer_rad: 0.0,
                }
            }
            None => BicycleState {
                x_m: sc.network.ego_lane_start_s_m + e.start_offset_m + e.length_m / 2.0,
                y_m: -sc.network.ego_lane.width_m / 2.0,
                heading_rad: 0.0,
                speed_mps: sc.traffic.speed_mps,
                steer_rad: 0.0,
            },
        }
    }

    /// Where the ego's centre departs along its approach, m of arc length.
    fn approach_start_arc_m(sc: &Scenario) -> f64 {
        let e = &sc.ego;
        e.depart_pos_m.unwrap_or(e.length_m) - e.length_m / 2.0
    }

    /// Where the ego's centre starts along its approach, m of arc length (0 without one).
    pub fn approach_start_m(&self) -> f64 {
        let at = self.world_pose(&self.ego_start);
        self.approach.as_ref().map_or(0.0, |a| a.path.project(at.x_m, at.y_m))
    }

    /// Whether the ego, `along_m` along its approach, is within two ego
    /// lengths of the zone or past it (always, without an approach): where
    /// its body over the marking is over the target lane.
    pub fn near_zone(&self, along_m: f64) -> bool {
        self.approach
            .as_ref()
            .is_none_or(|a| along_m >= a.zone_arc_m - 2.0 * self.ego_length_m)
    }

    /// Whether the ego, `along_m` along its approach, is still on it: before
    /// the zone, or in it but not yet settled on the ego lane (within
    /// [`SETTLED_D_M`] of its centre and [`SETTLED_HEADING_RAD`] of its
    /// direction), for at most two ego lengths; and never once a corner of its
    /// body reaches over the marking while it drives along the road or near
    /// the zone (the policy drives from there; a ramp may cross the road on a
    /// bridge elsewhere).
    pub fn approaching(&self, ego: &BicycleState, along_m: f64) -> bool {
        let Some(a) = &self.approach else {
            return false;
        };
        let along_the_road = self.near_zone(along_m) || ego.heading_rad.abs() < ALONG_THE_ROAD_RAD;
        if along_m >= a.zone_arc_m + 2.0 * self.ego_length_m
            || (along_the_road && reach_d_m(ego.y_m, ego.heading_rad, self.ego_length_m, self.ego_width_m) > 0.0)
        {
            return false;
        }
        let settled =
            (ego.y_m - self.road.ego_lane_d_m).abs() < SETTLED_D_M && ego.heading_rad.abs() < SETTLED_HEADING_RAD;
        along_m < a.zone_arc_m || !settled
    }

    /// A road-frame bicycle state in world coordinates (the approach drives there).
    pub fn world_state(&self, st: &BicycleState) -> BicycleState {
        let pose = self.world_pose(st);
        BicycleState {
            x_m: pose.x_m,
            y_m: pose.y_m,
            heading_rad: pose.heading_rad,
            steer_rad: st.steer_rad * self.frame.steer_sign(),
            ..*st
        }
    }

    /// A world-coordinate bicycle state in the road frame.
    pub fn road_state(&self, w: &BicycleState) -> BicycleState {
        let (s, d) = self.frame.to_road(w.x_m, w.y_m);
        BicycleState {
            x_m: s,
            y_m: d,
            heading_rad: self.frame.heading_to_road(s, w.heading_rad),
            steer_rad: w.steer_rad * self.frame.steer_sign(),
            ..*w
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

    /// The ego state of a road-frame ego (the inverse of [`EpisodeSetup::ego_state`]).
    pub fn bicycle_state(ego: &EgoState) -> BicycleState {
        BicycleState {
            x_m: ego.s_m,
            y_m: ego.d_m,
            heading_rad: ego.heading_rad,
            speed_mps: ego.speed_mps,
            steer_rad: ego.steer_rad,
        }
    }

    /// What the ego at `ego_s_m` sees of `cars` (sorted by `s`; the order is
    /// kept): the target-lane cars within the sensing range.
    pub fn sensed(&self, ego_s_m: f64, cars: &[CarState]) -> Vec<CarState> {
        cars.iter()
            .filter(|c| (c.s_m - ego_s_m).abs() <= self.sensing_range_m && self.on_target_lane(c))
            .copied()
            .collect()
    }

    /// Whether a car's centre is on the target lane (between the marking and the
    /// target lane's far side): the cars the ego merges among. Cars on other
    /// lanes are still checked for contact.
    pub fn on_target_lane(&self, car: &CarState) -> bool {
        car.d_m > 0.0 && car.d_m < 2.0 * self.road.target_lane_d_m
    }

    /// The road-frame heading of each of `cars` (as [`Self::cars_in_road_frame`]
    /// made them from `snap`), rad.
    pub fn car_headings(&self, snap: &WorldSnapshot, cars: &[CarState]) -> Vec<f64> {
        let by_id: std::collections::BTreeMap<_, _> = snap.cars.iter().map(|c| (c.id, c.pose.heading_rad)).collect();
        cars.iter()
            .map(|c| by_id.get(&c.id).map_or(0.0, |&h| self.frame.heading_to_road(c.s_m, h)))
            .collect()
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
