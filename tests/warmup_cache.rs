//! The warm-up cache with real SUMO: a batch that starts its episodes from
//! saved warm-up states gives the rows of one that runs every warm-up; a saved
//! state is really what the next episode starts from; a changed seed or demand
//! file warms up again; a state SUMO will not load is run again.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn densemerge(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .args(args)
        .output()
        .expect("densemerge runs")
}

fn ok(o: Output) -> Output {
    assert!(o.status.success(), "failed: {}", String::from_utf8_lossy(&o.stderr));
    o
}

/// The bundled SUMO-demand scenario (scenarios/routes.toml) in `dir`, with a
/// copy of its demand file there and a 30 s timeout; returns (scenario, demand).
fn routes_scenario(dir: &Path) -> (PathBuf, PathBuf) {
    let root = common::root();
    let demand = dir.join("demand.rou.xml");
    std::fs::copy(root.join("sumo_nets/twolane/twolane.rou.xml"), &demand).expect("copy the demand");
    let text = std::fs::read_to_string(root.join("scenarios/routes.toml")).expect("routes.toml");
    let sumocfg = root.join("sumo_nets/twolane/twolane.sumocfg");
    let text = text
        .replace(
            "\"../sumo_nets/twolane/twolane.sumocfg\"",
            &format!("{:?}", sumocfg.to_string_lossy()),
        )
        .replace(
            "\"../sumo_nets/twolane/twolane.rou.xml\"",
            &format!("{:?}", demand.to_string_lossy()),
        )
        .replace("timeout_s = 120.0", "timeout_s = 30.0");
    assert!(text.contains("demand.rou.xml") && text.contains("timeout_s = 30.0"));
    (common::write(dir, "routes.toml", &text), demand)
}

/// `densemerge run` of `scenario` under `seed` with the cache `cache`; the row without its wall times.
fn run(scenario: &Path, seed: u64, cache: Option<&Path>) -> Vec<Vec<(String, String)>> {
    let out = scenario.with_file_name(format!("row-{seed}-{}.csv", cache.is_some()));
    let seed = seed.to_string();
    let mut args: Vec<&std::ffi::OsStr> = vec![
        "run".as_ref(),
        scenario.as_os_str(),
        "--seed".as_ref(),
        seed.as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
    ];
    if let Some(dir) = cache {
        args.extend(["--warmup-cache".as_ref(), dir.as_os_str()]);
    }
    ok(densemerge(&args));
    common::rows_by_name(&std::fs::read_to_string(&out).expect("row"), &[])
}

fn states(dir: &Path) -> Vec<PathBuf> {
    if !dir.exists() {
        return Vec::new();
    }
    common::files_with_extension(dir, "xml")
}

#[test]
fn a_batch_with_the_warmup_cache_gives_the_rows_of_one_without_it() {
    let dir = tempfile::tempdir().expect("dir");
    let (scenario, _) = routes_scenario(dir.path());
    let spec = common::write(
        dir.path(),
        "spec.toml",
        &format!(
            "name = \"cache\"\nscenarios = [{:?}]\npolicies = [\"game-tree\", \"sumo-lc2013\"]\ndepths = [1]\nseed_sets = 1\nepisodes_per_set = 2\nbase_seed = 50000\n\n[[vary]]\nlabel = \"model\"\nkey = \"traffic.model\"\nvalues = [\"threshold\", \"idm\"]\n",
            scenario.to_string_lossy()
        ),
    );
    let (off, kept, beside) = (
        dir.path().join("off.csv"),
        dir.path().join("kept.csv"),
        dir.path().join("beside.csv"),
    );
    let cache = dir.path().join("states");
    let batch = |out: &Path, extra: &[&std::ffi::OsStr]| {
        let mut args: Vec<&std::ffi::OsStr> = vec![
            "batch".as_ref(),
            spec.as_os_str(),
            "--jobs".as_ref(),
            "2".as_ref(),
            "--out".as_ref(),
            out.as_os_str(),
        ];
        args.extend(extra);
        ok(densemerge(&args));
        std::fs::read(out).expect("the final CSV")
    };
    let without = batch(&off, &["--no-warmup-cache".as_ref()]);
    let with_kept = batch(&kept, &["--warmup-cache".as_ref(), cache.as_os_str()]);
    let with_default = batch(&beside, &[]);
    assert_eq!(String::from_utf8_lossy(&without).lines().count(), 1 + 2 * 2 * 2);
    assert_eq!(with_kept, without, "rows with the cache in a folder of its own");
    assert_eq!(with_default, without, "rows with the cache beside the output");
    // One warm-up per seed and per ego (planner-driven, SUMO-driven), not per case.
    assert_eq!(states(&cache).len(), 2 * 2, "{:?}", states(&cache));
    assert!(
        !dir.path().join("beside.csv.warmup").exists(),
        "the batch's own cache is removed at the end"
    );
    assert!(
        !dir.path().join("off.csv.warmup").exists(),
        "no cache with --no-warmup-cache"
    );
}

#[test]
fn an_episode_starts_from_the_saved_state() {
    let dir = tempfile::tempdir().expect("dir");
    let (scenario, _) = routes_scenario(dir.path());
    let cache = dir.path().join("states");
    let plain = run(&scenario, 50001, None);
    assert_eq!(
        run(&scenario, 50001, Some(&cache)),
        plain,
        "the run that saves the state"
    );
    let saved = states(&cache);
    assert_eq!(saved.len(), 1, "one state: {saved:?}");
    let state = saved[0].clone();
    assert_eq!(run(&scenario, 50001, Some(&cache)), plain, "the run that loads it");
    // A state whose cars all desire another speed gives another episode: the
    // episode does start from the file.
    let text = std::fs::read_to_string(&state).expect("state");
    let mut edited = String::new();
    for (i, part) in text.split("speedFactor=\"").enumerate() {
        if i == 0 {
            edited.push_str(part);
            continue;
        }
        let rest = part.split_once('"').map(|(_, r)| r).expect("a quoted value");
        edited.push_str("speedFactor=\"1.5\"");
        edited.push_str(rest);
    }
    assert_ne!(edited, text, "the state has speed factors to change");
    std::fs::write(&state, edited).expect("edit the state");
    assert_ne!(
        run(&scenario, 50001, Some(&cache)),
        plain,
        "the edited state is what ran"
    );
    // A state SUMO cannot read is given up and the warm-up run again.
    std::fs::write(&state, "<snapshot").expect("break the state");
    assert_eq!(
        run(&scenario, 50001, Some(&cache)),
        plain,
        "a broken state runs the warm-up"
    );
    assert_eq!(states(&cache), vec![state.clone()], "and is saved again");
    assert!(std::fs::read_to_string(&state).expect("state").len() > 1000);
}

#[test]
fn a_changed_seed_or_demand_file_does_not_reuse_a_stale_state() {
    let dir = tempfile::tempdir().expect("dir");
    let (scenario, demand) = routes_scenario(dir.path());
    let cache = dir.path().join("states");
    run(&scenario, 50001, Some(&cache));
    assert_eq!(states(&cache).len(), 1);
    let other_seed = run(&scenario, 50002, Some(&cache));
    assert_eq!(states(&cache).len(), 2, "another seed warms up again");
    assert_eq!(other_seed, run(&scenario, 50002, None));
    // The same file name with other contents: fewer cars on the left lane.
    let text = std::fs::read_to_string(&demand).expect("demand");
    let thinner = text.replacen(
        "vehsPerHour=\"1620\" departLane=\"1\"",
        "vehsPerHour=\"900\" departLane=\"1\"",
        1,
    );
    assert_ne!(thinner, text, "the demand has a flow to thin");
    std::fs::write(&demand, thinner).expect("edit the demand");
    let edited = run(&scenario, 50001, Some(&cache));
    assert_eq!(states(&cache).len(), 3, "an edited demand file warms up again");
    assert_eq!(
        edited,
        run(&scenario, 50001, None),
        "and gives the rows of its own warm-up"
    );
}
