//! `densemerge report` on result rows made here: scenarios that share a gap
//! stay apart in the tables and the plots, cells with no merge are drawn as
//! such, and both pictures are written; a sweep of a thousand cells prints a
//! digest that fits a terminal; a failing episode of a real batch is named
//! with a replay command that reproduces its row.

mod common;

use std::path::Path;
use std::process::Command;

/// A results CSV of `cells` (scenario name, merge times; `None`: a timeout),
/// built from one real row of `densemerge run`.
fn results(dir: &Path, cells: &[(&str, &[Option<f64>])]) -> std::path::PathBuf {
    let one = dir.join("one.csv");
    let st = Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .args(["run", "--seed", "1", "--out"])
        .arg(&one)
        .arg(common::root().join("scenarios/gap-9.6.toml"))
        .output()
        .expect("binary runs");
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let text = std::fs::read_to_string(&one).expect("row");
    let mut lines = text.lines();
    let header = lines.next().expect("header").to_string();
    let row: Vec<String> = lines.next().expect("row").split(',').map(str::to_string).collect();
    let col = |name: &str| header.split(',').position(|h| h == name).expect("column");
    let (scenario, seed, outcome, time) = (col("scenario"), col("seed"), col("outcome"), col("merge_time_s"));
    let mut out = vec![header.clone()];
    for (name, times) in cells {
        for (k, t) in times.iter().enumerate() {
            let mut r = row.clone();
            r[scenario] = name.to_string();
            r[seed] = (100 + k).to_string();
            r[outcome] = if t.is_some() { "merged" } else { "timeout" }.into();
            r[time] = t.map(|t| format!("{t:.1}")).unwrap_or_default();
            out.push(r.join(","));
        }
    }
    common::write(dir, "results.csv", &(out.join("\n") + "\n"))
}

#[test]
fn seven_scenarios_sharing_a_gap_stay_apart_and_an_unmerged_cell_shows_as_such() {
    let dir = tempfile::tempdir().expect("tmp");
    let names: Vec<String> = (1..=7).map(|i| format!("dense-{i}")).collect();
    let times: [&[Option<f64>]; 7] = [
        &[Some(6.2), Some(7.0), Some(7.5), Some(9.1)],
        &[Some(10.0), Some(11.0), Some(12.0), Some(30.0)],
        &[Some(3.0), Some(4.0), None, None],
        &[None, None, None, None],
        &[Some(5.0), Some(5.0), Some(5.0), Some(5.0)],
        &[Some(8.0), Some(9.0), Some(10.0), Some(11.0)],
        &[Some(2.0), Some(3.0), Some(4.0), Some(5.0)],
    ];
    let cells: Vec<(&str, &[Option<f64>])> = names.iter().map(String::as_str).zip(times).collect();
    let csv = results(dir.path(), &cells);
    let out = dir.path().join("rep");
    let o = Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .arg("report")
        .arg(&csv)
        .arg("--out-dir")
        .arg(&out)
        .output()
        .expect("binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    let header = md
        .lines()
        .find(|l| l.starts_with("| ") && l.contains("dense-1"))
        .expect("a header row");
    for n in &names {
        assert_eq!(header.matches(&format!(" {n} |")).count(), 1, "{n} once in {header}");
    }
    // SVG text elements hold their text on a line of its own.
    let svg = std::fs::read_to_string(out.join("merge_times.svg"))
        .expect("svg")
        .lines()
        .map(str::trim)
        .collect::<String>();
    for n in &names {
        assert!(svg.contains(&format!(">{n}<")), "label {n} in the plot");
    }
    assert_eq!(svg.matches("0 % merged").count(), 1, "one cell never merged");
    assert!(svg.contains("1.5 IQR"), "the caption states the whiskers");
    let cdf = std::fs::read_to_string(out.join("merge_time_cdf.svg")).expect("cdf svg");
    assert!(cdf.contains("dense-7") && cdf.contains("merge time t (s)"));
    assert!(out.join("merge_times.png").is_file() && out.join("merge_time_cdf.png").is_file());
}

fn report(args: &[&std::ffi::OsStr]) -> std::process::Output {
    // Under umask 022 the files must come out 0644, as any file the user makes.
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg("umask 022; exec \"$0\" report \"$@\"")
        .arg(env!("CARGO_BIN_EXE_densemerge"))
        .args(args);
    cmd.output().expect("binary runs")
}

#[test]
fn a_sweep_of_a_thousand_cells_prints_a_digest_that_fits_a_terminal_and_facets_its_pictures() {
    let dir = tempfile::tempdir().expect("tmp");
    let csv = results(dir.path(), &[("env1", &[Some(9.0), None, Some(12.0)])]);
    // Give the three rows every case of a 4 × 5 × 6 × 9 sweep: 1,080 cases, 3,240 rows.
    let text = std::fs::read_to_string(&csv).expect("csv");
    let mut lines = text.lines();
    let header = lines.next().expect("header");
    let col = |name: &str| header.split(',').position(|h| h == name).expect("column");
    let (case, speed_col, gap_col) = (col("case"), col("traffic_speed_mps"), col("gap_mean_m"));
    let body: Vec<&str> = lines.collect();
    let mut out = vec![header.to_string()];
    for regime in ["paper", "yield", "block", "none"] {
        for speed in [1, 2, 3, 5, 8] {
            for gap in ["1.5", "2.4", "3.6", "4.8", "9.6", "12"] {
                for wave in 0..9 {
                    for row in &body {
                        let mut r: Vec<&str> = row.split(',').collect();
                        let label = format!("regime={regime} speed={speed} gap={gap} wave=w{wave}");
                        let speed = speed.to_string();
                        (r[case], r[speed_col], r[gap_col]) = (&label, &speed, gap);
                        out.push(r.join(","));
                    }
                }
            }
        }
    }
    let big = common::write(dir.path(), "sweep.csv", &(out.join("\n") + "\n"));
    let rep = dir.path().join("rep");
    let o = report(&[
        big.as_os_str(),
        "--by".as_ref(),
        "regime".as_ref(),
        "--out-dir".as_ref(),
        rep.as_os_str(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let lines = stdout.lines().count();
    let widest = stdout.lines().map(|l| l.chars().count()).max().unwrap_or(0);
    assert!(lines < 200 && widest <= 160, "{lines} lines, {widest} wide:\n{stdout}");
    let asked = stdout.find("### Outcomes by regime").expect("the asked groups");
    let digest = stdout.find("### Digest").expect("the digest");
    assert!(asked < digest, "what was asked comes first");
    assert!(stdout.contains("3240 episodes in 1080 cells"), "{stdout}");
    assert!(
        !stdout.contains("### Mean merge time"),
        "the 1,080-column Table I is not printed"
    );
    // Per cell, everything is in the files.
    let md = std::fs::read_to_string(rep.join("report.md")).expect("report.md");
    assert!(
        md.contains("env1 [regime=none speed=8 gap=12 wave=w8]"),
        "every cell in report.md"
    );
    let cells = std::fs::read_to_string(rep.join("cells.csv")).expect("cells.csv");
    assert_eq!(cells.lines().count(), 1081);
    // The pictures are small multiples, not 1,080 boxes; the per-cell ones are not drawn.
    let svg = std::fs::read_to_string(rep.join("facet_success.svg")).expect("facet svg");
    assert!(
        svg.contains("regime = paper") && svg.contains("speed (m/s)"),
        "panels by regime, x the speed"
    );
    assert!(!rep.join("merge_times.png").exists());
    for f in [
        "report.html",
        "facet_success.png",
        "facet_merge_times.png",
        "cdf_by_colour.png",
        "imposed_vs_merge_time.png",
    ] {
        assert!(rep.join(f).is_file(), "{f}");
    }
    use std::os::unix::fs::PermissionsExt;
    let mode = std::fs::metadata(rep.join("report.md"))
        .expect("meta")
        .permissions()
        .mode()
        & 0o777;
    assert_eq!(mode, 0o644, "the files follow the umask");
    // A layout asked along an axis that does not vary is refused, naming it.
    let o = report(&[
        big.as_os_str(),
        "--facet".as_ref(),
        "interaction".as_ref(),
        "--out-dir".as_ref(),
        rep.as_os_str(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("--facet: 'interaction' is not an axis"),
        "{err}"
    );
}

#[test]
fn a_batch_episode_that_collided_is_named_with_a_command_that_replays_its_row() {
    let dir = tempfile::tempdir().expect("tmp");
    let sc = format!("{:?}", common::root().join("scenarios/gap-9.6.toml").to_string_lossy());
    let spec = common::write(
        dir.path(),
        "pair.toml",
        &format!(
            "name = \"pair\"\nscenarios = [{sc}]\npolicies = [\"game-tree\"]\ndepths = [1]\nseed_sets = 1\nepisodes_per_set = 1\nbase_seed = 7\n\n[[vary]]\nlabel = \"speed\"\nkey = \"traffic.speed_mps\"\nvalues = [4.0, 5.0]\n"
        ),
    );
    let out = dir.path().join("pair.csv");
    let o = Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .args(["batch", "--jobs", "1", "--out"])
        .arg(&out)
        .arg(&spec)
        .output()
        .expect("batch runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let original = std::fs::read_to_string(&out).expect("rows");
    // Make the second episode's row a collision, as a failing batch would have it.
    let mut lines: Vec<String> = original.lines().map(str::to_string).collect();
    assert_eq!(lines.len(), 3, "{original}");
    lines[2] = lines[2].replacen(",merged,", ",collision,", 1);
    assert!(lines[2].contains(",collision,"), "{}", lines[2]);
    let failed = common::write(dir.path(), "failed.csv", &(lines.join("\n") + "\n"));
    let rep = dir.path().join("rep");
    let o = report(&[
        failed.as_os_str(),
        "--spec".as_ref(),
        spec.as_os_str(),
        "--out-dir".as_ref(),
        rep.as_os_str(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("collisions 1"), "{stdout}");
    let named = stdout
        .lines()
        .find(|l| l.starts_with("- collision · "))
        .unwrap_or_else(|| panic!("the failure named: {stdout}"));
    assert!(
        named.contains("gap-9.6 [speed=5.0]") && named.contains("seed 7"),
        "{named}"
    );
    let command = stdout
        .lines()
        .skip_while(|l| !l.starts_with("- collision · "))
        .nth(1)
        .and_then(|l| l.trim().strip_prefix('`')?.strip_suffix('`'))
        .unwrap_or_else(|| panic!("a replay command under it: {stdout}"));
    let html = std::fs::read_to_string(rep.join("report.html")).expect("page");
    assert!(
        html.contains(&command.replace('"', "&quot;")),
        "the page lists the command"
    );
    // The command, run as printed (with --out added), gives the batch's row.
    let words: Vec<&str> = command.split_whitespace().collect();
    assert_eq!(&words[..2], ["densemerge", "run"], "{command}");
    let replayed = dir.path().join("replayed.csv");
    let o = Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .args(&words[1..])
        .arg("--out")
        .arg(&replayed)
        .current_dir(dir.path())
        .output()
        .expect("run");
    assert!(o.status.success(), "{command}: {}", String::from_utf8_lossy(&o.stderr));
    let replayed = common::rows_by_name(&std::fs::read_to_string(&replayed).expect("row"), &[]);
    let batch_rows = common::rows_by_name(&original, &[]);
    assert_eq!(replayed[0], batch_rows[1], "the replay is the batch's episode");
    assert!(common::files_with_extension(dir.path(), "csv")
        .iter()
        .any(|p| p.to_string_lossy().ends_with("seed7.decisions.csv")));
}
