//! `navband schema`: write the JSON Schema of scenario files, generated from the types.

use crate::cli_map::write_out;
use crate::Outcome;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `navband schema`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output file.
    #[arg(long, default_value = "docs/scenario.schema.json")]
    out: PathBuf,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Outcome {
    write_out(&a.out, navband::scenario::file::json_schema().as_bytes())?;
    outln!("wrote {}", a.out.display());
    Ok(ExitCode::SUCCESS)
}
