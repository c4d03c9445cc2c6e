//! `navband batch`: seeded random scenarios (or every scenario file of a folder) closed-loop in
//! parallel, a summary, and each failing scenario written as a file `navband run` replays.

use crate::Outcome;
use anyhow::Context;
use navband::sim::batch::{self, Job};
use std::io::IsTerminal;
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
    /// Seed of the random scenarios.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Generator of the random scenarios: `mixed` (navband::sim::random) or `patterns`
    /// (streams, head-on, overtaking, random walkers, bouncers: navband::sim::patterns).
    #[arg(long, default_value = "mixed", value_parser = ["mixed", "patterns"])]
    generator: String,
    /// Override every scenario's perception: ground_truth, centroids (noisy centroids through
    /// the Kalman tracker) or costmap (a costmap scan through extraction and tracking).
    #[arg(long, value_parser = ["ground_truth", "centroids", "costmap"])]
    perception: Option<String>,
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
    /// Override every scenario's compute deadline per cycle (ms) (a long one makes runs
    /// reproducible on a loaded machine).
    #[arg(long)]
    deadline_ms: Option<f64>,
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
    if let Some(p) = &a.perception {
        batch::set_perception(
            &mut jobs,
            p.parse().map_err(anyhow::Error::msg).context("--perception")?,
        );
    }
    if let Some(d) = a.deadline_ms {
        batch::set_deadline(&mut jobs, d).context("--deadline-ms")?;
    }
    let bar = if std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new(jobs.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, eta {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let metrics = batch::run_all(&jobs, a.jobs, &|| bar.inc(1));
    bar.finish_and_clear();
    let summary = batch::summarize(&metrics);
    batch::write_outputs(&a.out, &jobs, &metrics, a.keep_all)?;
    if a.json {
        outln!("{}", serde_json::to_string(&summary)?);
    } else {
        outln!(
            "{} runs: {} reached the goal, {} collisions, {} safe stops; cycle p99 {:.2} ms, {} deadline misses, {} deadline stops; failed: {}",
            summary.runs,
            summary.reached_goal,
            summary.collisions,
            summary.safe_stops,
            summary.cycle_ms_p99,
            summary.deadline_misses,
            summary.deadline_stops,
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
