//! SUMO's own outputs passed through: FCD in the format its extension names,
//! trip information (unfinished trips included) and SUMO's collision report
//! from `run`, and one FCD file per chosen episode from `batch --fcd-dir`.

mod common;

use std::process::Command;

fn densemerge(args: &[&std::ffi::OsStr]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .args(args)
        .output()
        .expect("binary runs")
}

#[test]
fn run_passes_sumos_fcd_tripinfo_and_collision_outputs_through_in_the_formats_asked() {
    let dir = tempfile::tempdir().expect("tmp");
    let scenario = common::root().join("scenarios/gap-9.6.toml");
    let p = |name: &str| dir.path().join(name);
    let o = densemerge(&[
        "run".as_ref(),
        scenario.as_os_str(),
        "--seed".as_ref(),
        "4".as_ref(),
        "--out".as_ref(),
        p("row.csv").as_os_str(),
        "--fcd".as_ref(),
        p("fcd.csv").as_os_str(),
        "--tripinfo".as_ref(),
        p("trips.xml").as_os_str(),
        "--collision-output".as_ref(),
        p("collisions.xml").as_os_str(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let fcd = std::fs::read_to_string(p("fcd.csv")).expect("fcd");
    let header = fcd.lines().next().expect("header");
    assert!(
        header.starts_with("timestep_time;vehicle_id;vehicle_x"),
        "SUMO's tabular FCD: {header}"
    );
    assert!(
        fcd.lines().any(|l| l.split(';').nth(1) == Some("ego")),
        "the ego is in it"
    );
    let trips = std::fs::read_to_string(p("trips.xml")).expect("tripinfo");
    assert!(
        trips.contains("<tripinfo ") && trips.contains("id=\"ego\""),
        "unfinished trips are written"
    );
    let collisions = std::fs::read_to_string(p("collisions.xml")).expect("collision output");
    assert!(collisions.contains("<collisions"), "{collisions}");
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .expect("list")
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn batch_writes_one_fcd_per_chosen_episode_and_the_same_rows() {
    let dir = tempfile::tempdir().expect("tmp");
    let sc = format!("{:?}", common::root().join("scenarios/gap-9.6.toml").to_string_lossy());
    let spec = common::write(
        dir.path(),
        "fcd.toml",
        &format!("name = \"fcd\"\nscenarios = [{sc}]\npolicies = [\"game-tree\"]\ndepths = [1, 2]\nseed_sets = 1\nepisodes_per_set = 3\nbase_seed = 700\n"),
    );
    let fcd_dir = dir.path().join("fcd");
    let run = |out: &str, extra: &[&str]| {
        let out = dir.path().join(out);
        let mut args: Vec<&std::ffi::OsStr> =
            vec!["batch".as_ref(), spec.as_os_str(), "--out".as_ref(), out.as_os_str()];
        args.extend(extra.iter().map(|a| std::ffi::OsStr::new(*a)));
        let o = densemerge(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out).expect("csv")
    };
    let fcd_arg = fcd_dir.to_string_lossy().into_owned();
    let with = run(
        "with.csv",
        &["--fcd-dir", &fcd_arg, "--fcd-seeds", "700,702", "--fcd-format", "csv"],
    );
    let without = run("without.csv", &[]);
    assert_eq!(with, without, "FCD output changes no row");
    let mut files: Vec<String> = std::fs::read_dir(&fcd_dir)
        .expect("fcd dir")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(
        files,
        [
            "gap-9.6-game-tree-d1-seed700.fcd.csv",
            "gap-9.6-game-tree-d1-seed702.fcd.csv",
            "gap-9.6-game-tree-d2-seed700.fcd.csv",
            "gap-9.6-game-tree-d2-seed702.fcd.csv"
        ]
    );
    let one = std::fs::read_to_string(fcd_dir.join(&files[0])).expect("fcd");
    assert!(one.starts_with("timestep_time;"), "{}", &one[..60.min(one.len())]);
}
