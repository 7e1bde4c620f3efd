//! C-IDM (`traffic.model = "c-idm"`) in the real SUMO: with every car
//! cooperating (c = 1), the target-lane cars behind an ego that will reach the
//! end of its lane before them are driven from Rust and brake for it; with
//! c = 0 nobody is, and the traffic is SUMO's alone.

mod common;

use densemerge::episode::{DecisionRecord, EgoDriver, FnDecisionObserver, Outcome};
use densemerge::policy::Scripted;
use densemerge::runner::{make_filters, make_traffic, run_in_sumo, RunOptions};
use densemerge::scenario::TrafficModelKind;
use densemerge::vehicle::bicycle::BicycleInput;
use densemerge::world::WorldView;

/// Driven overrides over an episode in which the ego keeps its lane at 7 m/s
/// beside the 5 m/s queue (it gets to the merge point first), with c fixed.
fn overrides_with(c: f64) -> usize {
    let sc = common::with(&common::bundled("gap-4.8.toml"), |raw| {
        raw.traffic.model = TrafficModelKind::CIdm;
        raw.cidm.c = Some(c);
        raw.timeout_s = 20.0;
    });
    let mut traffic = make_traffic(&sc, 5);
    let mut drive = Scripted(|v: &WorldView| BicycleInput {
        accel_mps2: (7.0 - v.ego.speed_mps).clamp(-2.0, 2.0),
        steer_rad: 0.0,
    });
    let mut driven = 0;
    let mut obs = FnDecisionObserver(|r: &DecisionRecord| driven += r.traffic.accelerations.len());
    let report = run_in_sumo(
        &sc,
        5,
        &RunOptions::default(),
        EgoDriver::Rust(&mut drive),
        traffic.as_mut(),
        make_filters(&sc, 5),
        &mut obs,
    )
    .expect("runs");
    assert_ne!(report.result.outcome, Outcome::Collision, "{:?}", report.result);
    assert_eq!(
        (report.result.collisions_own, report.result.collisions_sim),
        (0, 0),
        "no contact by either check: {:?}",
        report.result
    );
    driven
}

#[test]
fn cooperating_cars_brake_for_an_ego_that_gets_to_the_merge_point_first() {
    assert!(overrides_with(1.0) > 0, "c = 1: cars behind the faster ego cooperate");
    assert_eq!(overrides_with(0.0), 0, "c = 0: nobody cooperates");
}

/// The point merge (`scenarios/cidm-point.toml`): the ego departs on the 30°
/// ramp and the planner merges into the C-IDM traffic, with every car
/// cooperating and with nobody cooperating, without contact; cooperation makes
/// it merge at least as often.
#[test]
fn the_planner_merges_from_the_ramp_of_the_point_merge_without_contact() {
    let base = common::bundled("cidm-point.toml");
    assert!(!base.network().approach.is_empty(), "the ego starts on the ramp");
    let merged_with = |c: f64| {
        let sc = common::with(&base, |raw| raw.cidm.c = Some(c));
        let mut merged = 0;
        for seed in 1..=6 {
            let r = densemerge::run_scenario(&sc, seed, &RunOptions::default(), Box::new(()), &mut ())
                .expect("runs")
                .result;
            assert_eq!(
                (r.collisions_own, r.collisions_sim),
                (0, 0),
                "c = {c}, seed {seed}: {r:?}"
            );
            merged += usize::from(r.outcome == Outcome::Merged);
        }
        merged
    };
    let (cooperative, selfish) = (merged_with(1.0), merged_with(0.0));
    assert!(cooperative >= 5, "c = 1: {cooperative} of 6 merged");
    assert!(cooperative >= selfish, "c = 1 {cooperative}, c = 0 {selfish}");
}

/// Records the vehicle types of the cars the traffic model meets, and passes
/// everything on.
struct TypesMet<'m> {
    inner: &'m mut dyn densemerge::traffic::rear_car::TrafficModel,
    desired_speeds_mps: std::collections::BTreeSet<u64>,
}

impl densemerge::traffic::rear_car::TrafficModel for TypesMet<'_> {
    fn control(
        &mut self,
        ego: &densemerge::world::EgoState,
        ego_length_m: f64,
        ego_width_m: f64,
        cars: &[densemerge::world::CarState],
        dt_s: f64,
    ) -> densemerge::traffic::rear_car::TrafficStep {
        self.inner.control(ego, ego_length_m, ego_width_m, cars, dt_s)
    }

    fn meet(&mut self, car: densemerge::world::CarId, kind: &densemerge::traffic::CarKind) {
        self.desired_speeds_mps
            .insert((kind.idm.desired_speed_mps * 1000.0).round() as u64);
        self.inner.meet(car, kind);
    }
}

/// The published world's traffic (`scenarios/cidm-published.toml`): SUMO draws
/// each main-lane car's desired speed from 4, 5 and 6 m/s, with the published
/// IDM constants, and the planner merges into it with p = 0.5 without contact.
#[test]
fn the_published_traffic_draws_desired_speeds_per_car_and_the_planner_merges_into_it() {
    let sc = common::bundled("cidm-published.toml");
    let mut speeds = std::collections::BTreeSet::new();
    for seed in 1..=4 {
        let mut traffic = make_traffic(&sc, seed);
        let mut met = TypesMet {
            inner: traffic.as_mut(),
            desired_speeds_mps: Default::default(),
        };
        let mut policy = densemerge::runner::make_policy(&sc).expect("a Rust policy");
        let report = run_in_sumo(
            &sc,
            seed,
            &RunOptions::default(),
            EgoDriver::Rust(policy.as_mut()),
            &mut met,
            make_filters(&sc, seed),
            &mut (),
        )
        .expect("runs");
        let r = report.result;
        assert_eq!(r.outcome, Outcome::Merged, "seed {seed}: {r:?}");
        assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "seed {seed}: {r:?}");
        speeds.extend(met.desired_speeds_mps);
    }
    assert_eq!(
        speeds.into_iter().collect::<Vec<_>>(),
        vec![4000, 5000, 6000],
        "desired speeds met (mm/s)"
    );
}
