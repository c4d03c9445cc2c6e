//! `navband run`: one scenario closed-loop, its metrics, log, figures and replay.

use crate::Outcome;
use navband::scenario::file::Scenario;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `navband run`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario file (TOML).
    scenario: PathBuf,
    /// Output folder (metrics.json, log.csv, run.svg, timeseries.svg, xyt.svg, replay.html).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also print metrics.json.
    #[arg(long)]
    json: bool,
    /// Override the scenario's compute deadline per cycle (ms) (a long one makes the run
    /// reproducible on a loaded machine or under a profiler).
    #[arg(long)]
    deadline_ms: Option<f64>,
}

/// Runs the subcommand; exit code 1 when the goal is not reached or a collision happened.
pub fn run(a: Args) -> Outcome {
    let mut sc = Scenario::load(&a.scenario)?;
    if let Some(d) = a.deadline_ms {
        anyhow::ensure!(
            d.is_finite() && d > 0.0,
            "--deadline-ms: expected a positive number of milliseconds"
        );
        sc.sim.deadline_ms = d;
    }
    let cm = sc.costmap(&a.scenario)?;
    let log = navband::sim::run(&sc, cm.as_ref()).map_err(|e| anyhow::anyhow!("{}: {e}", a.scenario.display()))?;
    let out = a
        .out
        .unwrap_or_else(|| PathBuf::from("navband-out").join(navband::fsio::safe_file_name(&sc.name)));
    navband::report::run_report::write_run(
        &out,
        &log,
        cm.as_ref(),
        sc.vehicle.footprint.bounding_radius(),
        sc.planner.obstacles.min_obstacle_dist,
    )?;
    let m = &log.metrics;
    if a.json {
        outln!("{}", serde_json::to_string(m)?);
    } else {
        outln!(
            "{}: {} — {}; min clearance {:.3} m, path {:.2} m, {} cycles (median {:.2} ms), {} deadline misses, {} deadline stops, {} safe stops",
            m.scenario,
            m.outcome,
            m.reason,
            m.min_clearance_m,
            m.path_length_m,
            m.cycles,
            m.cycle_ms.median,
            m.deadline_misses,
            m.deadline_stops,
            m.safe_stops
        );
        if let Some(w) = m.load_warning(sc.sim.deadline_ms) {
            eprintln!("navband: warning: {w}");
        }
        outln!("open {}", out.join("replay.html").display());
    }
    Ok(if m.reached_goal && !m.collision {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
