//! `navband batch`: seeded random scenarios (or every scenario file of a folder) closed-loop in
//! parallel, a summary, and each failing scenario written as a file `navband run` replays.

use crate::Outcome;
use anyhow::Context;
use navband::report::words::count;
use navband::sim::batch::{self, Job};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `navband batch`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A folder of scenario files (*.toml) to run, instead of --random.
    dir: Option<PathBuf>,
    /// Number of random scenarios (see `navband::sim::random` for the generator).
    #[arg(long)]
    random: Option<u64>,
    /// Seed of the random scenarios (each scenario's sensor seed follows from it).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Generator of the random scenarios: `mixed` (navband::sim::random) or `patterns`
    /// (streams, head-on, overtaking, random walkers, bouncers: navband::sim::patterns).
    #[arg(long, default_value = "mixed", value_parser = ["mixed", "patterns"])]
    generator: String,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// Output folder: summary.json, runs.json and failed/*.toml.
    #[arg(long, default_value = "navband-out/batch")]
    out: PathBuf,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
    /// Also write every scenario (not only the failing ones) into OUT/scenarios/.
    #[arg(long)]
    keep_all: bool,
    /// Applied to every scenario.
    #[command(flatten)]
    params: crate::cli_scenario::ParamFlags,
    /// Applied to every scenario.
    #[command(flatten)]
    sim: crate::cli_scenario::SimFlags,
}

/// Runs the subcommand; exit code 1 when a run collided or a scenario was rejected.
pub fn run(a: Args) -> Outcome {
    batch::check_threads(a.jobs).context("--jobs")?;
    let mut jobs: Vec<Job> = match (&a.dir, a.random) {
        (Some(dir), None) => batch::load_dir(dir)?,
        (None, Some(n)) => {
            let generator = a.generator.parse().map_err(anyhow::Error::msg).context("--generator")?;
            batch::generated_jobs(generator, a.seed, n).context("--random")?
        }
        _ => anyhow::bail!("give either a folder of scenarios or --random N"),
    };
    for (i, (sc, _)) in jobs.iter_mut().enumerate() {
        a.params.apply(sc, i == 0)?;
    }
    batch::apply_overrides(&mut jobs, &a.sim.overrides(None)?)?;
    let bar = crate::cli_progress::bar(
        jobs.len() as u64,
        "{bar:40} {pos}/{len} runs, {elapsed} elapsed, eta {eta}",
    );
    let metrics = batch::run_all(&jobs, a.jobs, &|| bar.inc(1));
    bar.finish_and_clear();
    let summary = batch::summarize(&metrics);
    batch::write_outputs(&a.out, &jobs, &metrics, a.keep_all)?;
    if a.json {
        outln!("{}", serde_json::to_string(&summary)?);
    } else {
        outln!(
            "{}: {} reached the goal, {}, {}; cycle p99 {:.2} ms, {}, {}; failed: {}",
            count(summary.runs, "run", "runs"),
            summary.reached_goal,
            count(summary.collisions, "collision", "collisions"),
            count(summary.safe_stops, "safe stop", "safe stops"),
            summary.cycle_ms_p99,
            count(summary.deadline_misses, "deadline miss", "deadline misses"),
            count(summary.deadline_stops, "deadline stop", "deadline stops"),
            summary.failed_list()
        );
        outln!("summary: {}", a.out.join("summary.json").display());
    }
    if summary.runs_cut_by_deadline > 0 {
        eprintln!(
            "navband: warning: the compute deadline cut {} of {} runs short ({} deadline stops): their \
             figures depend on this machine's load; --deadline-ms 1e9 gives the runs of the scenarios alone",
            summary.runs_cut_by_deadline, summary.runs, summary.deadline_stops
        );
    }
    let bad = metrics
        .iter()
        .any(|m| m.collision || m.outcome == navband::sim::Outcome::Rejected);
    Ok(if bad { ExitCode::from(1) } else { ExitCode::SUCCESS })
}
