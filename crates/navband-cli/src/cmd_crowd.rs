//! `navband crowd`: a robot among the people of an ETH/UCY recording, over seeded start-goal
//! pairs, with each prediction variant side by side on the same pairs.

use crate::Outcome;
use anyhow::Context;
use navband::report::crowd_report::{run_crowd, CrowdSpec};
use navband::sim::crowd::Variant;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `navband crowd`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The recording (tab-separated `frame ped_id x y`, ETH/UCY format).
    file: PathBuf,
    /// Number of start-goal pairs.
    #[arg(long, default_value_t = 20)]
    pairs: u64,
    /// Seed of the pairs.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Variant to run (repeatable): acv, acv-inflated, paper-ca, frozen; all when absent.
    #[arg(long = "variant", value_parser = |s: &str| s.parse::<Variant>())]
    variants: Vec<Variant>,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// Compute deadline per planning cycle (ms); the default cannot bind on this machine, so the
    /// figures are the scenarios' own (50 is the real-time setting).
    #[arg(long, default_value_t = 1000.0)]
    deadline_ms: f64,
    /// Replay pages for the first N pairs of each variant (every failure gets one).
    #[arg(long, default_value_t = 2)]
    replays: usize,
    /// An interactive crowd: people give way to the robot by a social force (navband's
    /// defaults: `sim.social_force` in docs/scenario.md) and steer back to their recorded tracks;
    /// without it they replay their tracks whatever the robot does.
    #[arg(long)]
    social_force: bool,
    /// Output folder.
    #[arg(long, default_value = "navband-out/crowd")]
    out: PathBuf,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
}

/// Runs the subcommand; exit code 1 when the robot collided in any run.
pub fn run(a: Args) -> Outcome {
    navband::sim::batch::check_threads(a.jobs).context("--jobs")?;
    let variants = if a.variants.is_empty() {
        Variant::ALL.iter().map(|(_, v)| *v).collect()
    } else {
        a.variants
    };
    let spec = CrowdSpec {
        pairs: a.pairs,
        seed: a.seed,
        variants,
        threads: a.jobs,
        deadline_ms: a.deadline_ms,
        replays: a.replays,
        social_force: a.social_force.then(navband::scenario::file::SocialForce::default),
    };
    let total = a.pairs * spec.variants.len() as u64;
    let bar = crate::cli_progress::bar(total, "{bar:40} {pos}/{len} runs, {elapsed} elapsed, eta {eta}");
    let r = run_crowd(&a.file, &spec, &a.out, &|| bar.inc(1))?;
    bar.finish_and_clear();
    if a.json {
        let mut v = serde_json::to_value(&r)?;
        if let Some(o) = v.as_object_mut() {
            o.remove("pairs");
            o.insert("pairs".into(), r.pairs.len().into());
        }
        outln!("{v}");
    } else {
        outln!(
            "{}: {} pairs (seed {}), deadline {} ms",
            r.scene,
            r.pairs.len(),
            r.seed,
            r.deadline_ms
        );
        outln!(
            "{:<14} {:>5} {:>8} {:>10} {:>9} {:>9} {:>7} {:>14} {:>11} {:>10} {:>11} {:>9}",
            "variant",
            "runs",
            "reached",
            "robot_hits",
            "standing",
            "timeouts",
            "gave_up",
            "min_dist_med_p5",
            "personal_s",
            "t_goal_med",
            "path_ratio",
            "cycle_p99"
        );
        for s in &r.variants {
            outln!(
                "{:<14} {:>5} {:>8} {:>10} {:>9} {:>9} {:>7} {:>14} {:>11.2} {:>10.1} {:>11.3} {:>9.1}",
                s.variant_name(),
                s.runs,
                s.reached_goal,
                s.robot_collisions,
                s.standing_contacts,
                s.timeouts,
                s.gave_up,
                format!("{:.2}/{:.2}", s.min_distance_m.median, s.min_distance_m.p5),
                s.personal_space_intrusions_s,
                s.time_to_goal_s.median,
                s.path_length_ratio,
                s.cycle_ms_p99
            );
        }
        outln!("summary: {}", a.out.join("summary.json").display());
    }
    let hit = r.variants.iter().any(|s| s.robot_collisions > 0);
    Ok(if hit { ExitCode::from(1) } else { ExitCode::SUCCESS })
}
