//! The replay page in headless Chromium (Debian's `chromium`, installed by .ci/run): the page's
//! self-test steps the time slider and reads back what it drew at the vehicle; no console errors.

use std::path::{Path, PathBuf};
use std::process::Command;

fn chromium() -> Option<PathBuf> {
    let p = std::env::var_os("NAVBAND_CHROMIUM")
        .map(PathBuf::from)
        .unwrap_or_else(|| "/usr/bin/chromium".into());
    if p.exists() {
        return Some(p);
    }
    assert!(
        std::env::var("CI").as_deref() != Ok("true"),
        "chromium missing under CI: .ci/run installs Debian's chromium"
    );
    eprintln!("skipping: no chromium at {} (set NAVBAND_CHROMIUM)", p.display());
    None
}

#[test]
fn the_replay_plays_in_headless_chromium() {
    let Some(chrome) = chromium() else { return };
    let d = std::env::temp_dir().join(format!("navband-replay-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let sc = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-all.toml");
    let o = Command::new(env!("CARGO_BIN_EXE_navband"))
        .args(["run", sc.to_str().unwrap(), "--out", d.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let page = d.join("replay.html");
    let profile = d.join("chromium-profile");
    let o = Command::new(chrome)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=5000",
            &format!("--user-data-dir={}", profile.display()),
            "--dump-dom",
            &format!("file://{}#selftest", page.display()),
        ])
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&o.stdout);
    let log = String::from_utf8_lossy(&o.stderr);
    let start = dom
        .find("<pre id=\"selftest\">")
        .expect("the page has its self-test output")
        + 19;
    let end = start + dom[start..].find("</pre>").unwrap();
    let result: serde_json::Value = serde_json::from_str(&dom[start..end]).unwrap_or_else(|e| {
        panic!(
            "self-test output is not JSON ({e}): {:?}\nchromium: {log}",
            &dom[start..end]
        )
    });
    let frames = result["frames"].as_u64().unwrap();
    assert!(frames > 100, "{frames} frames for a ~21 s run at 10 Hz");
    let steps = result["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 3);
    for s in steps {
        // The slider moved to where it was set, the time label follows, and the footprint is
        // drawn in the vehicle's green (#1a9641) at the vehicle's position.
        assert_eq!(s["slider"], s["i"]);
        assert!(s["label"].as_str().unwrap().starts_with("t = "), "{s}");
        let rgb: Vec<u64> = s["vehicle_rgb"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_u64().unwrap())
            .collect();
        assert_eq!(rgb, vec![26, 150, 65], "{s}");
    }
    assert_ne!(steps[0]["label"], steps[2]["label"]);
    for line in log.lines().filter(|l| l.contains("CONSOLE")) {
        assert!(
            !line.contains("Uncaught") && !line.to_lowercase().contains("error"),
            "console error: {line}"
        );
    }
}
