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
use crate::network::MergeNetwork;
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
    network: MergeNetwork,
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
        network: &MergeNetwork,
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
            network: network.clone(),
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
            let lane = self.network.locate(at);
            out.push(CarInsertion {
                id: next.id,
                chain_index: lane.chain_index,
                lane_id: lane.lane.id.clone(),
                lane_index: lane.lane.index,
                pos_m: lane.pos_m,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seeds;
    use crate::traffic::queue::{build_queue, TrafficSpec};
    use std::path::Path;

    fn bundled() -> MergeNetwork {
        let net = Path::new(env!("CARGO_MANIFEST_DIR")).join("sumo_nets/merge/merge.net.xml");
        MergeNetwork::load(&net, "merge_0", "merge_1").unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn the_fed_queue_is_the_whole_queue_entering_at_the_edge() {
        let net = bundled();
        let spec = TrafficSpec {
            gap_mean_m: 2.4,
            gap_noise_m: 0.4,
            ..TrafficSpec::default()
        };
        let queue = build_queue(&spec, 260.0, -600.0, &mut seeds::stream(3, "traffic"));
        let (placed, feed) = QueueFeed::split(queue.clone(), 2.4, 64.0, 4.8, &net);
        let mut feed = feed.unwrap_or_else(|| panic!("cars wait"));
        assert!(placed.iter().all(|c| c.front_s_m - 4.8 >= 2.4 - 64.0));
        assert_eq!(placed.len() + feed.pending(), queue.len());
        assert_eq!(feed.tail(), placed[placed.len() - 1].id);
        // The queue moves at 5 m/s; the ego stands. Each car enters exactly
        // where the whole queue would have it by then.
        let front_at = |id: CarId, t: f64| {
            queue
                .iter()
                .find(|c| c.id == id)
                .map_or(f64::NAN, |c| c.front_s_m + 5.0 * t)
        };
        let mut entered = Vec::new();
        for k in 1..=400 {
            let t = k as f64 * 0.1;
            for ins in feed.due(2.4, front_at(feed.tail(), t), 5.0) {
                let expected = front_at(ins.id, t);
                let lane = net.locate(expected);
                assert_eq!((ins.chain_index, ins.lane_index), (lane.chain_index, lane.lane.index));
                assert!((ins.pos_m - lane.pos_m).abs() < 1e-9, "{ins:?} vs {expected}");
                assert_eq!(ins.speed_mps, 5.0);
                assert!(
                    expected - 4.8 >= 2.4 - 64.0 - 1e-9,
                    "entered behind the edge: {expected}"
                );
                assert!(expected - 4.8 < 2.4 - 64.0 + 0.5 + 1e-9, "entered late: {expected}");
                entered.push(ins.id.0);
            }
        }
        assert!(entered.len() > 20, "{}", entered.len());
        assert!(
            entered.windows(2).all(|w| w[1] == w[0] + 1),
            "in queue order: {entered:?}"
        );
    }

    #[test]
    fn a_standing_queue_lets_nobody_in_and_a_lost_tail_stops_the_feed() {
        let net = bundled();
        let queue = build_queue(&TrafficSpec::default(), 260.0, -600.0, &mut seeds::stream(4, "traffic"));
        let (placed, feed) = QueueFeed::split(queue, 2.4, 64.0, 4.8, &net);
        let mut feed = feed.unwrap_or_else(|| panic!("cars wait"));
        let tail_front = placed[placed.len() - 1].front_s_m;
        assert!(feed.due(2.4, tail_front, 0.0).is_empty());
        let waiting = feed.pending();
        feed.stop();
        assert_eq!((feed.pending(), waiting > 0), (0, true));
        assert!(feed.due(2.4, tail_front + 100.0, 5.0).is_empty());
    }
}
