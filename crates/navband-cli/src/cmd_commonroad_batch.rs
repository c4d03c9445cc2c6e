//! `navband commonroad-batch`: every CommonRoad scenario of a folder driven, one row per file.

use crate::Outcome;
use navband::report::commonroad_report::{run_batch, scenario_files};
use navband::scenario::commonroad::vehicle;
use navband::sim::commonroad::{CrOptions, CrPrediction};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `navband commonroad-batch`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The folder of scenarios (`*.xml`, files starting with `sol_` skipped).
    dir: PathBuf,
    /// CommonRoad vehicle type: 1 FORD_ESCORT, 2 BMW_320i, 3 VW_VANAGON.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(1..=3))]
    vehicle: u8,
    /// How the others are predicted: recorded, cv or ca (see `navband commonroad --help`).
    #[arg(long, default_value = "recorded", value_parser = CrPrediction::named)]
    prediction: CrPrediction,
    /// teb's global_plan_viapoint_sep along the lane route (m): via-points every that many metres
    /// pull the band toward the lane centre (each weight_viapoint 1); 0 or less: none (default).
    #[arg(long, default_value_t = -0.1, allow_negative_numbers = true)]
    viapoint_sep: f64,
    /// Files driven at once (0: one per core).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// Output folder: the solutions, a figure per file and batch.json.
    #[arg(long, default_value = "navband-out/commonroad-batch")]
    out: PathBuf,
    /// Print the rows as JSON: {"files", "solved", "rows": [{"file", "scenario", "status", "reason", ...}]}.
    #[arg(long)]
    json: bool,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Outcome {
    let files = scenario_files(&a.dir).ok_or_else(|| anyhow::anyhow!("{}: cannot read the folder", a.dir.display()))?;
    if files.is_empty() {
        anyhow::bail!("{}: no CommonRoad scenario (*.xml) in the folder", a.dir.display());
    }
    navband::sim::batch::check_threads(a.jobs)?;
    let v = vehicle::vehicle(a.vehicle).ok_or_else(|| anyhow::anyhow!("--vehicle: 1, 2 or 3"))?;
    let bar = crate::cli_progress::bar(files.len() as u64, "{bar:40} {pos}/{len} scenarios, {elapsed} elapsed");
    crate::cmd_commonroad::check_viapoint_sep(a.viapoint_sep)?;
    let opts = CrOptions {
        viapoint_sep: a.viapoint_sep,
        ..CrOptions::new(v, a.prediction)
    };
    let rows = run_batch(&a.out, &files, &opts, a.jobs, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let solved = rows.iter().filter(|r| r.status == "solved").count();
    if a.json {
        let v = serde_json::json!({"files": rows.len(), "solved": solved, "rows": rows});
        outln!("{}", serde_json::to_string(&v)?);
    } else {
        for r in &rows {
            outln!(
                "{:<32} {:<12} {}",
                r.scenario,
                r.status,
                r.reason.as_deref().unwrap_or("")
            );
        }
        outln!(
            "{solved} of {} solved ({} prediction); rows: {}",
            rows.len(),
            a.prediction.name(),
            a.out.join("batch.json").display()
        );
    }
    Ok(if solved == rows.len() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
