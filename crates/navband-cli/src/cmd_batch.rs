//! `navband batch`: seeded random scenarios (or every scenario file of a folder) closed-loop in
//! parallel, a summary, and each failing scenario written as a file `navband run` replays.

use crate::Outcome;
use anyhow::Context;
use navband::scenario::file::Scenario;
use navband::sim::batch::{run_all, summarize, Job};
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
    let jobs: Vec<Job> = match (&a.dir, a.random) {
        (Some(dir), None) => {
            let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
                .with_context(|| format!("{}: cannot read the folder", dir.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "toml"))
                .collect();
            files.sort();
            let mut out = Vec::new();
            for f in files {
                let text = std::fs::read_to_string(&f).with_context(|| format!("cannot read {}", f.display()))?;
                // Filter-experiment files (kf-*.toml) have another schema; skip them.
                if text
                    .lines()
                    .any(|l| l.trim_start().starts_with("[filter]") || l.trim_start().starts_with("[truth]"))
                {
                    continue;
                }
                let sc = Scenario::parse(&f, &text)?;
                let cm = sc.costmap(&f)?;
                out.push((sc, cm));
            }
            out
        }
        (None, Some(n)) => (0..n)
            .map(|i| (navband::sim::random::scenario(a.seed, i), None))
            .collect(),
        _ => anyhow::bail!("give either a folder of scenarios or --random N"),
    };
    let mut jobs = jobs;
    if let Some(d) = a.deadline_ms {
        anyhow::ensure!(
            d.is_finite() && d > 0.0,
            "--deadline-ms: expected a positive number of milliseconds"
        );
        for (sc, _) in &mut jobs {
            sc.sim.deadline_ms = d;
        }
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
    let metrics = run_all(&jobs, a.jobs, &|| bar.inc(1));
    bar.finish_and_clear();
    let summary = summarize(&metrics);
    std::fs::create_dir_all(a.out.join("failed")).with_context(|| format!("{}: cannot create", a.out.display()))?;
    navband::fsio::write_atomic(
        &a.out.join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    navband::fsio::write_atomic(
        &a.out.join("runs.json"),
        serde_json::to_string_pretty(&metrics)?.as_bytes(),
    )?;
    if a.keep_all {
        std::fs::create_dir_all(a.out.join("scenarios"))?;
    }
    for ((sc, _), m) in jobs.iter().zip(&metrics) {
        let failed = !m.reached_goal || m.collision;
        for (keep, sub) in [(failed, "failed"), (a.keep_all, "scenarios")] {
            if !keep {
                continue;
            }
            let f = a.out.join(sub).join(format!("{}.toml", sc.name));
            let mut text = format!("# {}: {} — {}\n", sc.name, m.outcome, m.reason);
            text += &toml::to_string(sc).context("cannot write the scenario as TOML")?;
            navband::fsio::write_atomic(&f, text.as_bytes())?;
        }
    }
    if a.json {
        println!("{}", serde_json::to_string(&summary)?);
    } else {
        println!(
            "{} runs: {} reached the goal, {} collisions, {} safe stops; cycle p99 {:.2} ms; failed: {}",
            summary.runs,
            summary.reached_goal,
            summary.collisions,
            summary.safe_stops,
            summary.cycle_ms_p99,
            if summary.failed_seeds.is_empty() {
                "none".to_string()
            } else {
                summary.failed_seeds.join(", ")
            }
        );
        println!("summary: {}", a.out.join("summary.json").display());
    }
    let bad = metrics
        .iter()
        .any(|m| m.collision || m.outcome == navband::sim::Outcome::Rejected);
    Ok(if bad { ExitCode::from(1) } else { ExitCode::SUCCESS })
}
