//! `run --gui`: the same episode in sumo-gui through traci. Needs a display, so
//! it is ignored in the plain `cargo test`; `scripts/test.sh` runs it under
//! `xvfb-run` (`cargo test --test gui -- --ignored`).

mod common;

use std::process::Command;

fn row_without_wall(path: &std::path::Path) -> String {
    let text = std::fs::read_to_string(path).expect("csv");
    let line = text.lines().nth(1).expect("row").to_string();
    // The wall_* columns are the last four.
    line.rsplitn(5, ',').last().expect("columns").to_string()
}

#[test]
#[ignore = "needs a display: scripts/test.sh runs it under xvfb-run"]
fn the_gui_episode_is_the_headless_episode() {
    assert!(
        std::env::var_os("DISPLAY").is_some(),
        "no DISPLAY: run under xvfb-run (scripts/test.sh does)"
    );
    let dir = tempfile::tempdir().expect("dir");
    let scenario = common::root().join("scenarios/gap-9.6.toml");
    let mut rows = Vec::new();
    for gui in [false, true] {
        let out = dir.path().join(format!("gui-{gui}.csv"));
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_densemerge"));
        cmd.arg("run").arg(&scenario).args(["--seed", "2", "--out"]).arg(&out);
        if gui {
            cmd.arg("--gui");
        }
        let status = cmd.status().expect("runs");
        assert!(status.success(), "gui = {gui}");
        rows.push(row_without_wall(&out));
    }
    assert_eq!(rows[0], rows[1]);
}
