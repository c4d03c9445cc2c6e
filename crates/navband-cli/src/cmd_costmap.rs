//! `navband costmap`: build a map's costmap and write it for inspection.

use crate::cli_map::{self, CostmapArgs};
use crate::Outcome;
use anyhow::bail;
use navband::map::export;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `navband costmap`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The map (ROS YAML, MovingAI .map, PGM or PNG).
    #[arg(long)]
    map: PathBuf,
    /// Output file: `.png` (display colours) or `.pgm` (raw cost bytes).
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    costmap: CostmapArgs,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Outcome {
    let m = cli_map::load(&a.map, &a.costmap)?;
    let bytes = match a.out.extension().and_then(|e| e.to_str()) {
        Some("png") => export::png(&export::costmap_rgb(&m.costmap)),
        Some("pgm") => export::costmap_pgm(&m.costmap),
        _ => bail!("--out {}: expected a file ending in .png or .pgm", a.out.display()),
    };
    cli_map::write_out(&a.out, &bytes)?;
    outln!("wrote {}", a.out.display());
    Ok(ExitCode::SUCCESS)
}
