//! Every bundled scenario parses and validates, and the three paper densities are there.

mod common;

use densemerge::scenario;

#[test]
fn every_bundled_scenario_parses_and_validates() {
    let dir = common::root().join("scenarios");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("scenarios/") {
        let path = entry.expect("entry").path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("read");
        if text.contains("seed_sets") {
            // A batch spec: it loads with every scenario it names.
            densemerge::batch::spec::load(&path).unwrap_or_else(|e| panic!("{e}"));
            continue;
        }
        scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
        n += 1;
    }
    assert!(n >= 3, "found {n} scenarios");
}

#[test]
fn paper_densities_are_bundled() {
    for (file, mean, noise) in [
        ("gap-2.4.toml", 2.4, 0.4),
        ("gap-4.8.toml", 4.8, 0.8),
        ("gap-9.6.toml", 9.6, 1.6),
    ] {
        let sc = common::bundled(file);
        assert_eq!(
            (sc.traffic().gap_mean_m, sc.traffic().gap_noise_m),
            (mean, noise),
            "{file}"
        );
        assert_eq!(sc.timeout_s(), 120.0);
        assert_eq!(sc.step_s(), 0.1);
        assert!((sc.network().ego_lane.width_m - 3.7).abs() < 1e-9);
    }
}

#[test]
fn omitted_keys_take_the_documented_defaults() {
    let dir = tempfile::tempdir().expect("dir");
    let cfg = common::root().join("sumo_nets/merge/merge.sumocfg");
    let text = format!("[network]\nsumocfg = {:?}\n", cfg.to_string_lossy());
    let path = common::write(dir.path(), "minimal.toml", &text);
    let sc = scenario::load(&path).expect("minimal scenario");
    assert_eq!(sc.name(), "minimal");
    assert_eq!(sc.timeout_s(), 120.0);
    assert_eq!(sc.sensing_range_m(), 50.0);
    assert_eq!(sc.traffic().car_length_m, 4.8);
}

#[test]
fn the_auto_sensing_range_sees_a_stop_at_b_safe_ahead_on_a_motorway() {
    // The paper's worlds keep their 50 m; the OSM junction's 25 m/s traffic,
    // judged at b_safe = 4 m/s², needs 25²/8 + s0 (2.5 m, SUMO's minGap) + a car length.
    assert_eq!(common::bundled("gap-4.8.toml").sensing_range_m(), 50.0);
    assert_eq!(common::bundled("onramp.toml").sensing_range_m(), 50.0);
    let osm = common::bundled("osm-straight.toml");
    assert_eq!(osm.sensing_range_m(), 86.0);
    assert_eq!(osm.planner().open_road_m, 86.0, "the open road lies at the range");
    let at_28 = osm.with_raw(|r| r.traffic.speed_mps = 28.0).expect("28 m/s validates");
    assert_eq!(at_28.sensing_range_m(), 106.0, "re-resolved for the variant");
    let fixed = osm
        .with_raw(|r| r.sensing_range_m = scenario::sensing::SensingRange::Fixed(50.0))
        .expect("50 m validates");
    assert_eq!(fixed.sensing_range_m(), 50.0);
    assert_ne!(fixed.fingerprint(), osm.fingerprint());
}

#[test]
fn auto_and_the_distance_it_resolves_to_are_one_configuration() {
    let sc = common::bundled("osm-straight.toml");
    let written = sc
        .with_raw(|r| r.sensing_range_m = scenario::sensing::SensingRange::Fixed(86.0))
        .expect("86 m validates");
    assert_eq!(written.fingerprint(), sc.fingerprint());
}
