//! `navband limits`: the resource limits in force, their defaults and how to set them.

use crate::Outcome;
use std::process::ExitCode;

/// Arguments of `navband limits`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// One JSON object per limit: name, value, default, env, about.
    #[arg(long)]
    json: bool,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Outcome {
    let rows = navband::limits::table();
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&rows)?);
        return Ok(ExitCode::SUCCESS);
    }
    outln!("{:<18} {:>12} {:>12}  what", "limit", "value", "default");
    for r in &rows {
        outln!("{:<18} {:>12} {:>12}  {}", r.name, r.value, r.default, r.about);
    }
    outln!("Set one for a command with `navband --limit NAME=VALUE COMMAND ...` (VALUE: 100000, 1e8, 64Mi) or the environment variable NAVBAND_LIMIT_<NAME> (NAVBAND_LIMIT_MAP_CELLS=1e8).");
    Ok(ExitCode::SUCCESS)
}
