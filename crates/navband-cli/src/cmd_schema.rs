//! `navband schema`: write the JSON Schema of scenario files, generated from the types.

use crate::cli_map::write_out;
use crate::Outcome;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `navband schema`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output file (the repository keeps it as docs/scenario.schema.json); without it the
    /// schema goes to stdout.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Outcome {
    let schema = navband::scenario::file::json_schema();
    match &a.out {
        Some(out) => {
            write_out(out, schema.as_bytes())?;
            outln!("wrote {}", out.display());
        }
        None => outln!("{}", schema.trim_end_matches('\n')),
    }
    Ok(ExitCode::SUCCESS)
}
