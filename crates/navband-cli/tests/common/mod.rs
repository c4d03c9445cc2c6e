//! Helpers shared by the CLI test binaries: run the `navband` binary, check a refusal.
#![allow(dead_code)]

use std::process::{Command, Output};

/// Runs the `navband` binary with `args` in the crate folder.
pub fn navband(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_navband"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run navband")
}

/// Exit 2, no panic, and stderr names `needle`.
pub fn refused(o: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "stderr: {err}");
    assert!(err.contains(needle), "stderr `{err}` lacks `{needle}`");
    assert!(!err.contains("panicked"), "{err}");
}

/// Debian's chromium (`$NAVBAND_CHROMIUM` elsewhere); under CI it must be there, else the
/// caller skips with a note.
pub fn chromium() -> Option<std::path::PathBuf> {
    let p = std::env::var_os("NAVBAND_CHROMIUM")
        .map(std::path::PathBuf::from)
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

/// Headless Chromium's common flags, with a fresh profile in `dir` (no network at all).
fn chromium_args(dir: &std::path::Path) -> Vec<String> {
    [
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
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([format!("--user-data-dir={}", dir.join("chromium-profile").display())])
    .collect()
}

/// Loads `page#selftest` and returns what its self-test wrote into `<pre id="selftest">`, and
/// Chromium's console log.
pub fn selftest(chrome: &std::path::Path, page: &std::path::Path) -> (serde_json::Value, String) {
    let dir = page.parent().unwrap();
    let o = Command::new(chrome)
        .args(chromium_args(dir))
        .args(["--dump-dom".to_string(), format!("file://{}#selftest", page.display())])
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&o.stdout);
    let log = String::from_utf8_lossy(&o.stderr).to_string();
    let start = dom
        .find("<pre id=\"selftest\">")
        .expect("the page has its self-test output")
        + 19;
    let end = start + dom[start..].find("</pre>").unwrap();
    let v = serde_json::from_str(&dom[start..end]).unwrap_or_else(|e| {
        panic!(
            "self-test output is not JSON ({e}): {:?}\nchromium: {log}",
            &dom[start..end]
        )
    });
    (v, log)
}

/// A screenshot of `url` (a `file://` page with its fragment) into `png`, 1200 x 900.
pub fn screenshot(chrome: &std::path::Path, url: &str, png: &std::path::Path) {
    std::fs::create_dir_all(png.parent().unwrap()).unwrap();
    // A profile of its own per screenshot: tests of one binary run in parallel, and two
    // Chromiums on one profile refuse to start.
    let stem = png
        .file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().to_string());
    let profile =
        std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("navband-shot-{}-{stem}", std::process::id()));
    let o = Command::new(chrome)
        .args(chromium_args(&profile))
        .args([
            "--window-size=1200,900".to_string(),
            "--hide-scrollbars".to_string(),
            format!("--screenshot={}", png.display()),
            url.to_string(),
        ])
        .output()
        .unwrap();
    assert!(
        png.exists(),
        "no screenshot of {url}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// No console error in Chromium's log.
pub fn no_console_errors(log: &str) {
    for line in log.lines().filter(|l| l.contains("CONSOLE")) {
        assert!(
            !line.contains("Uncaught") && !line.to_lowercase().contains("error"),
            "console error: {line}"
        );
    }
}
