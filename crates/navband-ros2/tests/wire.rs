//! navband-ros2 against another DDS implementation on the wire: Eclipse Cyclone DDS (PyPI
//! `cyclonedds`) plays the robot (a unicycle integrating /cmd_vel) and its world on loopback.

use navband_ros2::check::{self, NodeUnderCheck, WireCheck};
use std::path::PathBuf;
use std::sync::Mutex;

/// One check at a time: two would share the two cores and each other's timing.
static WIRE: Mutex<()> = Mutex::new(());

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The venv's Python with cyclonedds ($NAVBAND_PYTHON, else .venv/bin/python); in CI it must be
/// there, elsewhere the test is skipped with a note.
fn python() -> Option<PathBuf> {
    let p = std::env::var_os("NAVBAND_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join(".venv/bin/python"));
    let ok = p.exists()
        && std::process::Command::new(&p)
            .args(["-c", "import cyclonedds"])
            .status()
            .is_ok_and(|s| s.success());
    if ok {
        return Some(p);
    }
    assert!(
        std::env::var("CI").map_or(true, |v| v != "true"),
        "CI must provide a Python with cyclonedds at {}",
        p.display()
    );
    eprintln!(
        "skipped: no Python with cyclonedds at {} (run .ci/run or set NAVBAND_PYTHON)",
        p.display()
    );
    None
}

fn wire(py: PathBuf, params: &str, domain_offset: u16, peer_args: &[&str], limit_s: f64) -> serde_json::Value {
    let _one = WIRE.lock().unwrap_or_else(|e| e.into_inner());
    let c = WireCheck {
        node: NodeUnderCheck::Binary(
            PathBuf::from(env!("CARGO_BIN_EXE_navband-ros2")),
            vec![root().join(params)],
        ),
        python: py,
        peer: root().join("tests/reference/ros2_peer.py"),
        scenario: root().join("scenarios/paper-all.toml"),
        // A domain of this process's own, so parallel runs on one machine do not meet.
        domain_id: 20 + domain_offset + (std::process::id() % 50) as u16 * 4,
        peer_args: peer_args.iter().map(|s| s.to_string()).collect(),
        limit_s,
    };
    let r = check::run(&c).unwrap_or_else(|e| panic!("{e}"));
    eprintln!("{}", serde_json::to_string(&r).unwrap_or_default());
    r
}

fn assert_drove(r: &serde_json::Value, min_clearance: f64) {
    assert_eq!(r["reached"], true, "{r}");
    assert_eq!(r["collision"], false, "{r}");
    let c = r["min_clearance_m"].as_f64().unwrap_or(0.0);
    assert!(c >= min_clearance, "clearance {c} m below {min_clearance} m: {r}");
    assert!(r["counts"]["plan"].as_u64() >= Some(1), "no /plan: {r}");
    assert!(
        r["counts"]["local_plan"].as_u64() >= Some(100),
        "too few /local_plan: {r}"
    );
    assert!(
        r["latency_ms"]["cycles"].as_u64() >= Some(100),
        "too few answered cycles: {r}"
    );
}

#[test]
fn paper_all_over_cyclone_dds_reaches_the_goal_every_leg() {
    let Some(py) = python() else { return };
    // Legs until 1000 odometry messages were answered: the round trip's median and p99.
    let r = wire(py, "scenarios/ros2/wire-check.yaml", 0, &["--min-cycles", "1000"], 90.0);
    // min_obstacle_dist is 0.5 m: the robot keeps most of it at every step of every leg.
    assert_drove(&r, 0.4);
    assert!(r["latency_ms"]["cycles"].as_u64() >= Some(1000), "{r}");
    assert!(r["legs"].as_array().is_some_and(|l| l.len() >= 2), "{r}");
}

#[test]
fn paper_all_with_obstacles_from_scan_through_the_tracker_is_driven_safely() {
    let Some(py) = python() else { return };
    // Each obstacle a 0.2 m circle the laser sees; navband extracts and tracks them itself.
    let r = wire(
        py,
        "scenarios/ros2/wire-check-scan.yaml",
        1,
        &["--scan-radius", "0.2"],
        90.0,
    );
    assert_eq!(r["collision"], false, "{r}");
    let c = r["min_clearance_m"].as_f64().unwrap_or(0.0);
    assert!(c >= 0.2, "clearance {c} m: {r}");
    assert!(r["counts"]["plan"].as_u64() >= Some(1), "no /plan: {r}");
    assert!(
        r["counts"]["local_plan"].as_u64() >= Some(100),
        "too few /local_plan: {r}"
    );
    // It reaches the goal, or (an open problem, docs/ros2.md: about one run in three here) the
    // Navigator gives up beside tracked obstacles and says why; it never just stops silently.
    if r["reached"] != true {
        let last = &r["legs"][0]["last_mode"];
        assert_eq!(last["mode"], "safe_stop", "{r}");
        assert!(last["kind"].is_string(), "a stop without a reason: {r}");
    }
}

#[test]
fn hostile_input_is_refused_with_reasons_and_the_robot_held_still() {
    let Some(py) = python() else { return };
    let r = wire(py, "scenarios/ros2/wire-check.yaml", 2, &["--hostile"], 30.0);
    let s = &r["steps"];
    let reason = |step: &str| s[step]["last_rejection"]["reason"].as_str().unwrap_or("").to_string();
    assert!(
        reason("map_short_data").contains("data: expected width x height"),
        "{r}"
    );
    assert_eq!(s["map_good"]["state"]["kind"], "waiting_for_odometry", "{r}");
    // Nav2's speed limit: 150% refused by name, 0.1 m/s taken.
    assert!(
        reason("speed_limit_bad").contains("speed_limit: expected a percentage"),
        "{r}"
    );
    assert!(s["speed_limit_bad"]["speed_limit_mps"].is_null(), "{r}");
    assert_eq!(s["speed_limit_good"]["speed_limit_mps"], 0.1, "{r}");
    assert!(reason("odom_nan").contains("pose.pose.position.x"), "{r}");
    assert!(reason("odom_unknown_frame").contains("camera"), "{r}");
    assert!(s["odom_truncated"]["undecodable"].as_u64() >= Some(1), "{r}");
    assert!(reason("goal_off_map").contains("outside the map"), "{r}");
    assert!(s["goal_off_map"]["goal"].is_null(), "{r}");
    assert!(
        reason("obstacle_nan").contains("obstacles[0].polygon.points[0].x"),
        "{r}"
    );
    // A good goal with odometry gone stale: taken, and the robot held still saying why.
    let last = &s["goal_good_odometry_stale"];
    assert_eq!(last["state"]["kind"], "stale_odometry", "{r}");
    assert_eq!(last["cmd"], serde_json::json!([0.0, 0.0]), "{r}");
}

#[test]
fn bad_parameters_exit_2_naming_file_and_key() {
    let dir =
        std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("navband-ros2-params-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("bad.yaml");
    std::fs::write(
        &f,
        "controller_server:\n  ros__parameters:\n    FollowPath:\n      max_vel_x: -1.0\n",
    )
    .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_navband-ros2"))
        .arg("--params-file")
        .arg(&f)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.yaml") && err.contains("max_vel_x"), "{err}");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_navband-ros2"))
        .args(["--params-file", "/nonexistent/p.yaml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/p.yaml"));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_navband-ros2"))
        .arg("--print-params")
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["node"]["cmd_vel_topic"], "/cmd_vel");
    assert_eq!(v["teb"]["max_vel_x"], 0.4);
}
