//! Writes a ROS map at the map-cells limit — an 8192 x 8192 8-bit PNG at 0.05 m (409.6 m
//! square) with a lattice of wall blocks — and its YAML, to measure what planning on the largest
//! map navband accepts costs:
//!
//! `cargo run --release -p navband --example big_map -- OUT_DIR`, then
//! `/usr/bin/time -v target/release/navband plan --map OUT_DIR/big.yaml --start 1,1 --goal 400,400`
//! (the README's resident-memory figure).

use std::path::PathBuf;
use std::process::ExitCode;

/// Side of the map (pixels): 8192² = 2^26, the map-cells limit.
const SIDE: u32 = 8192;

fn main() -> ExitCode {
    let Some(out) = std::env::args().nth(1).map(PathBuf::from) else {
        eprintln!("usage: big_map OUT_DIR");
        return ExitCode::from(2);
    };
    // Free (254) with 4 m blocks every 20 m, leaving 16 m streets (map_server: 0 is occupied).
    let img = image::GrayImage::from_fn(SIDE, SIDE, |x, y| {
        let block = |v: u32| (v % 400) >= 160 && (v % 400) < 240;
        image::Luma([if block(x) && block(y) { 0 } else { 254 }])
    });
    let png = out.join("big.png");
    let yaml = "image: big.png\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let written = std::fs::create_dir_all(&out)
        .map_err(|e| e.to_string())
        .and_then(|()| img.save(&png).map_err(|e| e.to_string()))
        .and_then(|()| std::fs::write(out.join("big.yaml"), yaml).map_err(|e| e.to_string()));
    match written {
        Ok(()) => {
            println!("wrote {} and big.yaml ({SIDE} x {SIDE} cells, 0.05 m)", png.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{}: {e}", out.display());
            ExitCode::from(2)
        }
    }
}
