//! The main job's ROS 2 row: the navband-ros2 node (in a thread here) driven over DDS by the
//! Cyclone DDS peer on loopback through the paper-all scenario (skipped with a note when the
//! peer's Python is not there).

use crate::cli_map::write_out;
use navband::report::index::Entry;
use navband_ros2::check::{self, NodeUnderCheck, WireCheck};
use navband_ros2::params::Config;
use std::path::{Path, PathBuf};

/// A Python that imports cyclonedds: $NAVBAND_PYTHON, else `.venv/bin/python`.
fn peer_python() -> Option<PathBuf> {
    let p = std::env::var_os("NAVBAND_PYTHON").map_or_else(|| PathBuf::from(".venv/bin/python"), PathBuf::from);
    let ok = std::process::Command::new(&p)
        .args(["-c", "import cyclonedds"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    ok.then_some(p)
}

/// Runs the check and prints its row; the report goes to `out/ros2/wire.json`.
pub fn ros2_section(out: &Path) -> anyhow::Result<Vec<Entry>> {
    outln!();
    outln!("ROS 2: navband-ros2 (RustDDS) driven by Eclipse Cyclone DDS on loopback, paper-all (the peer integrates /cmd_vel as a unicycle)");
    let peer = PathBuf::from("tests/reference/ros2_peer.py");
    let params = Path::new("scenarios/ros2/wire-check.yaml");
    if !peer.exists() || !params.exists() {
        outln!("skipped: needs tests/reference/ros2_peer.py and scenarios/ros2/ (run from the repository root)");
        return Ok(Vec::new());
    }
    // The node runs in a thread of this process, as the navband-ros2 binary runs it.
    let mut cfg = Config::default();
    cfg.apply_yaml(&params.display().to_string(), &std::fs::read_to_string(params)?)?;
    cfg.check()?;
    let Some(python) = peer_python() else {
        outln!("skipped: no Python with cyclonedds (.venv/bin/python or $NAVBAND_PYTHON; .ci/run makes the venv)");
        return Ok(Vec::new());
    };
    eprintln!("navband: ros2 wire check (about 25 s)");
    let c = WireCheck {
        node: NodeUnderCheck::InProcess(Box::new(cfg)),
        python,
        peer,
        scenario: PathBuf::from("scenarios/paper-all.toml"),
        domain_id: 150 + (std::process::id() % 50) as u16,
        peer_args: Vec::new(),
        limit_s: 60.0,
    };
    let r = match check::run(&c) {
        Ok(r) => r,
        Err(e) => {
            outln!("failed: {e}");
            return Ok(Vec::new());
        }
    };
    let dir = out.join("ros2");
    std::fs::create_dir_all(&dir)?;
    write_out(&dir.join("wire.json"), serde_json::to_string_pretty(&r)?.as_bytes())?;
    let f = |v: &serde_json::Value| v.as_f64().map_or("-".to_string(), |x| format!("{x:.2}"));
    let leg = &r["legs"][0];
    let summary = format!(
        "reached {}, collision {}, {} s, min clearance {} m, odom -> cmd_vel round trip median {} / p99 {} ms over {} cycles (planning {} / {} ms), /plan {} and /local_plan {} messages",
        r["reached"],
        r["collision"],
        f(&leg["time_s"]),
        f(&r["min_clearance_m"]),
        f(&r["latency_ms"]["median"]),
        f(&r["latency_ms"]["p99"]),
        r["latency_ms"]["cycles"],
        f(&r["compute_ms"]["median"]),
        f(&r["compute_ms"]["p99"]),
        r["counts"]["plan"],
        r["counts"]["local_plan"],
    );
    outln!("{summary}");
    Ok(vec![Entry {
        title: "paper-all over DDS".into(),
        summary,
        links: vec![("wire.json".into(), "ros2/wire.json".into())],
    }])
}
