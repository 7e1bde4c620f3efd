//! Every kind of bad input gives a one-line error naming the file and the key
//! (or what was expected), exit code 2, and leaves no output file.

mod common;

/// Every class of bad input, table-driven, with the file system compared before and after.
#[path = "bad_input/classes.rs"]
mod classes;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn run_to(scenario: &Path, out: &Path, env: &[(&str, &str)]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_densemerge"));
    cmd.arg("run").arg(scenario).arg("--out").arg(out);
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd.output().expect("binary runs")
}

fn assert_refused(out: &Output, csv: &Path, needles: &[&str]) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "exit code; stderr: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
    for n in needles {
        assert!(stderr.contains(n), "{n:?} not in: {stderr}");
    }
    assert!(!csv.exists(), "no output file may be left");
    let dir = csv.parent().expect("dir");
    let leftovers: Vec<_> = std::fs::read_dir(dir)
        .expect("list")
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

fn cfg() -> String {
    format!(
        "{:?}",
        common::root().join("sumo_nets/merge/merge.sumocfg").to_string_lossy()
    )
}

fn scenario_with(dir: &Path, body: &str) -> PathBuf {
    let text = if body.contains("[network]") {
        body.to_string()
    } else {
        format!("{body}\n[network]\nsumocfg = {}\n", cfg())
    };
    common::write(dir, "bad.toml", &text)
}

#[test]
fn invalid_values_name_file_and_key() {
    let cases: &[(&str, &[&str])] = &[
        ("unknown_key = 3", &["bad.toml", "unknown_key"]),
        ("[traffic]\ngap_mean_m = -1.0", &["bad.toml", "traffic.gap_mean_m"]),
        (
            "[traffic]\ngap_mean_m = 2.4\ngap_noise_m = 2.4",
            &["bad.toml", "traffic.gap_noise_m", "below the mean"],
        ),
        ("step_s = 0.0", &["bad.toml", "step_s"]),
        ("timeout_s = -5.0", &["bad.toml", "timeout_s"]),
        ("timeout_s = \"long\"", &["bad.toml", "timeout_s"]),
        ("policy = \"teleport\"", &["bad.toml", "policy", "gap-acceptance"]),
        ("merge_zone_m = 300.0", &["bad.toml", "merge_zone_m", "200.0"]),
        ("[traffic]\nspeed_mps = 9.0", &["bad.toml", "timeout_s", "upstream"]),
        (
            "[planner.response_types]\nprior = [0.0, 0.0, 0.0]",
            &["bad.toml", "planner.response_types.prior", "positive"],
        ),
        (
            "[planner.response_types]\ncued_yield = 0.1\nuncued_yield = 0.5",
            &["bad.toml", "planner.response_types.uncued_yield"],
        ),
        ("[planner.response_types]\nsigma = 1.0", &["bad.toml", "sigma"]),
        (
            "sensing_range_m = \"far\"",
            &["bad.toml", "sensing_range_m", "\"auto\""],
        ),
        ("sensing_range_m = 2.0", &["bad.toml", "sensing_range_m", "5"]),
    ];
    for (body, needles) in cases {
        let dir = tempfile::tempdir().expect("dir");
        let sc = scenario_with(dir.path(), body);
        let csv = dir.path().join("out.csv");
        assert_refused(&run_to(&sc, &csv, &[]), &csv, needles);
    }
}

#[test]
fn missing_or_unreadable_scenario() {
    let dir = tempfile::tempdir().expect("dir");
    let csv = dir.path().join("out.csv");
    let missing = dir.path().join("nope.toml");
    assert_refused(&run_to(&missing, &csv, &[]), &csv, &["nope.toml", "cannot read"]);
    let not_toml = common::write(dir.path(), "garbage.toml", "this is [ not toml");
    assert_refused(&run_to(&not_toml, &csv, &[]), &csv, &["garbage.toml", "line 1"]);
}

#[test]
fn missing_network_and_network_without_the_lanes() {
    let dir = tempfile::tempdir().expect("dir");
    let csv = dir.path().join("out.csv");
    common::write(
        dir.path(),
        "nonet.sumocfg",
        "<configuration><input><net-file value=\"absent.net.xml\"/></input></configuration>",
    );
    let sc = scenario_with(dir.path(), "[network]\nsumocfg = \"nonet.sumocfg\"");
    assert_refused(
        &run_to(&sc, &csv, &[]),
        &csv,
        &["bad.toml", "network.sumocfg", "absent.net.xml"],
    );

    let sc = scenario_with(
        dir.path(),
        &format!("[network]\nsumocfg = {}\nego_lane = \"merge_5\"", cfg()),
    );
    assert_refused(&run_to(&sc, &csv, &[]), &csv, &["merge.net.xml", "ego lane 'merge_5'"]);

    let sc = scenario_with(dir.path(), "[network]\nsumocfg = \"missing.sumocfg\"");
    assert_refused(&run_to(&sc, &csv, &[]), &csv, &["missing.sumocfg"]);
}

#[test]
fn check_refuses_what_run_refuses() {
    let dir = tempfile::tempdir().expect("dir");
    let sc = scenario_with(dir.path(), "[traffic]\ngap_noise_m = 9.0");
    let out = Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .arg("check")
        .arg(&sc)
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("traffic.gap_noise_m"));
    let ok = Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .arg("check")
        .arg(common::root().join("scenarios/gap-4.8.toml"))
        .output()
        .expect("runs");
    assert!(ok.status.success());
}

#[test]
fn missing_libsumo_and_wrong_version() {
    let dir = tempfile::tempdir().expect("dir");
    let csv = dir.path().join("out.csv");
    let sc = common::root().join("scenarios/gap-9.6.toml");
    let empty = dir.path().join("empty-venv");
    std::fs::create_dir(&empty).expect("dir");
    let empty_s = empty.to_string_lossy().into_owned();
    let out = run_to(&sc, &csv, &[("DENSEMERGE_VENV", &empty_s), ("PYTHONPATH", "")]);
    assert_refused(&out, &csv, &["libsumo", "1.28.0", "empty-venv"]);

    // A venv whose libsumo claims another version.
    let site = dir.path().join("old-venv/lib/python3.11/site-packages");
    let info = site.join("libsumo-1.19.0.dist-info");
    std::fs::create_dir_all(&info).expect("dirs");
    std::fs::write(
        info.join("METADATA"),
        "Metadata-Version: 2.1\nName: libsumo\nVersion: 1.19.0\n",
    )
    .expect("write");
    let old = dir.path().join("old-venv").to_string_lossy().into_owned();
    let out = run_to(&sc, &csv, &[("DENSEMERGE_VENV", &old), ("PYTHONPATH", "")]);
    assert_refused(&out, &csv, &["libsumo 1.19.0", "expected 1.28.0"]);
}

#[test]
fn output_folder_that_does_not_exist() {
    let dir = tempfile::tempdir().expect("dir");
    let csv = dir.path().join("no/such/dir/out.csv");
    let out = run_to(&common::root().join("scenarios/gap-9.6.toml"), &csv, &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--out"));
}

#[test]
fn threshold_ranges_are_checked_at_load() {
    let cases: &[(&str, &[&str])] = &[
        (
            "[threshold]\nreaction_min_m = 0.5\nreaction_max_m = 0.4",
            &["threshold.reaction_min_m", "at most"],
        ),
        ("[threshold]\nyield_max_m = 4.0", &["threshold.yield_max_m", "3.7"]),
        ("[threshold]\nyield_min_m = -5.0", &["threshold.yield_min_m", "-3.7"]),
    ];
    for (body, needles) in cases {
        let dir = tempfile::tempdir().expect("dir");
        let sc = scenario_with(dir.path(), body);
        let csv = dir.path().join("out.csv");
        assert_refused(&run_to(&sc, &csv, &[]), &csv, needles);
    }
}

/// `sumo-sl2015` on a demand whose vType names LC2013: SUMO's sublane model
/// quit in the warm-up of every episode; the scenario is refused at load,
/// naming the route file, the vType and the attribute.
#[test]
fn sumo_sl2015_refuses_a_demand_that_names_lc2013() {
    let dir = tempfile::tempdir().expect("dir");
    let demand = std::fs::read_to_string(common::root().join("sumo_nets/point/point.rou.xml"))
        .expect("demand")
        .replacen(
            "<vType id=\"idm_5\"",
            "<vType id=\"idm_5\" laneChangeModel=\"LC2013\"",
            1,
        );
    common::write(dir.path(), "lc2013.rou.xml", &demand);
    let point = common::root().join("sumo_nets/point/point.sumocfg");
    let body = format!(
        "policy = \"sumo-sl2015\"\n[network]\nsumocfg = {:?}\n[ego]\nroute = [\"ramp\", \"merge\"]\ndepart_pos_m = 70.0\n[traffic]\nsource = \"routes\"\nroute_files = [\"lc2013.rou.xml\"]\nwarmup_s = 120.0\nspeed_mps = 5.0\n",
        point.to_string_lossy()
    );
    let sc = scenario_with(dir.path(), &body);
    let csv = dir.path().join("out.csv");
    assert_refused(
        &run_to(&sc, &csv, &[]),
        &csv,
        &[
            "bad.toml",
            "traffic.route_files",
            "lc2013.rou.xml",
            "'idm_5'",
            "laneChangeModel=\"LC2013\"",
        ],
    );
    let fine = body.replace("sumo-sl2015", "sumo-lc2013");
    let sc = scenario_with(dir.path(), &fine);
    let out = Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .arg("check")
        .arg(&sc)
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

/// `check` takes a batch spec: every scenario case it names is checked (a bad
/// `[[vary]]` value is refused, naming the spec, the case and the key).
#[test]
fn check_takes_a_batch_spec_and_refuses_its_bad_case() {
    let dir = tempfile::tempdir().expect("dir");
    let scenario = common::root().join("scenarios/gap-2.4.toml");
    let spec = |values: &str| {
        format!(
            "scenarios = [{:?}]\nseed_sets = 1\nepisodes_per_set = 2\n[[vary]]\nlabel = \"gap\"\nkey = \"traffic.gap_mean_m\"\nvalues = [{values}]\n",
            scenario.to_string_lossy()
        )
    };
    let check = |name: &str, values: &str| {
        let file = common::write(dir.path(), name, &spec(values));
        Command::new(env!("CARGO_BIN_EXE_densemerge"))
            .arg("check")
            .arg(file)
            .output()
            .expect("runs")
    };
    let good = check("good.toml", "2.4, 4.8");
    let stdout = String::from_utf8_lossy(&good.stdout);
    assert!(good.status.success(), "{}", String::from_utf8_lossy(&good.stderr));
    assert!(
        stdout.contains("batch spec 'good': 4 episodes; 2 scenario case(s) from 1 file(s) checked"),
        "{stdout}"
    );
    let bad = check("bad.toml", "2.4, -1.0");
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(bad.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("bad.toml") && stderr.contains("gap=-1") && stderr.contains("gap_mean_m"),
        "{stderr}"
    );
}
