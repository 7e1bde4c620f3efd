//! The open road beyond the visible cars. Gaps lie between two visible cars,
//! so an empty target lane, or the stretch behind the last car and ahead of
//! the first, would be no gap at all and the ego would never merge into it.
//! Where such a stretch is at least [`OPEN_STRETCH_EGO_LENGTHS`] ego lengths
//! long, a stand-in car is put at the edge of what the ego sees
//! (`open_road_m` ahead or behind), the size of the ego, at the speed of the
//! nearest visible car (or the traffic's, on an empty lane): a car may be
//! there, unseen. The stand-ins are the planner's alone; in dense traffic
//! (every paper density) no stretch is that long and nothing changes.

use super::params::PlannerParams;
use crate::world::{CarId, CarState, WorldView};

/// The stand-in at the edge of sight ahead.
pub const OPEN_ROAD_AHEAD: CarId = CarId(u32::MAX);
/// The stand-in at the edge of sight behind.
pub const OPEN_ROAD_BEHIND: CarId = CarId(u32::MAX - 1);
/// The shortest open stretch that makes a gap of its own, in ego lengths.
pub const OPEN_STRETCH_EGO_LENGTHS: f64 = 3.0;

/// `view.cars` with the stand-ins where the road is open (sorted by `s`).
pub fn with_open_road(p: &PlannerParams, view: &WorldView) -> Vec<CarState> {
    let (s, l, w) = (view.ego.s_m, view.ego_length_m, view.ego_width_m);
    let stand_in = |id, s_m, speed_mps| CarState {
        id,
        s_m,
        d_m: view.road.target_lane_d_m,
        speed_mps,
        accel_mps2: 0.0,
        length_m: l,
        width_m: w,
    };
    let room = OPEN_STRETCH_EGO_LENGTHS * l;
    let mut cars = Vec::with_capacity(view.cars.len() + 2);
    let behind = stand_in(
        OPEN_ROAD_BEHIND,
        s - p.open_road_m,
        view.cars.first().map_or(view.road.traffic_speed_mps, |c| c.speed_mps),
    );
    if view
        .cars
        .first()
        .is_none_or(|c| c.rear_s_m() - behind.front_s_m() >= room)
    {
        cars.push(behind);
    }
    cars.extend_from_slice(view.cars);
    let ahead = stand_in(
        OPEN_ROAD_AHEAD,
        s + p.open_road_m,
        view.cars.last().map_or(view.road.traffic_speed_mps, |c| c.speed_mps),
    );
    if view
        .cars
        .last()
        .is_none_or(|c| ahead.rear_s_m() - c.front_s_m() >= room)
    {
        cars.push(ahead);
    }
    cars
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{car_at, road};
    use crate::world::EgoState;

    fn view(cars: &[CarState]) -> WorldView<'_> {
        WorldView {
            time_s: 0.0,
            ego: EgoState {
                s_m: 100.0,
                d_m: -1.85,
                speed_mps: 5.0,
                ..EgoState::default()
            },
            ego_length_m: 4.8,
            ego_width_m: 1.9,
            cars,
            road: road(),
        }
    }

    #[test]
    fn an_empty_lane_is_one_gap_between_the_edges_of_sight() {
        let p = PlannerParams::default();
        let cars = with_open_road(&p, &view(&[]));
        assert_eq!(
            cars.iter().map(|c| (c.id, c.s_m)).collect::<Vec<_>>(),
            [(OPEN_ROAD_BEHIND, 50.0), (OPEN_ROAD_AHEAD, 150.0)]
        );
        assert!(cars
            .iter()
            .all(|c| c.speed_mps == road().traffic_speed_mps && c.d_m == road().target_lane_d_m));
    }

    #[test]
    fn a_stand_in_goes_only_where_the_open_stretch_holds_three_ego_lengths() {
        let p = PlannerParams::default();
        // Dense traffic over the whole sight (7.2 m spacing): nothing added.
        let dense: Vec<CarState> = (0..14).map(|i| car_at(i, 53.0 + 7.2 * f64::from(i))).collect();
        assert_eq!(with_open_road(&p, &view(&dense)), dense);
        // One car 10 m ahead: 150 − 2.4 − (110 + 2.4) = 35.2 m ahead of it (a
        // stand-in), 110 − 2.4 − (50 + 2.4) = 55.2 m behind it (another).
        let mut one = car_at(7, 110.0);
        one.speed_mps = 3.0;
        let cars = with_open_road(&p, &view(&[one]));
        assert_eq!(
            cars.iter().map(|c| c.id).collect::<Vec<_>>(),
            [OPEN_ROAD_BEHIND, CarId(7), OPEN_ROAD_AHEAD]
        );
        assert!(
            cars.iter().all(|c| c.speed_mps == 3.0),
            "the nearest visible car's speed"
        );
        // A car 13 m short of the edge ahead (14.4 m needed): no stand-in ahead.
        let near_edge = car_at(8, 150.0 - 2.4 - 2.4 - 13.0);
        assert_eq!(
            with_open_road(&p, &view(&[near_edge])).last().map(|c| c.id),
            Some(CarId(8))
        );
    }
}
