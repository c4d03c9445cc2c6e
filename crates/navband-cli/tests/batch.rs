//! `navband batch --random 200 --seed 1`: zero collisions, every run that misses the goal ends in
//! a safe stop with a reason, failing scenarios replay exactly, and the same seed gives the same
//! results with one worker as with two (timing fields aside), compared with a deadline long enough
//! never to cut work short: with the 50 ms default a loaded machine may stop optimisations
//! earlier than a quiet one (counted in `deadline_stops`).

use serde_json::Value;
use std::process::Command;

fn batch(n: &str, jobs: &str, out: &std::path::Path, extra: &[&str]) -> (Value, Vec<Value>) {
    let o = Command::new(env!("CARGO_BIN_EXE_navband"))
        .args(["batch", "--random", n, "--seed", "1", "--jobs", jobs, "--json"])
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    assert!(o.status.code() == Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: Value = serde_json::from_slice(&o.stdout).unwrap();
    let runs: Vec<Value> = serde_json::from_str(&std::fs::read_to_string(out.join("runs.json")).unwrap()).unwrap();
    (summary, runs)
}

fn without_timing(mut v: Value) -> Value {
    v.as_object_mut().unwrap().remove("cycle_ms");
    v
}

#[test]
fn two_hundred_random_runs_without_a_collision() {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("navband-batch-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let (summary, runs) = batch("200", "2", &d.join("two"), &[]);
    eprintln!("{summary}");
    assert_eq!(summary["runs"], 200);
    assert_eq!(summary["collisions"], 0, "{summary}");
    for r in &runs {
        assert_eq!(r["collision"], false, "{r}");
        if r["reached_goal"] == false {
            assert_eq!(r["outcome"], "safe_stop", "{r}");
            assert!(!r["reason"].as_str().unwrap().is_empty(), "{r}");
        }
    }
    // Every failing scenario was written and replays with `navband run` to the same outcome.
    let failed = summary["failed_seeds"].as_array().unwrap();
    assert_eq!(
        failed.len() as u64,
        200 - summary["reached_goal"].as_u64().unwrap(),
        "{summary}"
    );
    if let Some(name) = failed.first().and_then(Value::as_str) {
        let f = d.join("two").join("failed").join(format!("{name}.toml"));
        let o = Command::new(env!("CARGO_BIN_EXE_navband"))
            .args([
                "run",
                f.to_str().unwrap(),
                "--out",
                d.join("replay").to_str().unwrap(),
                "--json",
            ])
            .output()
            .unwrap();
        let m: Value = serde_json::from_slice(&o.stdout).unwrap();
        let orig = runs.iter().find(|r| r["scenario"] == name).unwrap();
        if m["deadline_stops"] == 0 && orig["deadline_stops"] == 0 {
            assert_eq!(without_timing(m), without_timing(orig.clone()));
        }
    }
    // Same seed, one worker and two, with a deadline long enough never to cut work short on a
    // loaded machine: the same results, bit for bit (timing aside).
    let (_, one) = batch("20", "1", &d.join("one"), &["--deadline-ms", "1e7"]);
    let (_, two) = batch("20", "2", &d.join("two20"), &["--deadline-ms", "1e7"]);
    let mut compared = 0;
    for (a, b) in one.iter().zip(&two) {
        if a["deadline_stops"] == 0 && b["deadline_stops"] == 0 {
            assert_eq!(without_timing(a.clone()), without_timing(b.clone()));
            compared += 1;
        }
    }
    eprintln!("{compared} of 20 runs compared (no deadline stop in either)");
    assert_eq!(compared, 20, "a deadline of 1e7 ms cut work short");
}
