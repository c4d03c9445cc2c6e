//! `navband run`: one scenario closed-loop, its metrics, log, figures and replay.

use crate::Outcome;
use navband::report::words::count;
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
    #[command(flatten)]
    params: crate::cli_scenario::ParamFlags,
    #[command(flatten)]
    sim: crate::cli_scenario::SimFlags,
    /// Override the sensor noise seed (sim.seed).
    #[arg(long)]
    seed: Option<u64>,
}

/// Runs the subcommand; exit code 1 when the goal is not reached or a collision happened.
pub fn run(a: Args) -> Outcome {
    let mut sc = Scenario::load(&a.scenario)?;
    a.params.apply(&mut sc, true)?;
    a.sim.overrides(a.seed)?.apply(&mut sc, &a.scenario)?;
    let cm = sc.costmap(&a.scenario)?;
    // Progress in simulated seconds on a terminal; nothing when stderr is piped.
    let bar = crate::cli_progress::bar(
        sc.sim.max_time_s.ceil() as u64,
        "{bar:40} {pos}/{len} s simulated, {elapsed} elapsed",
    );
    let log = navband::sim::run_observed(&sc, cm.as_ref(), &mut |t| bar.set_position(t as u64))
        .map_err(|e| anyhow::anyhow!("{}: {e}", a.scenario.display()))?;
    bar.finish_and_clear();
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
            "{}: {} — {}; min clearance {:.3} m, path {:.2} m, {} (median {:.2} ms), {}, {}, {}",
            m.scenario,
            m.outcome,
            m.reason,
            m.min_clearance_m,
            m.path_length_m,
            count(m.cycles, "cycle", "cycles"),
            m.cycle_ms.median,
            count(m.deadline_misses, "deadline miss", "deadline misses"),
            count(m.deadline_stops, "deadline stop", "deadline stops"),
            count(m.safe_stops, "safe stop", "safe stops")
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
