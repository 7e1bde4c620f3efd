//! `run --gui`: the same episode in sumo-gui through traci. Needs a display, so
//! it is ignored in the plain `cargo test`; `scripts/test.sh` runs it under
//! `xvfb-run` (`cargo test --test gui -- --ignored`).

mod common;

use std::process::Command;

fn row_without_wall(path: &std::path::Path) -> String {
    let text = std::fs::read_to_string(path).expect("csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let row: Vec<&str> = lines.next().expect("row").split(',').collect();
    // Everything but the wall_* columns.
    (0..header.len())
        .filter(|&i| !header[i].starts_with("wall_"))
        .map(|i| row[i])
        .collect::<Vec<_>>()
        .join(",")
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
            cmd.args(["--gui", "--gui-close", "--gui-delay", "0"]);
        }
        let status = cmd.status().expect("runs");
        assert!(status.success(), "gui = {gui}");
        rows.push(row_without_wall(&out));
    }
    assert_eq!(rows[0], rows[1]);
}

/// Pixels of `img` within ±40 per channel of colour `rgb` (sumo-gui shades its
/// car shapes), within the central `share` of its width and height.
fn count_colour(img: &image::RgbaImage, rgb: (u8, u8, u8), share: f64) -> usize {
    let (w, h) = img.dimensions();
    let (x0, x1) = (
        (w as f64 * (0.5 - share / 2.0)) as u32,
        (w as f64 * (0.5 + share / 2.0)) as u32,
    );
    let (y0, y1) = (
        (h as f64 * (0.5 - share / 2.0)) as u32,
        (h as f64 * (0.5 + share / 2.0)) as u32,
    );
    let mut n = 0;
    for y in y0..y1 {
        for x in x0..x1 {
            let p = img.get_pixel(x, y);
            let near = |a: u8, b: u8| a.abs_diff(b) <= 40;
            if near(p[0], rgb.0) && near(p[1], rgb.1) && near(p[2], rgb.2) {
                n += 1;
            }
        }
    }
    n
}

#[test]
#[ignore = "needs a display: scripts/test.sh runs it under xvfb-run"]
fn screenshots_track_the_ego_and_colour_the_rear_car_by_its_mode() {
    use densemerge::palette;
    use densemerge::traffic::threshold::Mode;
    assert!(std::env::var_os("DISPLAY").is_some(), "no DISPLAY: run under xvfb-run");
    let dir = tempfile::tempdir().expect("dir");
    let shots = dir.path().join("shots");
    let scenario = common::root().join("scenarios/gap-2.4.toml");
    let run = |gui: bool, out: &std::path::Path| {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_densemerge"));
        cmd.arg("run").arg(&scenario).args(["--seed", "3", "--out"]).arg(out);
        if gui {
            cmd.args([
                "--gui",
                "--gui-close",
                "--gui-delay",
                "0",
                "--gui-screenshot-every",
                "20",
                "--gui-screenshots",
            ])
            .arg(&shots);
        }
        assert!(cmd.status().expect("runs").success(), "gui = {gui}");
        row_without_wall(out)
    };
    let headless = run(false, &dir.path().join("headless.csv"));
    let shown = run(true, &dir.path().join("gui.csv"));
    assert_eq!(headless, shown, "the viewer changes nothing");
    let mut frames: Vec<_> = std::fs::read_dir(&shots)
        .expect("screenshots")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    frames.sort();
    assert!(frames.len() >= 5, "{} screenshots", frames.len());
    let modes = [Mode::Ignore, Mode::Block, Mode::Yield].map(palette::mode);
    let mut rear_seen = 0;
    for (i, f) in frames.iter().enumerate() {
        let img = image::open(f).expect("png").to_rgba8();
        // The first frame may be rendered before sumo-gui has turned its view to
        // the ego (seen once, on a machine loaded by a batch): tracking is judged
        // from the second frame on.
        assert!(
            i == 0 || count_colour(&img, palette::EGO, 0.4) > 50,
            "{}: the ego's colour near the centre (the view tracks it)",
            f.display()
        );
        rear_seen += usize::from(modes.iter().any(|&m| count_colour(&img, m, 1.0) > 50));
    }
    assert!(rear_seen > 0, "a rear car in its mode's colour in some frame");
}
