//! `densemerge report` on result rows made here: scenarios that share a gap
//! stay apart in the tables and the plots, cells with no merge are drawn as
//! such, and both pictures are written.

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
