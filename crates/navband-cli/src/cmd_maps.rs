//! `navband maps`: write the built-in maps as ROS map_server files.

use crate::cli_map::write_out;
use crate::Outcome;
use navband::scenario::parking;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `navband maps`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Folder to write `parking.yaml` and `parking.pgm` into.
    #[arg(long, default_value = "scenarios/maps")]
    out: PathBuf,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Outcome {
    std::fs::create_dir_all(&a.out)?;
    write_out(&a.out.join("parking.pgm"), &parking::pgm_bytes())?;
    write_out(&a.out.join("parking.yaml"), parking::yaml_text().as_bytes())?;
    outln!("wrote {}/parking.yaml and parking.pgm", a.out.display());
    Ok(ExitCode::SUCCESS)
}
