//! The replay page in headless Chromium (Debian's `chromium`, installed by .ci/run): the page's
//! self-test steps the time slider and reads back what it drew at the vehicle; no console errors.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

/// A colour the self-test read back, as [r, g, b].
fn rgb(v: &serde_json::Value) -> Vec<u64> {
    v.as_array().unwrap().iter().map(|c| c.as_u64().unwrap()).collect()
}

#[test]
fn the_replay_plays_in_headless_chromium() {
    let Some(chrome) = common::chromium() else { return };
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("navband-replay-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let sc = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-all.toml");
    let o = Command::new(env!("CARGO_BIN_EXE_navband"))
        .args(["run", sc.to_str().unwrap(), "--out", d.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let page = d.join("replay.html");
    let (result, log) = common::selftest(&chrome, &page);
    let frames = result["frames"].as_u64().unwrap();
    assert!(frames > 100, "{frames} frames for a ~21 s run at 10 Hz");
    let steps = result["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 3);
    for s in steps {
        // The slider moved to where it was set, the time label follows, and the footprint is
        // drawn in the vehicle's green (#1a9641) at the vehicle's position.
        assert_eq!(s["slider"], s["i"]);
        assert!(s["label"].as_str().unwrap().starts_with("t = "), "{s}");
        assert_eq!(rgb(&s["vehicle_rgb"]), vec![26, 150, 65], "{s}");
    }
    assert_ne!(steps[0]["label"], steps[2]["label"]);
    // The Navigator's mode in words below the canvas: following a class while driving.
    let mode = |k: usize| steps[k]["mode"].as_str().unwrap().to_string();
    assert!(mode(1).starts_with("Navigator: following class"), "{}", mode(1));
    // The last frame says how the run ended.
    assert!(
        mode(2).ends_with("end: reached (goal reached at 20.70 s)"),
        "{}",
        mode(2)
    );
    // The goal ring is drawn in its red (#d7191c, anti-aliased) on the xy_goal_tolerance circle.
    let ring = rgb(&result["goal_ring_rgb"]);
    assert!(ring[0] > 180 && ring[1] < 110 && ring[2] < 110, "{ring:?}");
    // Space plays and pauses, play at the end starts again, four playback speeds.
    let c = &result["controls"];
    assert_eq!(c["space_plays"], true, "{c}");
    assert_eq!(c["space_pauses"], true, "{c}");
    assert_eq!(c["restarts_at_end"], true, "{c}");
    assert_eq!(c["speeds"], 4, "{c}");
    // The wheel zooms about the cursor, a drag pans, follow centres the robot, fit restores.
    for k in ["zooms", "pans", "follows", "fits"] {
        assert_eq!(c[k], true, "{k}: {c}");
    }
    common::no_console_errors(&log);
    // Screenshots at the start, the middle and the end (docs/img/ keeps the committed ones:
    // NAVBAND_SCREENSHOTS=1 writes them there).
    let shots = screenshot_dir();
    for (name, at) in [("replay-start", 0.0), ("replay-middle", 0.5), ("replay-end", 1.0)] {
        common::screenshot(
            &chrome,
            &format!("file://{}#at={at}", page.display()),
            &shots.join(format!("{name}.png")),
        );
    }
}

#[test]
fn a_commonroad_drive_replays_with_the_cars_outlines() {
    let Some(chrome) = common::chromium() else { return };
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/commonroad");
    if !data.exists() {
        eprintln!("skipped: shared data commonroad not found");
        return;
    }
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("navband-cr-replay-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let page = d.join("us101.html");
    let sc = data.join("USA_US101-3_3_T-1.xml");
    let o = common::navband(&["commonroad", sc.to_str().unwrap(), "--replay", page.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (result, log) = common::selftest(&chrome, &page);
    // A frame per scenario step, from the initial state to the goal (step 30).
    assert_eq!(result["frames"], 31, "{result}");
    let steps = result["steps"].as_array().unwrap();
    for s in steps {
        assert_eq!(s["slider"], s["i"]);
        // Behind its centre, inside the ego's rectangle: the vehicle's green (or the safe
        // stop's orange), not the road's grey.
        let px = rgb(&s["vehicle_rgb"]);
        assert!(px == [26, 150, 65] || px == [253, 174, 97], "{s}");
    }
    let mode = |k: usize| steps[k]["mode"].as_str().unwrap().to_string();
    assert!(mode(1).starts_with("Navigator: following class"), "{}", mode(1));
    assert!(
        mode(2).ends_with("end: reached (reached the goal at step 30)"),
        "{}",
        mode(2)
    );
    common::no_console_errors(&log);
    common::screenshot(
        &chrome,
        &format!("file://{}#at=0.5", page.display()),
        &screenshot_dir().join("commonroad-replay.png"),
    );
}

/// Where the screenshots go: docs/img with NAVBAND_SCREENSHOTS=1, else the target folder.
fn screenshot_dir() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    if std::env::var("NAVBAND_SCREENSHOTS").is_ok_and(|v| v == "1") {
        root.join("docs/img")
    } else {
        root.join("target/screenshots")
    }
}
