//! Batch runs with real SUMO in worker processes: determinism across worker
//! counts, resume after a kill, injected failures, shards, and the report.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn spec(dir: &Path, episodes: u32) -> PathBuf {
    let sc = |f: &str| format!("{:?}", common::root().join("scenarios").join(f).to_string_lossy());
    let text = format!(
        "name = \"mini\"\nscenarios = [{}, {}]\npolicies = [\"game-tree\"]\ndepths = [1, 2]\nseed_sets = 2\nepisodes_per_set = {episodes}\nbase_seed = 500\n",
        sc("gap-9.6.toml"),
        sc("gap-4.8.toml")
    );
    common::write(dir, "mini.toml", &text)
}

fn batch(spec: &Path, out: &Path, extra: &[&str], env: &[(&str, &str)]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_densemerge"));
    cmd.arg("batch").arg(spec).arg("--out").arg(out).args(extra);
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd.output().expect("batch runs")
}

fn ok(o: &Output) -> String {
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "batch failed: {err}");
    err
}

#[test]
fn one_and_two_workers_give_byte_identical_csv() {
    let dir = tempfile::tempdir().expect("dir");
    let spec = spec(dir.path(), 3);
    let (a, b) = (dir.path().join("j1.csv"), dir.path().join("j2.csv"));
    ok(&batch(&spec, &a, &["--jobs", "1"], &[]));
    ok(&batch(&spec, &b, &["--jobs", "2"], &[]));
    let (ta, tb) = (std::fs::read(&a).expect("j1"), std::fs::read(&b).expect("j2"));
    assert_eq!(ta, tb);
    let text = String::from_utf8_lossy(&ta);
    assert_eq!(text.lines().count(), 1 + 2 * 2 * 2 * 3, "header + every episode");
    assert!(!dir.path().join("j1.csv.journal").exists(), "journal removed when done");
}

#[test]
fn three_workers_more_workers_than_episodes_and_thirds_give_the_same_rows() {
    let dir = tempfile::tempdir().expect("dir");
    let spec = spec(dir.path(), 1);
    let one = dir.path().join("one.csv");
    ok(&batch(&spec, &one, &["--jobs", "1"], &[]));
    let whole = std::fs::read_to_string(&one).expect("one");
    assert_eq!(whole.lines().count(), 1 + 2 * 2 * 2, "header + 8 episodes");
    for jobs in ["3", "9"] {
        let out = dir.path().join(format!("jobs{jobs}.csv"));
        ok(&batch(&spec, &out, &["--jobs", jobs], &[]));
        assert_eq!(std::fs::read_to_string(&out).expect("csv"), whole, "--jobs {jobs}");
    }
    let mut thirds = Vec::new();
    for k in 1..=3 {
        let out = dir.path().join(format!("third{k}.csv"));
        ok(&batch(&spec, &out, &["--jobs", "2", "--shard", &format!("{k}/3")], &[]));
        thirds.extend(
            std::fs::read_to_string(&out)
                .expect("shard")
                .lines()
                .skip(1)
                .map(String::from),
        );
    }
    let mut all: Vec<String> = whole.lines().skip(1).map(String::from).collect();
    assert_eq!(thirds.len(), all.len(), "every episode in exactly one third");
    thirds.sort();
    all.sort();
    assert_eq!(thirds, all);
}

#[test]
fn a_killed_batch_resumes_to_the_same_csv_without_redoing_rows() {
    let dir = tempfile::tempdir().expect("dir");
    let spec = spec(dir.path(), 3);
    let whole = dir.path().join("whole.csv");
    ok(&batch(&spec, &whole, &["--jobs", "2"], &[]));

    let out = dir.path().join("killed.csv");
    let journal = dir.path().join("killed.csv.journal");
    let mut child = Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .arg("batch")
        .arg(&spec)
        .arg("--out")
        .arg(&out)
        .args(["--jobs", "1"])
        .stderr(Stdio::null())
        .spawn()
        .expect("batch starts");
    let started = Instant::now();
    let finished_rows = |p: &Path| std::fs::read_to_string(p).map_or(0, |t| t.lines().count().saturating_sub(1));
    while finished_rows(&journal) < 4 {
        assert!(started.elapsed() < Duration::from_secs(120), "batch made no progress");
        assert!(
            child.try_wait().expect("status").is_none(),
            "finished before it could be killed"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    child.kill().expect("kill");
    child.wait().expect("reaped");
    assert!(!out.exists(), "no final CSV from a killed batch");
    let kept = finished_rows(&journal);
    assert!(kept >= 4);
    // Mark one finished row as the job would never make it: a resume that ran
    // the job again would lose the mark.
    let original = mark_first_row(&journal, "min_distance_m", "123.456");

    // Without --resume the journal is not overwritten.
    let refused = batch(&spec, &out, &["--jobs", "1"], &[]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--resume"));

    let jobs = dir.path().join("jobs.log");
    let jobs_s = jobs.to_string_lossy().into_owned();
    let err = ok(&batch(
        &spec,
        &out,
        &["--jobs", "2", "--resume"],
        &[("DENSEMERGE_JOB_LOG", &jobs_s)],
    ));
    // Every complete journal line is kept (a line torn by the kill is run again).
    let resumed: usize = err
        .split(" resumed)")
        .next()
        .and_then(|head| head.rsplit('(').next())
        .and_then(|n| n.parse().ok())
        .expect("the summary says how many rows were resumed");
    assert!(
        resumed == kept || resumed + 1 == kept,
        "kept {kept}, resumed {resumed}: {err}"
    );
    let total = 2 * 2 * 2 * 3;
    assert!(
        err.contains(&format!("({resumed} already done, {} to run)", total - resumed)),
        "only the unfinished episodes ran: {err}"
    );
    let ran = std::fs::read_to_string(&jobs).map_or(0, |t| t.lines().count());
    assert_eq!(ran, total - resumed, "the workers ran only the unfinished episodes");
    let after = std::fs::read_to_string(&out).expect("resumed");
    assert_eq!(
        after.matches("123.456").count(),
        1,
        "the marked row was kept, not re-run"
    );
    assert_eq!(
        after.replacen("123.456", &original, 1),
        std::fs::read_to_string(&whole).expect("whole"),
        "and every other row is the whole batch's"
    );
}

/// Sets `column` of the first data row of the CSV at `path` to `value`;
/// returns the value it had.
fn mark_first_row(path: &Path, column: &str, value: &str) -> String {
    let text = std::fs::read_to_string(path).expect("csv");
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().expect("header").clone();
    let at = header.iter().position(|h| h == column).expect("column");
    let mut records: Vec<csv::StringRecord> = reader.records().filter_map(Result::ok).collect();
    let mut first: Vec<String> = records[0].iter().map(String::from).collect();
    let original = std::mem::replace(&mut first[at], value.to_string());
    records[0] = csv::StringRecord::from(first);
    let mut w = csv::Writer::from_path(path).expect("writer");
    w.write_record(&header).expect("header");
    for r in &records {
        w.write_record(r).expect("row");
    }
    w.flush().expect("flush");
    original
}

#[test]
fn failing_episodes_become_error_rows_and_the_batch_completes() {
    let dir = tempfile::tempdir().expect("dir");
    let spec = spec(dir.path(), 2);
    for (fault, needle) in [
        ("panic@501", "panic: injected"),
        ("abort@501", "signal 6"),
        ("error@501", "injected simulator error"),
    ] {
        let out = dir.path().join(format!("{}.csv", fault.replace('@', "-")));
        ok(&batch(&spec, &out, &["--jobs", "2"], &[("DENSEMERGE_FAULT", fault)]));
        let text = std::fs::read_to_string(&out).expect("csv");
        let rows: Vec<&str> = text.lines().skip(1).collect();
        assert_eq!(rows.len(), 2 * 2 * 2 * 2);
        let errors: Vec<&&str> = rows.iter().filter(|r| r.contains(",error,")).collect();
        // Seed 501 runs once per scenario and depth.
        assert_eq!(errors.len(), 4, "{fault}: {errors:?}");
        assert!(
            errors.iter().all(|r| r.contains(needle) && r.contains(",501,")),
            "{fault}: {errors:?}"
        );
        assert!(rows
            .iter()
            .filter(|r| !r.contains(",error,"))
            .all(|r| r.contains(",merged,")));
    }
}

#[test]
fn shards_together_equal_the_whole_and_report_reads_them_as_one() {
    let dir = tempfile::tempdir().expect("dir");
    let spec = spec(dir.path(), 2);
    let whole = dir.path().join("whole.csv");
    let (s1, s2) = (dir.path().join("s1.csv"), dir.path().join("s2.csv"));
    ok(&batch(&spec, &whole, &[], &[]));
    ok(&batch(&spec, &s1, &["--shard", "1/2"], &[]));
    ok(&batch(&spec, &s2, &["--shard", "2/2"], &[]));
    let lines = |p: &Path| {
        std::fs::read_to_string(p)
            .expect("csv")
            .lines()
            .skip(1)
            .map(String::from)
            .collect::<Vec<_>>()
    };
    let mut union = [lines(&s1), lines(&s2)].concat();
    let mut all = lines(&whole);
    assert!(!lines(&s1).is_empty() && !lines(&s2).is_empty());
    union.sort();
    all.sort();
    assert_eq!(union, all);

    let report = |files: &[&Path], dir: &Path| {
        let o = Command::new(env!("CARGO_BIN_EXE_densemerge"))
            .arg("report")
            .args(files)
            .arg("--out-dir")
            .arg(dir)
            .output()
            .expect("report runs");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout).expect("utf8")
    };
    let from_whole = report(&[&whole], &dir.path().join("r-whole"));
    let from_shards = report(&[&s1, &s2], &dir.path().join("r-shards"));
    assert_eq!(from_whole, from_shards);
    assert!(from_whole.contains("| Depth | 4.8m gap | 9.6m gap |"), "{from_whole}");
    assert!(from_whole.contains("| 1 → 2 |"));
    for f in ["report.md", "cells.csv", "merge_times.svg", "merge_times.png"] {
        assert!(dir.path().join("r-whole").join(f).exists(), "{f}");
    }
}

#[test]
fn a_bad_spec_is_refused_with_its_key() {
    let dir = tempfile::tempdir().expect("dir");
    let spec = common::write(
        dir.path(),
        "bad.toml",
        "scenarios = []\nseed_sets = 1\nepisodes_per_set = 1\n",
    );
    let o = batch(&spec, &dir.path().join("x.csv"), &[], &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("key 'scenarios'"));
    let spec = common::write(
        dir.path(),
        "bad2.toml",
        "scenarios = [\"a.toml\"]\nseed_sets = 1\nepisodes_per_set = 1\ncolour = 3\n",
    );
    let o = batch(&spec, &dir.path().join("x.csv"), &[], &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("colour"));
    assert!(!dir.path().join("x.csv").exists());
}

#[test]
fn resume_keeps_only_rows_made_with_the_same_configuration() {
    let dir = tempfile::tempdir().expect("dir");
    let net = common::root().join("sumo_nets/merge/merge.sumocfg");
    let scenario = |noise: f64| {
        common::write(
            dir.path(),
            "s.toml",
            &format!(
                "name = \"same-name\"\npolicy = \"gap-acceptance\"\ntimeout_s = 20.0\n[traffic]\ngap_mean_m = 9.6\ngap_noise_m = {noise}\n[network]\nsumocfg = {:?}\n",
                net.to_string_lossy()
            ),
        )
    };
    scenario(0.8);
    let spec = common::write(
        dir.path(),
        "spec.toml",
        "scenarios = [\"s.toml\"]\nseed_sets = 1\nepisodes_per_set = 2\nbase_seed = 40\n",
    );
    let out = dir.path().join("out.csv");
    ok(&batch(&spec, &out, &["--jobs", "1"], &[]));
    let first = std::fs::read_to_string(&out).expect("csv");
    // The same configuration resumes everything; another one under the same name nothing.
    let again = ok(&batch(&spec, &out, &["--jobs", "1", "--resume"], &[]));
    assert!(again.contains("(2 already done, 0 to run)"), "{again}");
    assert_eq!(std::fs::read_to_string(&out).expect("csv"), first);
    scenario(0.4);
    let changed = ok(&batch(&spec, &out, &["--jobs", "1", "--resume"], &[]));
    assert!(changed.contains("(0 already done, 2 to run)"), "{changed}");
    let second = std::fs::read_to_string(&out).expect("csv");
    let config = |text: &str| -> Vec<String> {
        let mut r = csv::Reader::from_reader(text.as_bytes());
        let at = r
            .headers()
            .expect("header")
            .iter()
            .position(|h| h == "config")
            .expect("config column");
        r.records().map(|rec| rec.expect("row")[at].to_string()).collect()
    };
    let (a, b) = (config(&first), config(&second));
    assert_eq!(a.len(), 2);
    assert!(a.iter().all(|c| c.len() == 16) && a[0] == a[1]);
    assert_ne!(a, b, "the rows were made again under the new configuration");
    // A row whose own columns contradict its fingerprint (here its gap, edited
    // by hand) is no row of the job: it runs again, the other is kept.
    let original = mark_first_row(&out, "gap_mean_m", "9.9");
    let edited = ok(&batch(&spec, &out, &["--jobs", "1", "--resume"], &[]));
    assert!(edited.contains("(1 already done, 1 to run)"), "{edited}");
    let healed = std::fs::read_to_string(&out).expect("csv");
    assert!(
        !healed.contains(",9.9,") && healed.contains(&format!(",{original},")),
        "{healed}"
    );
}

#[test]
fn two_workers_run_and_a_resumed_row_is_kept_as_it_was() {
    let dir = tempfile::tempdir().expect("dir");
    let spec = spec(dir.path(), 2);
    let out = dir.path().join("out.csv");
    let log = dir.path().join("workers.log");
    let log_s = log.to_string_lossy().into_owned();
    ok(&batch(
        &spec,
        &out,
        &["--jobs", "2"],
        &[("DENSEMERGE_WORKER_LOG", &log_s)],
    ));
    let pids: std::collections::BTreeSet<String> = std::fs::read_to_string(&log)
        .expect("log")
        .lines()
        .map(String::from)
        .collect();
    assert_eq!(pids.len(), 2, "two worker processes ran: {pids:?}");

    // A row edited in the finished output survives --resume: it is kept, not re-run.
    let text = std::fs::read_to_string(&out).expect("csv");
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().expect("header").clone();
    let at = header.iter().position(|h| h == "min_distance_m").expect("column");
    let mut records: Vec<csv::StringRecord> = reader.records().map(|r| r.expect("row")).collect();
    let mut edited: Vec<String> = records[3].iter().map(String::from).collect();
    edited[at] = "123.456".into();
    records[3] = csv::StringRecord::from(edited);
    let mut w = csv::Writer::from_path(&out).expect("writer");
    w.write_record(&header).expect("header");
    for r in &records {
        w.write_record(r).expect("row");
    }
    w.flush().expect("flush");
    drop(w);
    let err = ok(&batch(&spec, &out, &["--jobs", "2", "--resume"], &[]));
    assert!(err.contains("(16 already done, 0 to run)"), "{err}");
    let after = std::fs::read_to_string(&out).expect("csv");
    assert!(after.contains("123.456"), "the edited row was kept");
    assert_eq!(after.matches("123.456").count(), 1);
}

#[test]
fn another_seed_gives_another_episode() {
    let sc = common::root().join("scenarios/gap-4.8.toml");
    let row = |seed: &str| {
        let out = Command::new(env!("CARGO_BIN_EXE_densemerge"))
            .arg("run")
            .arg(&sc)
            .args(["--seed", seed])
            .output()
            .expect("runs");
        assert!(out.status.success());
        let text = String::from_utf8_lossy(&out.stdout).into_owned();
        // Every column but the seed and the wall-clock ones, by name.
        common::rows_by_name(&text, &["seed"])
    };
    let (a, b, c) = (row("1"), row("2"), row("1"));
    assert_eq!(a, c, "the same seed gives the same episode, column for column");
    let differing: Vec<&str> = a[0]
        .iter()
        .zip(&b[0])
        .filter(|(x, y)| x != y)
        .map(|(x, _)| x.0.as_str())
        .collect();
    assert!(
        ["merge_time_s", "min_distance_m", "sim_steps"]
            .iter()
            .any(|c| differing.contains(c)),
        "another seed gives another episode: {differing:?}"
    );
}

#[test]
fn vary_cases_reach_the_workers_and_report_groups_them() {
    let dir = tempfile::tempdir().expect("dir");
    let sc = format!("{:?}", common::root().join("scenarios/gap-9.6.toml").to_string_lossy());
    let spec = common::write(
        dir.path(),
        "vary.toml",
        &format!(
            "scenarios = [{sc}]\nseed_sets = 1\nepisodes_per_set = 2\n\
             [[vary]]\nlabel = \"speed\"\nkey = \"traffic.speed_mps\"\nvalues = [3.0, 6.0]\n\
             [[vary]]\nlabel = \"regime\"\nnames = [\"paper\", \"none\"]\n\
             values = [{{}}, {{ \"threshold.reaction_min_m\" = 3.7, \"threshold.reaction_max_m\" = 3.7 }}]\n"
        ),
    );
    let (a, b) = (dir.path().join("a.csv"), dir.path().join("b.csv"));
    ok(&batch(&spec, &a, &["--jobs", "2"], &[]));
    ok(&batch(&spec, &b, &["--jobs", "1"], &[]));
    let text = std::fs::read_to_string(&a).expect("csv");
    assert_eq!(
        text,
        std::fs::read_to_string(&b).expect("csv"),
        "the same on any number of workers"
    );
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let rows: Vec<densemerge::report::row::EpisodeRow> = reader.deserialize().map(|r| r.expect("row")).collect();
    assert_eq!(rows.len(), 2 * 2 * 2);
    for r in &rows {
        let speed = if r.case.contains("speed=3.0") { 3.0 } else { 6.0 };
        assert_eq!(
            r.traffic_speed_mps, speed,
            "the case's speed reached the episode: {}",
            r.case
        );
        let reacts = if r.case.contains("regime=none") {
            "3.7:3.7"
        } else {
            "-1.5:0.4"
        };
        assert_eq!(r.reaction_range_m, reacts, "{}", r.case);
    }
    let cases: std::collections::BTreeSet<&str> = rows.iter().map(|r| r.case.as_str()).collect();
    assert_eq!(cases.len(), 4);
    let report = Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .arg("report")
        .arg(&a)
        .arg("--out-dir")
        .arg(dir.path().join("rep"))
        .args(["--by", "regime"])
        .output()
        .expect("report runs");
    assert!(report.status.success(), "{}", String::from_utf8_lossy(&report.stderr));
    let md = String::from_utf8_lossy(&report.stdout);
    assert!(md.contains("### Outcomes by regime"), "{md}");
    assert!(md.contains("| none | 4 |") && md.contains("| paper | 4 |"), "{md}");
    assert!(
        md.contains("gap-9.6 [speed=3.0 regime=none]"),
        "cells are named by their case: {md}"
    );
}
