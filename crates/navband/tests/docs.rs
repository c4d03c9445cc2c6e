//! The docs are true: every generated block of docs/*.md (and README.md) is what the code gives
//! now. After a change that moves a figure: `NAVBAND_REGENERATE_DOCS=1 cargo test --release -p
//! navband --test docs` rewrites the blocks; review the diff like any other.

use navband::report::doc_tables::refresh;
use std::path::PathBuf;

#[test]
fn generated_doc_tables_match_the_code() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut pages: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    pages.push(root.join("README.md"));
    pages.sort();
    let regenerate = std::env::var("NAVBAND_REGENERATE_DOCS").is_ok_and(|v| v == "1");
    let mut stale = Vec::new();
    let mut blocks = 0;
    for p in &pages {
        let text = std::fs::read_to_string(p).unwrap();
        blocks += text.matches("<!-- generated: ").count();
        let fresh = refresh(&text, &root).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        if fresh != text {
            if regenerate {
                std::fs::write(p, &fresh).unwrap();
            } else {
                stale.push(format!("{}:\n{fresh}", p.display()));
            }
        }
    }
    assert!(blocks >= 2, "the generated blocks are gone from the docs");
    assert!(
        stale.is_empty(),
        "docs differ from what the code gives (NAVBAND_REGENERATE_DOCS=1 cargo test --release -p navband --test docs rewrites them):\n{}",
        stale.join("\n")
    );
}
