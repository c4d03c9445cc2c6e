//! Helpers shared by the integration tests.

use std::path::PathBuf;

#[allow(dead_code)]
/// `../shared/data/<sub>` beside the project root, or None (with a message) when absent, so
/// that tests that need the real data skip cleanly.
pub fn shared_data(sub: &str) -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data")
        .join(sub);
    if p.exists() {
        Some(p)
    } else {
        eprintln!("skipped: {} not found", p.display());
        None
    }
}

/// A fresh temporary folder for one test.
#[allow(dead_code)]
pub fn temp_dir(name: &str) -> PathBuf {
    let d =
        std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("navband-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// The Python with the reference tools: `$NAVBAND_PYTHON`, else `.venv/bin/python` at the project
/// root (made by `.ci/run`). None (with a message) when absent, except under CI (`CI=true`),
/// where a missing venv is a failure.
#[allow(dead_code)]
pub fn python() -> Option<PathBuf> {
    python_in(".venv", "NAVBAND_PYTHON")
}

/// The Python with the official CommonRoad checker: `$NAVBAND_COMMONROAD_PYTHON`, else
/// `.venv-commonroad/bin/python` (its own venv: commonroad-io pins a protobuf ray cannot share);
/// as [`python`] when absent.
#[allow(dead_code)]
pub fn commonroad_python() -> Option<PathBuf> {
    python_in(".venv-commonroad", "NAVBAND_COMMONROAD_PYTHON")
}

fn python_in(venv: &str, var: &str) -> Option<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let p = std::env::var_os(var)
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join(venv).join("bin/python"));
    if p.exists() {
        return Some(p);
    }
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("CI must provide the Python venv at {}", p.display());
    }
    eprintln!("skipped: no Python venv at {} (run .ci/run or set {var})", p.display());
    None
}

/// Runs `tests/reference/<script>` with `input` on stdin and parses its JSON output.
#[allow(dead_code)]
pub fn run_reference(py: &std::path::Path, script: &str, input: &str) -> serde_json::Value {
    use std::io::Write;
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/reference")
        .join(script);
    let mut child = std::process::Command::new(py)
        .arg(path)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("start python");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(input.as_bytes())
        .expect("write");
    let out = child.wait_with_output().expect("python");
    assert!(out.status.success(), "{script} failed");
    // Solvers may print banners; the result is the last line.
    let text = String::from_utf8_lossy(&out.stdout);
    let last = text.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("");
    serde_json::from_str(last).expect("JSON from the reference script")
}
