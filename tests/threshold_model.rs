//! The stochastic threshold model in the real SUMO, with scripted ego motions:
//! the four cars of the paper's behaviour figure, modes switching both ways,
//! hand-back to SUMO without a speed jump, and reproducible traces.

mod common;

use densemerge::episode::{DecisionRecord, EgoDriver, FnDecisionObserver, SafetyFilters};
use densemerge::policy::Scripted;
use densemerge::runner::{run_in_sumo, traffic_queue, RunOptions};
use densemerge::scenario::Scenario;
use densemerge::traffic::rear_car::{ThresholdSource, ThresholdTraffic};
use densemerge::traffic::threshold::{Mode, Thresholds};
use densemerge::vehicle::bicycle::BicycleInput;
use densemerge::vehicle::tracking::{accel_towards_point, steer_towards_offset, TrackingGains};
use densemerge::world::CarId;
use densemerge::world::WorldView;
use std::collections::BTreeMap;
use std::process::Command;

/// One step as the traffic model saw and decided it.
#[derive(Debug, Clone)]
struct Seen {
    time_s: f64,
    rear: Option<(CarId, Mode, f64)>,
    releases: Vec<CarId>,
    handing_back: Vec<CarId>,
    /// index → (speed, reported acceleration, gap to the car ahead)
    cars: BTreeMap<CarId, (f64, f64, Option<f64>)>,
}

/// Runs `sc` with every car's thresholds fixed to `th` and an ego that stays just
/// behind the leader it starts beside (so it stays aligned between two cars) while
/// steering to the lateral offset `offset(t)`.
fn scripted(sc: &Scenario, th: Thresholds, seconds: f64, offset: impl Fn(f64) -> f64) -> Vec<Seen> {
    scripted_with_shift(sc, th, seconds, offset, |_| 0.0)
}

/// As [`scripted`], the ego's longitudinal target moved `shift(t)` metres ahead.
fn scripted_with_shift(
    sc: &Scenario,
    th: Thresholds,
    seconds: f64,
    offset: impl Fn(f64) -> f64,
    shift: impl Fn(f64) -> f64,
) -> Vec<Seen> {
    let sc = common::with(sc, |raw| raw.timeout_s = seconds);
    let seed = 4;
    let bike = sc.ego().bicycle;
    let gains = TrackingGains::default();
    let mut leader: Option<CarId> = None;
    let mut ego = Scripted(|v: &WorldView| {
        let e = v.ego;
        let lead = *leader.get_or_insert_with(|| {
            v.cars
                .iter()
                .find(|c| c.s_m > e.s_m)
                .map(|c| c.id)
                .expect("a car ahead")
        });
        let accel = v.cars.iter().find(|c| c.id == lead).map_or(0.0, |l| {
            accel_towards_point(
                &gains,
                e.s_m,
                e.speed_mps,
                l.rear_s_m() - 0.5 - v.ego_length_m / 2.0 + shift(v.time_s),
                l.speed_mps,
            )
        });
        BicycleInput {
            accel_mps2: accel,
            steer_rad: steer_towards_offset(&bike, &gains, e.d_m, e.heading_rad, e.speed_mps, offset(v.time_s)),
        }
    });
    let mut traffic = ThresholdTraffic::new(
        sc.threshold().clone(),
        ThresholdSource::Fixed(th),
        &traffic_queue(&sc, seed),
    );
    let mut seen = Vec::new();
    let mut obs = FnDecisionObserver(|r: &DecisionRecord| {
        let cars = r
            .visible
            .iter()
            .enumerate()
            .map(|(i, c)| {
                (
                    c.id,
                    (
                        c.speed_mps,
                        c.accel_mps2,
                        r.visible.get(i + 1).map(|l| l.rear_s_m() - c.front_s_m()),
                    ),
                )
            })
            .collect();
        seen.push(Seen {
            time_s: r.time_s,
            rear: r.traffic.rear.map(|d| (d.car, d.mode, d.accel_mps2)),
            releases: r.traffic.releases.clone(),
            handing_back: r.traffic.handing_back.clone(),
            cars,
        });
    });
    run_in_sumo(
        &sc,
        seed,
        &RunOptions::default(),
        EgoDriver::Rust(&mut ego),
        &mut traffic,
        SafetyFilters::new(None),
        &mut obs,
    )
    .expect("episode runs");
    seen
}

fn th(reaction_m: f64, yield_m: f64) -> Thresholds {
    Thresholds { reaction_m, yield_m }
}

/// The car that is rear once the ego has reached its offset, and the steps while it is.
fn first_reacting_rear(seen: &[Seen], after_s: f64) -> (CarId, Vec<&Seen>) {
    let car = seen
        .iter()
        .find(|s| s.time_s >= after_s)
        .and_then(|s| s.rear)
        .map(|r| r.0)
        .expect("a rear car");
    (
        car,
        seen.iter().filter(|s| s.rear.is_some_and(|r| r.0 == car)).collect(),
    )
}

fn gap_of(s: &Seen, car: CarId) -> f64 {
    s.cars[&car].2.expect("a car ahead")
}

#[test]
fn figure_car_1_reacts_and_accelerates_to_block() {
    let sc = common::bundled("gap-4.8.toml");
    let seen = scripted(&sc, th(-1.2, 1.0), 8.0, |_| -0.6);
    let (car, rear) = first_reacting_rear(&seen, 3.0);
    assert!(rear.iter().any(|s| s.rear.is_some_and(|r| r.1 == Mode::Block)));
    assert!(
        rear.iter().all(|s| s.rear.is_some_and(|r| r.1 != Mode::Yield)),
        "never yields"
    );
    let blocking: Vec<_> = rear
        .iter()
        .filter(|s| s.rear.is_some_and(|r| r.1 == Mode::Block))
        .collect();
    let max_accel = blocking.iter().map(|s| s.cars[&car].1).fold(f64::MIN, f64::max);
    assert!(max_accel > 0.5, "accelerates (SUMO reports {max_accel} m/s²)");
    let (g0, g1) = (gap_of(blocking[0], car), gap_of(blocking[blocking.len() - 1], car));
    assert!(g1 < g0 - 1.0, "closes its gap: {g0:.2} → {g1:.2} m");
}

#[test]
fn figure_car_2_does_not_react() {
    let sc = common::bundled("gap-4.8.toml");
    let seen = scripted(&sc, th(0.3, 1.0), 8.0, |_| -0.6);
    let (car, rear) = first_reacting_rear(&seen, 3.0);
    assert!(rear.iter().all(|s| s.rear.is_some_and(|r| r.1 == Mode::Ignore)));
    let gaps: Vec<f64> = rear.iter().map(|s| gap_of(s, car)).collect();
    let spread = gaps.iter().fold(f64::MIN, |a, &b| a.max(b)) - gaps.iter().fold(f64::MAX, |a, &b| a.min(b));
    assert!(spread < 0.05, "drives on as usual: gap varies by {spread} m");
    assert!(rear.iter().all(|s| s.cars[&car].1.abs() < 0.05));
}

#[test]
fn figure_car_3_yields() {
    let sc = common::bundled("gap-4.8.toml");
    let seen = scripted(&sc, th(-1.2, -1.0), 8.0, |_| -0.6);
    let (car, rear) = first_reacting_rear(&seen, 3.0);
    let yielding: Vec<_> = rear
        .iter()
        .filter(|s| s.rear.is_some_and(|r| r.1 == Mode::Yield))
        .collect();
    assert!(!yielding.is_empty());
    let min_accel = yielding.iter().map(|s| s.cars[&car].1).fold(f64::MAX, f64::min);
    assert!(min_accel < -0.5, "decelerates (SUMO reports {min_accel} m/s²)");
    let (g0, g1) = (gap_of(yielding[0], car), gap_of(yielding[yielding.len() - 1], car));
    assert!(g1 > g0 + 1.0, "its gap to its leader grows: {g0:.2} → {g1:.2} m");
}

#[test]
fn figure_car_4_blocks_then_backs_off() {
    let sc = common::bundled("gap-4.8.toml");
    let seen = scripted(&sc, th(-1.2, -0.3), 10.0, |t| if t < 4.0 { -0.6 } else { -0.1 });
    let (car, rear) = first_reacting_rear(&seen, 2.5);
    let modes: Vec<Mode> = rear.iter().filter_map(|s| s.rear.map(|r| r.1)).collect();
    let first_block = modes.iter().position(|&m| m == Mode::Block).expect("blocks first");
    let first_yield = modes.iter().position(|&m| m == Mode::Yield).expect("then yields");
    assert!(first_block < first_yield);
    let accel_at = |i: usize| rear.get(i + 1).map_or(0.0, |s| s.cars[&car].1);
    assert!(
        (first_block..first_yield).any(|i| accel_at(i) > 0.3),
        "moves forward while blocking"
    );
    assert!((first_yield..modes.len()).any(|i| accel_at(i) < -0.5), "then backs off");
}

#[test]
fn modes_switch_both_ways() {
    let sc = common::bundled("gap-4.8.toml");
    // Over towards the marking, further, then back into the ego lane.
    let path = |t: f64| match t {
        t if t < 3.0 => -0.8,
        t if t < 6.0 => -0.2,
        t if t < 9.0 => -0.8,
        _ => -1.85,
    };
    let seen = scripted(&sc, th(-1.0, -0.5), 13.0, path);
    let modes: Vec<Mode> = seen.iter().filter_map(|s| s.rear.map(|r| r.1)).collect();
    let transitions: std::collections::BTreeSet<(Mode, Mode)> = modes
        .windows(2)
        .filter(|w| w[0] != w[1])
        .map(|w| (w[0], w[1]))
        .collect();
    for t in [
        (Mode::Ignore, Mode::Block),
        (Mode::Block, Mode::Yield),
        (Mode::Yield, Mode::Block),
        (Mode::Block, Mode::Ignore),
    ] {
        assert!(transitions.contains(&t), "missing {t:?} in {transitions:?}");
    }
    assert_eq!(
        modes.last(),
        Some(&Mode::Ignore),
        "ends ignoring the ego back in its lane"
    );
}

#[test]
fn a_released_car_goes_back_to_sumo_without_a_speed_jump() {
    let sc = common::bundled("gap-4.8.toml");
    // Block behind the ego, then the ego drives ahead past its leader: the
    // blocking car stops being the rear car and is handed back.
    let seen = scripted_with_shift(&sc, th(-1.2, 1.0), 14.0, |_| -0.6, |t| if t < 6.0 { 0.0 } else { 12.0 });
    let speed = |k: usize, car: CarId| seen.get(k).and_then(|s| s.cars.get(&car)).map(|c| c.0);
    let mut handed_back = 0;
    for (k, s) in seen.iter().enumerate() {
        // While Rust drives a former rear car on its own IDM, its speed changes
        // by at most the model's bounds.
        for &car in &s.handing_back {
            if let (Some(a), Some(b)) = (speed(k, car), speed(k + 1, car)) {
                assert!(
                    (b - a).abs() <= sc.threshold().max_decel_mps2 * sc.step_s() + 1e-6,
                    "{car}: {a} → {b}"
                );
            }
        }
        // The first steps under SUMO's own IDM again change its speed only a little.
        for &car in &s.releases {
            let v: Vec<f64> = (k..k + 3).filter_map(|i| speed(i, car)).collect();
            for pair in v.windows(2) {
                assert!((pair[1] - pair[0]).abs() <= 0.1, "{car} handed back with a jump: {v:?}");
            }
            handed_back += 1;
        }
    }
    assert!(handed_back >= 1, "the blocking car was handed back");
    assert!(
        seen.iter().any(|s| !s.handing_back.is_empty()),
        "after settling on its own IDM"
    );
}

#[test]
fn same_seed_same_thresholds_and_identical_trace() {
    let dir = tempfile::tempdir().expect("dir");
    let scenario = common::root().join("scenarios/gap-9.6.toml");
    let mut traces = Vec::new();
    for i in 0..2 {
        let trace = dir.path().join(format!("trace{i}.csv"));
        let status = Command::new(env!("CARGO_BIN_EXE_densemerge"))
            .arg("run")
            .arg(&scenario)
            .args(["--seed", "2", "--out"])
            .arg(dir.path().join(format!("row{i}.csv")))
            .arg("--trace")
            .arg(&trace)
            .status()
            .expect("binary runs");
        assert!(status.success());
        traces.push(std::fs::read(&trace).expect("trace written"));
    }
    assert_eq!(traces[0], traces[1]);
    let text = String::from_utf8_lossy(&traces[0]);
    assert!(text.starts_with("time_s,car,role,mode,reaction_m,yield_m,ego_s_m,ego_d_m"));
    assert!(text.lines().any(|l| l.contains(",rear,")), "a rear car appears");
    let sc = common::bundled("gap-9.6.toml");
    let a = ThresholdSource::PerCar {
        seed: 2,
        params: sc.threshold().clone(),
    };
    assert_eq!(a.of(CarId(5), None), a.of(CarId(5), None));
    assert_ne!(
        a.of(CarId(5), None),
        ThresholdSource::PerCar {
            seed: 3,
            params: sc.threshold().clone()
        }
        .of(CarId(5), None)
    );
}
