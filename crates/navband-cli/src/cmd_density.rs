//! `navband density`: the paper's trajectory density measured — the same scenario planned with
//! and without it.

use crate::Outcome;
use navband::eval::density::{compare, DensityStats, BEND_CURVATURE};
use navband::scenario::file::Scenario;
use serde_json::json;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `navband density`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario file (TOML), e.g. scenarios/paper-fig2.toml.
    scenario: PathBuf,
    /// Warm-started cycles per run.
    #[arg(long, default_value_t = 10)]
    cycles: usize,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Outcome {
    let sc = Scenario::load(&a.scenario)?;
    let rows: Vec<(bool, &str, DensityStats)> = compare(&sc, &a.scenario, a.cycles)?
        .into_iter()
        .map(|r| (r.trajectory_density, r.status, r.stats))
        .collect();
    if a.json {
        let v: Vec<_> = rows
            .iter()
            .map(|(d, st, s)| json!({"trajectory_density": d, "status": st, "stats": s}))
            .collect();
        outln!(
            "{}",
            json!({"scenario": sc.name, "bend_curvature": BEND_CURVATURE, "runs": v})
        );
    } else {
        outln!(
            "{}: bends are intervals of curvature above {BEND_CURVATURE} 1/m",
            sc.name
        );
        outln!(
            "{:<8} {:>10} {:>6} {:>11} {:>13} {:>15} {:>17}",
            "density",
            "status",
            "poses",
            "duration_s",
            "bend_length_m",
            "bend_poses_per_m",
            "straight_poses_per_m"
        );
        for (d, st, s) in &rows {
            outln!(
                "{:<8} {:>10} {:>6} {:>11.2} {:>13.2} {:>15.2} {:>17.2}",
                if *d { "on" } else { "off" },
                st,
                s.poses,
                s.duration_s,
                s.bend_length_m,
                s.bend_poses_per_m,
                s.straight_poses_per_m
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
