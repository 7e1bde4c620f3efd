//! The bounded queue: SUMO holds only the cars that can matter. At t = 0 only
//! the queue's cars from `behind_ego_m` behind the ego forwards are placed;
//! the rest wait here, in queue order, and each enters SUMO behind the queue's
//! current tail — at its own drawn gap and the tail's speed — once there is
//! room for it ahead of the point `behind_ego_m` behind the ego. Cars behind
//! never change what the cars ahead of them do (IDM looks forward only), so in
//! a queue at constant speed every car reaches the ego exactly as if the whole
//! queue had been simulated from the start; in waves the entering cars start
//! from their drawn gap rather than the compressed one. Cars ahead all stay:
//! removing the front car and holding the next at the traffic speed changed
//! merges (SUMO's IDM drifts slightly off the equilibrium computed here, and a
//! held car no longer drifts with it).

use super::queue::QueuedCar;
use crate::world::CarId;
use std::collections::VecDeque;

/// One car for the simulator to add before the next step.
#[derive(Debug, Clone, PartialEq)]
pub struct CarInsertion {
    /// The car.
    pub id: CarId,
    /// Index of the chain lane it enters on (its route starts there).
    pub chain_index: usize,
    /// That lane's id, e.g. `upstream_1`.
    pub lane_id: String,
    /// That lane's index on its edge.
    pub lane_index: u32,
    /// Front bumper's distance from that lane's start, m.
    pub pos_m: f64,
    /// The same place as the road frame's `s` of the front bumper, m.
    pub front_s_m: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
}

/// The chain of lanes the queue drives along (the target lane and the lanes
/// before and after it), upstream first, as the feed places cars on it.
#[derive(Debug, Clone, PartialEq)]
pub struct LaneChain {
    /// Road-frame `s` where the first lane of the chain starts, m.
    pub start_s_m: f64,
    /// The lanes, upstream first (never empty).
    pub lanes: Vec<ChainLane>,
}

/// One lane of a [`LaneChain`].
#[derive(Debug, Clone, PartialEq)]
pub struct ChainLane {
    /// SUMO's lane id.
    pub id: String,
    /// Its index on its edge.
    pub index: u32,
    /// The length of its drawn shape (the road frame's measure), m.
    pub drawn_length_m: f64,
    /// Its length as SUMO measures positions on it (netconvert may make it
    /// differ from the drawn shape's), m.
    pub length_m: f64,
}

impl LaneChain {
    /// The lane (its place in `lanes`) and the position on it as SUMO measures
    /// it, m, of the road-frame point `s_m` (clamped into the chain).
    pub fn locate(&self, s_m: f64) -> (usize, f64) {
        let mut start = self.start_s_m;
        for (i, l) in self.lanes.iter().enumerate() {
            let len = l.drawn_length_m;
            if s_m < start + len || i + 1 == self.lanes.len() {
                let scale = if len > 0.0 { l.length_m / len } else { 1.0 };
                return (i, (s_m - start).clamp(0.0, len) * scale);
            }
            start += len;
        }
        unreachable!("a lane chain is never empty")
    }
}

/// The queue's cars not yet in SUMO and where they enter.
#[derive(Debug, Clone)]
pub struct QueueFeed {
    /// Waiting cars, the next to enter first.
    pending: VecDeque<QueuedCar>,
    /// The car now last in SUMO's queue; the next one enters behind it.
    tail: CarId,
    /// Cars enter no further back than this behind the ego's centre, m.
    behind_ego_m: f64,
    /// Car length, m.
    car_length_m: f64,
    lanes: LaneChain,
}

impl QueueFeed {
    /// Splits `queue` (leader first) into the cars placed at t = 0 — every car
    /// whose rear is ahead of `behind_ego_m` behind `ego_s_m` — and the feed of
    /// the rest (`None` when nothing waits).
    pub fn split(
        queue: Vec<QueuedCar>,
        ego_s_m: f64,
        behind_ego_m: f64,
        car_length_m: f64,
        lanes: LaneChain,
    ) -> (Vec<QueuedCar>, Option<QueueFeed>) {
        let edge = ego_s_m - behind_ego_m;
        let placed = queue
            .iter()
            .take_while(|c| c.front_s_m - car_length_m >= edge)
            .count()
            .max(1);
        let mut placed_cars = queue;
        let pending: VecDeque<QueuedCar> = placed_cars.split_off(placed).into();
        if pending.is_empty() {
            return (placed_cars, None);
        }
        let tail = placed_cars[placed_cars.len() - 1].id;
        let feed = QueueFeed {
            pending,
            tail,
            behind_ego_m,
            car_length_m,
            lanes,
        };
        (placed_cars, Some(feed))
    }

    /// The car now last in the queue (whose state [`QueueFeed::due`] needs).
    pub fn tail(&self) -> CarId {
        self.tail
    }

    /// Cars waiting to enter.
    pub fn pending(&self) -> usize {
        self.pending.len()
    }

    /// The cars that enter now, given the ego's centre `ego_s_m` and the
    /// tail's front `tail_front_s_m` (m) and speed (m/s): each behind the one
    /// before at its drawn gap, while it fits ahead of the entry point.
    pub fn due(&mut self, ego_s_m: f64, tail_front_s_m: f64, tail_speed_mps: f64) -> Vec<CarInsertion> {
        let edge = ego_s_m - self.behind_ego_m;
        let mut front = tail_front_s_m;
        let mut out = Vec::new();
        while let Some(next) = self.pending.front() {
            let at = front - self.car_length_m - next.gap_ahead_m.unwrap_or(0.0);
            if at - self.car_length_m < edge {
                break;
            }
            let (chain_index, pos_m) = self.lanes.locate(at);
            let lane = &self.lanes.lanes[chain_index];
            out.push(CarInsertion {
                id: next.id,
                chain_index,
                lane_id: lane.id.clone(),
                lane_index: lane.index,
                pos_m,
                front_s_m: at,
                speed_mps: tail_speed_mps,
            });
            self.tail = next.id;
            front = at;
            self.pending.pop_front();
        }
        out
    }

    /// The tail is gone from the simulation (it cannot be followed): nothing more enters.
    pub fn stop(&mut self) {
        self.pending.clear();
    }
}
