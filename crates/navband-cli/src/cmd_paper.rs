//! `navband paper`: the paper's motion-planning experiments (Table 2, Fig. 5) into a folder.

use crate::Outcome;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `navband paper`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder for table.md, table.json and the figures.
    #[arg(long, default_value = "navband-out/paper")]
    out: PathBuf,
    /// Warm-started planning cycles per scenario.
    #[arg(long, default_value_t = 200)]
    cycles: usize,
    /// Print the table as JSON instead of Markdown.
    #[arg(long)]
    json: bool,
}

/// Runs the subcommand; exit code 1 when a selected band is not feasible.
pub fn run(a: Args) -> Outcome {
    anyhow::ensure!(a.cycles >= 1, "--cycles: expected at least 1");
    let rows =
        navband::report::paper_report::write_report(&a.out, a.cycles, &mut |name| eprintln!("navband: paper: {name}"))?;
    if a.json {
        outln!("{}", serde_json::to_string(&rows)?);
    } else {
        print!("{}", navband::eval::paper::markdown(&rows));
        outln!("report: {}", a.out.join("table.md").display());
    }
    Ok(if rows.iter().all(|r| r.status == "ok") {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
