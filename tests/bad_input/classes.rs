//! (A part of `tests/bad_input.rs`.) Every class of bad input, each case asserting exit code 2, a one-line
//! message naming the file, key or flag, and the file system unchanged: a
//! folder holding the case's inputs and a pre-existing output is snapshot
//! before and after, byte for byte.

use super::common;

use std::collections::BTreeMap;
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Every file under `dir` with its bytes (folders as empty entries).
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Option<Vec<u8>>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("list").filter_map(|e| e.ok()) {
            let p = e.path();
            let ft = e.file_type().expect("type");
            if ft.is_dir() {
                out.insert(p.clone(), None);
                stack.push(p);
            } else if ft.is_file() {
                out.insert(p.clone(), Some(std::fs::read(&p).expect("read")));
            } else {
                out.insert(p, Some(b"<special>".to_vec()));
            }
        }
    }
    out
}

/// Builds a case's inputs in its folder and returns the command's arguments.
type Setup = Box<dyn Fn(&Path) -> Vec<OsString>>;

/// A case: its name, the arguments (built in its own folder), extra
/// environment, and what the one-line message must contain.
struct Case {
    name: &'static str,
    setup: Setup,
    env: Vec<(&'static str, String)>,
    needles: Vec<&'static str>,
}

fn case(name: &'static str, needles: &[&'static str], setup: impl Fn(&Path) -> Vec<OsString> + 'static) -> Case {
    Case {
        name,
        setup: Box::new(setup),
        env: Vec::new(),
        needles: needles.to_vec(),
    }
}

fn os(args: &[&dyn AsRef<std::ffi::OsStr>]) -> Vec<OsString> {
    args.iter().map(|a| a.as_ref().to_os_string()).collect()
}

/// `bad.toml` in `dir` with `body` and the bundled network (unless `body` names one).
fn scenario(dir: &Path, body: &str) -> PathBuf {
    super::scenario_with(dir, body)
}

/// `run bad.toml --out out.csv`, with an `out.csv` already there.
fn run_scenario_case(name: &'static str, body: &'static str, needles: &[&'static str]) -> Case {
    case(name, needles, move |d| {
        let sc = scenario(d, body);
        let out = common::write(d, "out.csv", "an earlier result\n");
        os(&[&"run", &sc, &"--out", &out])
    })
}

/// `batch spec.toml --out out.csv` on a spec with `body` naming the bundled `gap-9.6.toml`.
fn batch_case(name: &'static str, body: &'static str, needles: &[&'static str]) -> Case {
    case(name, needles, move |d| {
        let sc = common::root().join("scenarios/gap-9.6.toml");
        let spec = common::write(
            d,
            "spec.toml",
            &body.replace("SCENARIO", &format!("{:?}", sc.to_string_lossy())),
        );
        let out = common::write(d, "out.csv", "an earlier result\n");
        os(&[&"batch", &spec, &"--out", &out, &"--jobs", &"1"])
    })
}

/// `batch` of one bundled episode with `--jobs jobs`.
fn batch_jobs(d: &Path, jobs: &str) -> Vec<OsString> {
    let sc = common::root().join("scenarios/gap-9.6.toml");
    let spec = common::write(
        d,
        "spec.toml",
        &format!(
            "scenarios = [{:?}]\nseed_sets = 1\nepisodes_per_set = 1",
            sc.to_string_lossy()
        ),
    );
    os(&[&"batch", &spec, &"--out", &d.join("out.csv"), &"--jobs", &jobs])
}

/// A result CSV with one valid row whose column `column` holds `value`.
fn results_with(d: &Path, column: &str, value: &str) -> PathBuf {
    let header = "scenario,case,seed_set,seed,policy,depth,interaction,gap_mean_m,gap_noise_m,traffic_speed_mps,traffic_model,reaction_range_m,yield_range_m,block_idm,outcome,merge_time_s,min_distance_m,collisions_own,collisions_sumo,sim_steps,straddle_stall_s,sumo_version,densemerge_version,config,error,wall_episode_s,wall_sumo_step_us,wall_observe_us,wall_control_us";
    let mut row: BTreeMap<&str, String> = header.split(',').map(|c| (c, String::new())).collect();
    for (k, v) in [
        ("scenario", "gap-2.4"),
        ("seed", "1"),
        ("policy", "game-tree"),
        ("depth", "2"),
        ("interaction", "single"),
        ("gap_mean_m", "2.4"),
        ("gap_noise_m", "0.4"),
        ("traffic_speed_mps", "5"),
        ("traffic_model", "threshold"),
        ("outcome", "merged"),
        ("merge_time_s", "12.3"),
        ("min_distance_m", "0.5"),
        ("collisions_own", "0"),
        ("collisions_sumo", "0"),
        ("sim_steps", "123"),
    ] {
        row.insert(k, v.to_string());
    }
    row.insert(column, value.to_string());
    let line: Vec<String> = header.split(',').map(|c| row[c].clone()).collect();
    common::write(d, "results.csv", &format!("{header}\n{}\n", line.join(",")))
}

fn cases() -> Vec<Case> {
    let mut v = vec![
        // Non-finite numbers, in any key, blamed on that key.
        run_scenario_case("nan speed limit", "[ego]\nmax_speed_mps = nan", &["bad.toml", "ego.max_speed_mps", "finite"]),
        run_scenario_case("inf margin", "[gap_acceptance]\nfront_margin_m = inf", &["bad.toml", "gap_acceptance.front_margin_m", "finite"]),
        run_scenario_case("-inf weight", "[planner]\nweights = [1.0, -inf, 0.0]", &["bad.toml", "planner.weights[1]", "finite"]),
        run_scenario_case("nan intention offset", "[[planner.intentions]]\nname = \"x\"\nlateral_d_m = nan\nposition_gain_per_s2 = 0.1\nspeed_gain_per_s = 0.1", &["bad.toml", "planner.intentions[0].lateral_d_m"]),
        run_scenario_case("a leader-profile point of three numbers", "[traffic]\nleader_profile = [[0.0, 5.0, 3.0]]", &["bad.toml", "traffic.leader_profile", "point 0", "two numbers"]),
        run_scenario_case("a leader wave without its minimum speed", "[traffic]\nleader_wave = { period_s = 40.0 }", &["bad.toml", "traffic.leader_wave.min_speed_mps", "missing"]),
        run_scenario_case("nan threshold", "[threshold]\nreaction_min_m = nan", &["bad.toml", "threshold.reaction_min_m"]),
        run_scenario_case("nan gap", "[traffic]\ngap_mean_m = nan", &["bad.toml", "traffic.gap_mean_m"]),
        run_scenario_case("nan planner offset", "[planner]\ndistance_offset_m = nan", &["bad.toml", "planner.distance_offset_m"]),
        run_scenario_case("nan prediction idm", "[planner.prediction_idm]\ntime_headway_s = nan", &["bad.toml", "planner.prediction_idm.time_headway_s"]),
        run_scenario_case("nan sumo lc", "[sumo_lc]\nlc_assertive = nan", &["bad.toml", "sumo_lc.lc_assertive"]),
        run_scenario_case("nan closing speed", "[gap_acceptance]\nclosing_speed_mps = nan", &["bad.toml", "gap_acceptance.closing_speed_mps"]),
        // Shapes and ranges.
        run_scenario_case("four weights", "[planner]\nweights = [1.0, 1.0, 1.0, 2.0]", &["bad.toml", "planner.weights", "3 weights"]),
        run_scenario_case("two weights", "[planner]\nweights = [1.0, 1.0]", &["bad.toml", "planner.weights", "3 weights"]),
        run_scenario_case("step below SUMO's", "step_s = 0.0005", &["bad.toml", "step_s", "0.001"]),
        run_scenario_case("step SUMO rounds", "step_s = 0.1234", &["bad.toml", "step_s", "milliseconds"]),
        run_scenario_case("near-zero speed", "[traffic]\nspeed_mps = 0.001", &["bad.toml", "traffic.speed_mps"]),
        run_scenario_case("endless timeout", "timeout_s = 1e12", &["bad.toml", "timeout_s"]),
        run_scenario_case("depth 0", "depth = 0", &["bad.toml", "depth"]),
        run_scenario_case("depth 4", "depth = 4", &["bad.toml", "depth"]),
        run_scenario_case("tiny ego", "[ego]\nlength_m = 0.5", &["bad.toml", "ego.length_m"]),
        run_scenario_case("unknown ego key", "[ego]\nwheels = 3", &["bad.toml", "wheels"]),
        run_scenario_case("unknown mode", "[planner.ablation]\ninteraction = \"solo\"", &["bad.toml", "planner.ablation.interaction", "single"]),
        run_scenario_case("a planner key that moved", "[planner]\nroll_share = 0.2", &["bad.toml", "planner.roll_share", "planner.robustness.roll_share"]),
        run_scenario_case("an ablation switch that moved", "[planner]\nmonitor = false", &["bad.toml", "planner.monitor", "planner.ablation.monitor"]),
        run_scenario_case("the open road as a key", "[planner]\nopen_road_m = 60.0", &["bad.toml", "planner.open_road_m", "sensing_range_m"]),
        run_scenario_case("unknown traffic model", "[traffic]\nmodel = \"x\"", &["bad.toml", "traffic.model", "threshold"]),
        run_scenario_case("duplicate table", "[traffic]\ngap_mean_m = 2.4\n[traffic]\ngap_noise_m = 0.1", &["bad.toml", "table 'traffic'", "duplicate"]),
        run_scenario_case("negative handback", "[threshold]\nhandback_accel_mps2 = -1.0", &["bad.toml", "threshold.handback_accel_mps2"]),
        run_scenario_case("no intentions", "[planner]\nintentions = []", &["bad.toml", "planner.intentions"]),
        run_scenario_case("seed as text", "seed = \"one\"", &["bad.toml", "seed"]),
        run_scenario_case("profile going back in time", "[traffic]\nleader_profile = [[10.0, 2.0], [5.0, 3.0]]", &["bad.toml", "traffic.leader_profile[1]", "later"]),
        run_scenario_case("negative profile speed", "[traffic]\nleader_profile = [[10.0, -2.0]]", &["bad.toml", "traffic.leader_profile[0]"]),
        run_scenario_case("profile point of one number", "[traffic]\nleader_profile = [[10.0]]", &["bad.toml", "traffic.leader_profile"]),
        run_scenario_case("profile and wave", "[traffic]\nleader_profile = [[10.0, 2.0]]\nleader_wave = { period_s = 20.0, min_speed_mps = 0.0 }", &["bad.toml", "traffic.leader_wave", "either"]),
        run_scenario_case("wave above the traffic speed", "[traffic]\nleader_wave = { period_s = 20.0, min_speed_mps = 9.0 }", &["bad.toml", "traffic.leader_wave.min_speed_mps"]),
        run_scenario_case("profile faster than the queue wants", "[traffic]\nleader_profile = [[10.0, 12.0]]", &["bad.toml", "traffic.desired_speed_mps", "fastest"]),
        run_scenario_case("nan horizon distance", "[planner.robustness]\nhorizon_distance_m = nan", &["bad.toml", "planner.robustness.horizon_distance_m", "finite"]),
        run_scenario_case("max horizon below the horizon", "[planner.robustness]\nmax_horizon_s = 1.0", &["bad.toml", "planner.robustness.max_horizon_s"]),
        run_scenario_case("unknown robustness key", "[planner.robustness]\nroll_shares = 0.2", &["bad.toml", "roll_shares"]),
        // Input files that are not files, or hang.
        case("scenario is a folder", &["folder"], |d| {
            std::fs::create_dir(d.join("s.toml")).expect("dir");
            os(&[&"run", &d.join("s.toml"), &"--out", &d.join("out.csv")])
        }),
        case("scenario is a FIFO", &["not a regular file"], |d| {
            let fifo = d.join("s.toml");
            assert!(Command::new("mkfifo").arg(&fifo).status().expect("mkfifo").success());
            os(&[&"check", &fifo])
        }),
        case("network is a FIFO", &["bad.toml", "network.sumocfg", "not a regular file"], |d| {
            let fifo = d.join("n.net.xml");
            assert!(Command::new("mkfifo").arg(&fifo).status().expect("mkfifo").success());
            common::write(d, "n.sumocfg", "<configuration><input><net-file value=\"n.net.xml\"/></input></configuration>");
            let sc = scenario(d, "[network]\nsumocfg = \"n.sumocfg\"");
            os(&[&"check", &sc])
        }),
        case("huge coordinates", &["bad.toml", "network.sumocfg", "coordinates"], |d| {
            let net = std::fs::read_to_string(common::root().join("sumo_nets/merge/merge.net.xml")).expect("net");
            let huge = net.replacen("shape=\"", "shape=\"1e300,0 ", 3);
            common::write(d, "n.net.xml", &huge);
            common::write(d, "n.sumocfg", "<configuration><input><net-file value=\"n.net.xml\"/></input></configuration>");
            os(&[&"check", &scenario(d, "[network]\nsumocfg = \"n.sumocfg\"")])
        }),
        case("option SUMO does not know", &["bad.toml", "network.sumocfg", "bogus-option"], |d| {
            let cfg = std::fs::read_to_string(common::root().join("sumo_nets/merge/merge.sumocfg")).expect("cfg");
            std::fs::copy(common::root().join("sumo_nets/merge/merge.net.xml"), d.join("merge.net.xml")).expect("copy");
            common::write(d, "x.sumocfg", &cfg.replace("<input>", "<input><bogus-option value=\"1\"/>"));
            os(&[&"check", &scenario(d, "[network]\nsumocfg = \"x.sumocfg\"")])
        }),
        case("SUMO refuses it on run too", &["bad.toml", "network.sumocfg", "bogus-option"], |d| {
            let cfg = std::fs::read_to_string(common::root().join("sumo_nets/merge/merge.sumocfg")).expect("cfg");
            std::fs::copy(common::root().join("sumo_nets/merge/merge.net.xml"), d.join("merge.net.xml")).expect("copy");
            common::write(d, "x.sumocfg", &cfg.replace("<input>", "<input><bogus-option value=\"1\"/>"));
            let out = common::write(d, "out.csv", "an earlier result\n");
            os(&[&"run", &scenario(d, "[network]\nsumocfg = \"x.sumocfg\""), &"--out", &out])
        }),
        // Output paths, checked before any work.
        case("--out is a folder", &["--out", "folder"], |d| {
            std::fs::create_dir(d.join("out")).expect("dir");
            os(&[&"run", &common::root().join("scenarios/gap-9.6.toml"), &"--out", &d.join("out")])
        }),
        case("--out cannot be written", &["--out", "/proc"], |_| {
            os(&[&"run", &common::root().join("scenarios/gap-9.6.toml"), &"--out", &"/proc/densemerge-out.csv"])
        }),
        case("--trace is a folder", &["--trace", "folder"], |d| {
            std::fs::create_dir(d.join("t")).expect("dir");
            let out = common::write(d, "out.csv", "an earlier result\n");
            os(&[&"run", &common::root().join("scenarios/gap-9.6.toml"), &"--out", &out, &"--trace", &d.join("t")])
        }),
        case("--fcd is --out", &["--out", "--fcd", "same file"], |d| {
            let out = common::write(d, "out.csv", "an earlier result\n");
            os(&[&"run", &common::root().join("scenarios/gap-9.6.toml"), &"--out", &out, &"--fcd", &out])
        }),
        case("--decisions in a missing folder", &["--decisions", "no-such"], |d| {
            os(&[&"run", &common::root().join("scenarios/gap-2.4.toml"), &"--decisions", &d.join("no-such/d.csv")])
        }),
        case("--decisions without the planner", &["--decisions", "game-tree"], |d| {
            let sc = scenario(d, "policy = \"gap-acceptance\"");
            os(&[&"run", &sc, &"--decisions", &d.join("d.csv")])
        }),
        // Batch.
        case("--jobs 0", &["--jobs", "got 0"], |d| batch_jobs(d, "0")),
        case("--jobs beyond the memory", &["--jobs", "got 100000", "MiB"], |d| batch_jobs(d, "100000")),
        batch_case("seeds that wrap", "scenarios = [SCENARIO]\nseed_sets = 4000000000\nepisodes_per_set = 4000000000\nbase_seed = 9223372036854775807", &["spec.toml", "base_seed", "64 bits"]),
        batch_case("a seed beyond TOML's integers", "scenarios = [SCENARIO]\nseed_sets = 1\nepisodes_per_set = 1\nbase_seed = 18446744073709551614", &["spec.toml", "base_seed"]),
        batch_case("two vary axes with one label", "scenarios = [SCENARIO]\nseed_sets = 1\nepisodes_per_set = 1\n[[vary]]\nlabel = \"x\"\nkey = \"traffic.speed_mps\"\nvalues = [1.0]\n[[vary]]\nlabel = \"x\"\nkey = \"traffic.gap_mean_m\"\nvalues = [5.0]", &["spec.toml", "vary[1].label", "twice"]),
        batch_case("a vary value twice", "scenarios = [SCENARIO]\nseed_sets = 1\nepisodes_per_set = 1\n[[vary]]\nkey = \"traffic.speed_mps\"\nvalues = [1.0, 1.0]", &["spec.toml", "vary[0].values", "speed_mps=1.0"]),
        batch_case("enormous batch", "scenarios = [SCENARIO]\nseed_sets = 4000000000\nepisodes_per_set = 4000000000", &["spec.toml", "episodes_per_set", "at most"]),
        batch_case("unknown policy", "scenarios = [SCENARIO]\npolicies = [\"teleport\"]\nseed_sets = 1\nepisodes_per_set = 1", &["spec.toml", "policies", "game-tree"]),
        batch_case("unknown interaction", "scenarios = [SCENARIO]\ninteractions = [\"solo\"]\nseed_sets = 1\nepisodes_per_set = 1", &["spec.toml", "interactions", "joint"]),
        batch_case("depth 5", "scenarios = [SCENARIO]\ndepths = [5]\nseed_sets = 1\nepisodes_per_set = 1", &["spec.toml", "depths"]),
        batch_case("no scenarios", "scenarios = []\nseed_sets = 1\nepisodes_per_set = 1", &["spec.toml", "scenarios"]),
        batch_case("vary case out of range", "scenarios = [SCENARIO]\nseed_sets = 1\nepisodes_per_set = 1\n[[vary]]\nkey = \"traffic.speed_mps\"\nvalues = [5.0, 0.0]", &["spec.toml", "vary", "speed_mps=0.0", "traffic.speed_mps"]),
        batch_case("vary a key that moved", "scenarios = [SCENARIO]\nseed_sets = 1\nepisodes_per_set = 1\n[[vary]]\nkey = \"planner.monitor\"\nvalues = [false]", &["spec.toml", "vary", "planner.monitor", "planner.ablation.monitor"]),
        batch_case("vary unknown key", "scenarios = [SCENARIO]\nseed_sets = 1\nepisodes_per_set = 1\n[[vary]]\nkey = \"traffic.colour\"\nvalues = [1]", &["spec.toml", "vary", "colour"]),
        batch_case("vary tables without names", "scenarios = [SCENARIO]\nseed_sets = 1\nepisodes_per_set = 1\n[[vary]]\nlabel = \"regime\"\nvalues = [{}, {}]", &["spec.toml", "vary[0].names", "one name per value"]),
        batch_case("vary without values", "scenarios = [SCENARIO]\nseed_sets = 1\nepisodes_per_set = 1\n[[vary]]\nkey = \"depth\"\nvalues = []", &["spec.toml", "vary[0].values"]),
        batch_case("vary through a number", "scenarios = [SCENARIO]\nseed_sets = 1\nepisodes_per_set = 1\n[[vary]]\nkey = \"depth.x\"\nvalues = [1]", &["spec.toml", "vary", "depth.x", "table"]),
        batch_case("no seed sets", "scenarios = [SCENARIO]\nseed_sets = 0\nepisodes_per_set = 1", &["spec.toml", "seed_sets"]),
        batch_case("unknown spec key", "scenarios = [SCENARIO]\nseed_sets = 1\nepisodes_per_set = 1\nworkers = 3", &["spec.toml", "workers"]),
        case("spec names a missing scenario", &["nope.toml", "cannot read"], |d| {
            let spec = common::write(d, "spec.toml", "scenarios = [\"nope.toml\"]\nseed_sets = 1\nepisodes_per_set = 1");
            os(&[&"batch", &spec, &"--out", &d.join("out.csv")])
        }),
        case("batch --out is a folder", &["--out", "folder"], |d| {
            let spec = common::write(d, "spec.toml", &format!("scenarios = [{:?}]\nseed_sets = 1\nepisodes_per_set = 1", common::root().join("scenarios/gap-9.6.toml").to_string_lossy()));
            std::fs::create_dir(d.join("out")).expect("dir");
            os(&[&"batch", &spec, &"--out", &d.join("out")])
        }),
        case("binary journal on resume", &["--resume", "out.csv.journal"], |d| {
            let spec = common::write(d, "spec.toml", &format!("scenarios = [{:?}]\nseed_sets = 1\nepisodes_per_set = 1", common::root().join("scenarios/gap-9.6.toml").to_string_lossy()));
            std::fs::write(d.join("out.csv.journal"), [0xff, 0xfe, 0x00, 0x81, 0x10]).expect("write");
            os(&[&"batch", &spec, &"--out", &d.join("out.csv"), &"--resume", &"--jobs", &"1"])
        }),
        case("journal left behind without --resume", &["out.csv.journal", "--resume"], |d| {
            let spec = common::write(d, "spec.toml", &format!("scenarios = [{:?}]\nseed_sets = 1\nepisodes_per_set = 1", common::root().join("scenarios/gap-9.6.toml").to_string_lossy()));
            common::write(d, "out.csv.journal", "scenario\n");
            os(&[&"batch", &spec, &"--out", &d.join("out.csv"), &"--jobs", &"1"])
        }),
        // Report.
        case("report: infinite merge time", &["results.csv", "record 1", "merge_time_s", "finite"], |d| {
            os(&[&"report", &results_with(d, "merge_time_s", "inf"), &"--out-dir", &d.join("r")])
        }),
        case("report: NaN distance", &["results.csv", "record 1", "min_distance_m"], |d| {
            os(&[&"report", &results_with(d, "min_distance_m", "NaN"), &"--out-dir", &d.join("r")])
        }),
        case("report: infinite gap", &["results.csv", "gap_mean_m"], |d| {
            os(&[&"report", &results_with(d, "gap_mean_m", "inf"), &"--out-dir", &d.join("r")])
        }),
        case("report: unknown outcome", &["results.csv", "record 1"], |d| {
            os(&[&"report", &results_with(d, "outcome", "exploded"), &"--out-dir", &d.join("r")])
        }),
        case("report: --by an axis no row has", &["results.csv", "--by regim", "[[vary]] axis"], |d| {
            os(&[&"report", &results_with(d, "case", "regime=paper"), &"--by", &"regim", &"--out-dir", &d.join("r")])
        }),
        case("report: --out-dir is a file", &["--out-dir", "is a file"], |d| {
            let results = results_with(d, "seed", "1");
            let file = common::write(d, "r", "a file");
            os(&[&"report", &results, &"--out-dir", &file])
        }),
        case("report: binary input", &["junk.csv"], |d| {
            std::fs::write(d.join("junk.csv"), [0xff, 0x00, 0xfe, 0x81]).expect("write");
            os(&[&"report", &d.join("junk.csv"), &"--out-dir", &d.join("r")])
        }),
        case("report: missing input", &["missing.csv", "cannot read"], |d| {
            os(&[&"report", &d.join("missing.csv"), &"--out-dir", &d.join("r")])
        }),
        case("report: input is a folder", &["folder"], |d| {
            std::fs::create_dir(d.join("in.csv")).expect("dir");
            os(&[&"report", &d.join("in.csv"), &"--out-dir", &d.join("r")])
        }),
        // Net.
        case("net: --name escapes --out", &["--name", "../x"], |d| os(&[&"net", &"--out", &d.join("n"), &"--name", &"../x"])),
        case("net: --name with a slash", &["--name"], |d| os(&[&"net", &"--out", &d.join("n"), &"--name", &"a/b"])),
        case("net: endless approach", &["--approach"], |d| os(&[&"net", &"--out", &d.join("n"), &"--approach", &"1e12"])),
        case("net: NaN approach", &["--approach"], |d| os(&[&"net", &"--out", &d.join("n"), &"--approach", &"NaN"])),
        case("net: --out is a file", &["--out", "is a file"], |d| {
            let f = common::write(d, "n", "a file");
            os(&[&"net", &"--out", &f])
        }),
        case("net: nine lanes", &["--lanes"], |d| os(&[&"net", &"--out", &d.join("n"), &"--lanes", &"9"])),
        case("net: steep ramp", &["--ramp-angle"], |d| os(&[&"net", &"--out", &d.join("n"), &"--ramp-angle", &"80"])),
        case("net: zero speed limit", &["--speed-limit"], |d| os(&[&"net", &"--out", &d.join("n"), &"--speed-limit", &"0"])),
        case("net: approach too short for the scenario", &["--approach"], |d| os(&[&"net", &"--out", &d.join("n"), &"--approach", &"30"])),
        // An output that is one of the command's inputs, however it is spelt.
        case("run: --out is the scenario", &["bad.toml", "--out", "the scenario this command reads"], |d| {
            let sc = scenario(d, "seed = 1");
            os(&[&"run", &sc, &"--out", &d.join(".").join("bad.toml")])
        }),
        case("run: --fcd is the network", &["merge.net.xml", "--fcd", "the network this command reads"], |d| {
            let net = d.join("net");
            std::fs::create_dir(&net).expect("dir");
            for f in ["merge.sumocfg", "merge.net.xml"] {
                std::fs::copy(common::root().join("sumo_nets/merge").join(f), net.join(f)).expect("copy");
            }
            let sc = scenario(d, "[network]\nsumocfg = \"net/merge.sumocfg\"");
            os(&[&"run", &sc, &"--fcd", &net.join("merge.net.xml")])
        }),
        case("run: --out and --trace spelt differently", &["--out and --trace name the same file"], |d| {
            let sc = scenario(d, "seed = 1");
            os(&[&"run", &sc, &"--out", &d.join("o.csv"), &"--trace", &d.join(".").join("o.csv")])
        }),
        case("batch: --out is the spec", &["spec.toml", "--out", "the batch spec this command reads"], |d| {
            let sc = common::root().join("scenarios/gap-9.6.toml");
            let spec = common::write(
                d,
                "spec.toml",
                &format!("scenarios = [{:?}]\nseed_sets = 1\nepisodes_per_set = 1", sc.to_string_lossy()),
            );
            os(&[&"batch", &spec, &"--out", &spec, &"--jobs", &"1"])
        }),
        case("batch: --out is a scenario", &["gap.toml", "--out", "the scenario this command reads"], |d| {
            let sc = common::write(
                d,
                "gap.toml",
                &std::fs::read_to_string(common::root().join("scenarios/gap-9.6.toml"))
                    .expect("read")
                    .replace("../sumo_nets", &common::root().join("sumo_nets").to_string_lossy()),
            );
            let spec = common::write(
                d,
                "spec.toml",
                "scenarios = [\"gap.toml\"]\nseed_sets = 1\nepisodes_per_set = 1",
            );
            os(&[&"batch", &spec, &"--out", &sc, &"--jobs", &"1"])
        }),
        case("report: --out-dir would write over a result CSV", &["cells.csv", "--out-dir", "a result CSV"], |d| {
            let results = results_with(d, "seed", "1");
            let cells = d.join("cells.csv");
            std::fs::rename(&results, &cells).expect("rename");
            os(&[&"report", &cells, &"--out-dir", &d])
        }),
        case("batch: a key missing from the spec", &["spec.toml", "key 'seed_sets'", "missing"], |d| {
            let spec = common::write(d, "spec.toml", "name = \"x\"\nscenarios = []\n");
            os(&[&"batch", &spec, &"--out", &d.join("out.csv"), &"--jobs", &"1"])
        }),
        case("plot-episode: --out is the scenario", &["bad.svg", "--out", "the scenario this command reads"], |d| {
            let sc = scenario(d, "seed = 1");
            std::fs::rename(&sc, d.join("bad.svg")).expect("rename");
            os(&[&"plot-episode", &d.join("bad.svg"), &"--out", &d.join("bad")])
        }),
        // Plot-episode.
        case("plot-episode: folder missing", &["--out", "no-such"], |d| {
            os(&[&"plot-episode", &common::root().join("scenarios/gap-9.6.toml"), &"--seed", &"1", &"--out", &d.join("no-such/p")])
        }),
        case("plot-episode: the SVG path is a folder", &["--out", "p.svg", "folder"], |d| {
            std::fs::create_dir(d.join("p.svg")).expect("dir");
            os(&[&"plot-episode", &common::root().join("scenarios/gap-9.6.toml"), &"--seed", &"1", &"--out", &d.join("p")])
        }),
    ];
    let mut gui = case(
        "run --gui without a display",
        &["sumo-gui needs a display", "DISPLAY"],
        |d| {
            os(&[
                &"run",
                &common::root().join("scenarios/gap-9.6.toml"),
                &"--gui",
                &"--out",
                &d.join("out.csv"),
            ])
        },
    );
    gui.env = vec![("DISPLAY", String::new())];
    v.push(gui);
    let mut no_sumo = case("batch without libsumo", &["libsumo", "1.28.0"], |d| {
        let spec = common::write(
            d,
            "spec.toml",
            &format!(
                "scenarios = [{:?}]\nseed_sets = 1\nepisodes_per_set = 1",
                common::root().join("scenarios/gap-9.6.toml").to_string_lossy()
            ),
        );
        std::fs::create_dir(d.join("empty-venv")).expect("dir");
        os(&[&"batch", &spec, &"--out", &d.join("out.csv"), &"--jobs", &"1"])
    });
    no_sumo.env = vec![("PYTHONPATH", String::new())];
    v.push(no_sumo);
    v
}

#[test]
fn every_class_of_bad_input_is_refused_in_one_line_and_changes_nothing() {
    let cases = cases();
    assert!(cases.len() >= 60, "{} cases", cases.len());
    let mut failures = Vec::new();
    for c in &cases {
        let dir = tempfile::tempdir().expect("dir");
        let args = (c.setup)(dir.path());
        let before = snapshot(dir.path());
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_densemerge"));
        cmd.args(&args).current_dir(dir.path());
        for (k, v) in &c.env {
            cmd.env(k, v);
        }
        if c.name == "batch without libsumo" {
            cmd.env("DENSEMERGE_VENV", dir.path().join("empty-venv"));
        }
        let out = cmd.output().expect("binary runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        let mut why = Vec::new();
        if out.status.code() != Some(2) {
            why.push(format!("exit {:?}", out.status.code()));
        }
        let lines: Vec<&str> = stderr.trim_end().lines().collect();
        let clap_usage = lines.first().is_some_and(|l| l.starts_with("error:"));
        if lines.len() != 1 && !clap_usage {
            why.push(format!("{} lines", lines.len()));
        }
        for n in &c.needles {
            if !stderr.contains(n) {
                why.push(format!("{n:?} missing"));
            }
        }
        if snapshot(dir.path()) != before {
            why.push("the file system changed".into());
        }
        if !why.is_empty() {
            failures.push(format!("{}: {}: {}", c.name, why.join(", "), stderr.trim_end()));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}
