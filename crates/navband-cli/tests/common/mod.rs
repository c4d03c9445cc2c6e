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
