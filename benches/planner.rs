//! Planner speed on a dense-traffic world with 11 visible cars (paper: "usually 11
//! traffic vehicles on the screen"): the gap tree at depth 1, 2, 3; the matrix
//! game of 4 ego × 2 traffic intentions; one whole replan in each interaction
//! mode (single, all-gaps, joint); the joint game alone.

use criterion::{criterion_group, criterion_main, Criterion};
use densemerge::planner::game;
use densemerge::planner::gaps;
use densemerge::planner::intentions::EgoModel;
use densemerge::planner::params::{InteractionMode, PlannerParams};
use densemerge::planner::rollout::SimWorld;
use densemerge::planner::tree::{self, TreeInput};
use densemerge::planner::GameTreePlanner;
use densemerge::vehicle::bicycle::{BicycleParams, BicycleState};
use densemerge::world::{CarState, EgoState, RoadInfo, WorldView};
use std::hint::black_box;

fn cars() -> Vec<CarState> {
    // 4.8 m mean gaps with a little variation, ego near the middle.
    let gaps = [4.1, 5.3, 4.6, 5.5, 4.2, 4.9, 5.1, 4.4, 5.2, 4.7];
    let mut s = 20.0;
    let mut out = vec![];
    for (i, g) in std::iter::once(&0.0).chain(gaps.iter()).enumerate() {
        s += if i == 0 { 0.0 } else { 4.8 + g };
        out.push(CarState {
            id: densemerge::world::CarId(100 - i as u32),
            s_m: s,
            d_m: 1.85,
            speed_mps: 5.0,
            accel_mps2: 0.0,
            length_m: 4.8,
            width_m: 1.9,
        });
    }
    out
}

fn road() -> RoadInfo {
    RoadInfo {
        ego_lane_d_m: -1.85,
        target_lane_d_m: 1.85,
        ego_lane_end_s_m: 200.0,
        traffic_speed_mps: 5.0,
        speed_limit_mps: 13.89,
    }
}

fn tree_input(p: &PlannerParams, cars: &[CarState], ego_s: f64) -> (TreeInput, Vec<f64>) {
    let g = gaps::gaps(cars);
    let base = g
        .iter()
        .map(|g| 0.5 * gaps::p_gap(p, g.length_m, 4.8) / p.merge_prior)
        .collect();
    let mut dist = vec![g
        .iter()
        .map(|x| gaps::p_distance(p, x.centre_s_m, ego_s))
        .collect::<Vec<_>>()];
    for r in &g {
        dist.push(
            g.iter()
                .map(|x| gaps::p_distance(p, x.centre_s_m, r.centre_s_m))
                .collect(),
        );
    }
    (
        TreeInput { base, dist },
        g.iter().map(|x| x.centre_s_m - ego_s).collect(),
    )
}

fn bench(c: &mut Criterion) {
    let p = PlannerParams::default();
    let cars = cars();
    let ego_s = 70.0;
    let (input, offsets) = tree_input(&p, &cars, ego_s);
    for depth in [1, 2, 3] {
        c.bench_function(&format!("gap_tree_depth_{depth}"), |b| {
            b.iter(|| tree::search(black_box(&input), &p, depth, &offsets))
        });
    }
    let model = EgoModel {
        bike: BicycleParams::default(),
        length_m: 4.8,
        width_m: 1.9,
        road: road(),
    };
    let ego = BicycleState {
        x_m: ego_s,
        y_m: -0.9,
        speed_mps: 5.0,
        ..Default::default()
    };
    let world = SimWorld::new(&p, ego, &cars);
    let f = cars.iter().rposition(|c| c.s_m < ego_s).unwrap_or(0);
    c.bench_function("matrix_game_4x2", |b| {
        b.iter(|| game::play(&p, &model, black_box(&world), f, f + 1, [0.5, 0.5, 0.0], 0.1))
    });
    let view = WorldView {
        time_s: 0.0,
        ego: EgoState {
            s_m: ego_s,
            d_m: -0.9,
            speed_mps: 5.0,
            ..Default::default()
        },
        ego_length_m: 4.8,
        ego_width_m: 1.9,
        cars: &cars,
        road: road(),
    };
    let mut planner = GameTreePlanner::new(p.clone(), 2, BicycleParams::default(), 0.1, Box::new(()));
    c.bench_function("replan_depth_2", |b| b.iter(|| planner.replan(black_box(&view))));
    let mut planner3 = GameTreePlanner::new(p.clone(), 3, BicycleParams::default(), 0.1, Box::new(()));
    c.bench_function("replan_depth_3", |b| b.iter(|| planner3.replan(black_box(&view))));
    for mode in [InteractionMode::AllGaps, InteractionMode::Joint] {
        let mut params = p.clone();
        params.ablation.interaction = mode;
        let mut planner = GameTreePlanner::new(params, 2, BicycleParams::default(), 0.1, Box::new(()));
        c.bench_function(&format!("replan_depth_2_{}", mode), |b| {
            b.iter(|| planner.replan(black_box(&view)))
        });
    }
    let probs = vec![[0.5, 0.5]; cars.len()];
    let (_, work) = densemerge::planner::joint::play(&p, &model, &world, (f, f + 1), &probs, 0.1);
    eprintln!(
        "joint game, {} cars: {} simulations for {} joint outcomes",
        cars.len(),
        work.simulations,
        work.outcomes
    );
    c.bench_function("joint_game_11_cars", |b| {
        b.iter(|| densemerge::planner::joint::play(&p, &model, black_box(&world), (f, f + 1), &probs, 0.1))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
