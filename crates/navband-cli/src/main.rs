//! `navband`: the command-line face of the navband library. Each subcommand lives in its own
//! file and only parses arguments, calls the library and prints.

/// `println!` that returns a failed write (a closed pipe, a full disk) as the enclosing
/// subcommand's error instead of panicking.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = writeln!(std::io::stdout().lock(), $($arg)*) {
            return Err(anyhow::Error::new(e).context("cannot write to standard output"));
        }
    }};
}

mod cli_map;
mod cli_progress;
mod cli_scenario;
mod cmd_batch;
mod cmd_commonroad;
mod cmd_commonroad_batch;
mod cmd_costmap;
mod cmd_crowd;
mod cmd_demo;
mod cmd_density;
mod cmd_limits;
mod cmd_maps;
mod cmd_movingai;
mod cmd_optimize;
mod cmd_paper;
mod cmd_plan;
mod cmd_predict;
mod cmd_run;
mod cmd_schema;
mod cmd_track;
mod demo_ros2;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Motion planning among moving obstacles: potential-field global planning (A*/Dijkstra +
/// gradient descent) on ROS and MovingAI maps.
#[derive(Parser)]
#[command(
    name = "navband",
    version,
    about = "Motion planning among moving obstacles: potential-field global planning, Timed Elastic Band, Kalman tracking",
    long_about = None
)]
struct Cli {
    /// Sets a resource limit for this command, e.g. `--limit map-cells=1e8` (repeatable; `navband
    /// limits` lists them; NAVBAND_LIMIT_<NAME> variables set them too, the option wins).
    #[arg(long = "limit", global = true, value_name = "NAME=VALUE")]
    limits: Vec<String>,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Plan a global path on a map (ROS map_server YAML, MovingAI .map, PGM or PNG).
    Plan(cmd_plan::Args),
    /// Optimise a Timed Elastic Band for a scenario, warm-started over several cycles.
    Optimize(cmd_optimize::Args),
    /// Run a scenario closed-loop: metrics.json, log.csv, figures and replay.html.
    Run(cmd_run::Args),
    /// Run many scenarios closed-loop in parallel: seeded random ones or a folder of files.
    Batch(cmd_batch::Args),
    /// The paper's motion-planning experiments (Table 2, Fig. 5) with the homotopy planner.
    Paper(cmd_paper::Args),
    /// The paper's trajectory density measured: a scenario planned with and without it.
    Density(cmd_density::Args),
    /// Run a MovingAI .map.scen file with the exact octile A* and score it against the optima.
    Movingai(cmd_movingai::Args),
    /// Build the costmap of a map and write it as PNG or PGM.
    Costmap(cmd_costmap::Args),
    /// Run one of the paper's Kalman filter experiments (scenarios/kf-*.toml).
    Track(cmd_track::Args),
    /// Drive a CommonRoad scenario's planning problems (KS vehicle) and write the solution XML.
    Commonroad(cmd_commonroad::Args),
    /// Drive every CommonRoad scenario of a folder: a row per file, solutions, figures, batch.json.
    CommonroadBatch(cmd_commonroad_batch::Args),
    /// Score pedestrian predictors on ETH/UCY recordings (observe 8 positions, predict 12).
    Predict(cmd_predict::Args),
    /// Drive a robot among the people of an ETH/UCY recording, each prediction side by side.
    Crowd(cmd_crowd::Args),
    /// Write the JSON Schema of scenario files.
    Schema(cmd_schema::Args),
    /// Write a built-in map as ROS map_server YAML + PGM.
    Maps(cmd_maps::Args),
    /// The resource limits (input bytes, map cells, steps, runs, threads) and how to raise them.
    Limits(cmd_limits::Args),
    /// The main job (what `cargo run --release` runs): the paper's closed loops and Table 2, Fig. 1,
    /// the filter experiments, random batches, the navigator on the shared maps, ETH/UCY prediction
    /// and crowds, CommonRoad, the ROS 2 node over DDS -> navband-out/index.html.
    Demo(cmd_demo::Args),
}

/// What a subcommand returns: its exit code, or an error that becomes exit code 2.
pub type Outcome = anyhow::Result<ExitCode>;

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Err(e) = set_limits(&cli.limits) {
        eprintln!("navband: error: {e}");
        return ExitCode::from(2);
    }
    let result = match cli.command {
        Some(Command::Plan(a)) => cmd_plan::run(a),
        Some(Command::Movingai(a)) => cmd_movingai::run(a),
        Some(Command::Optimize(a)) => cmd_optimize::run(a),
        Some(Command::Density(a)) => cmd_density::run(a),
        Some(Command::Paper(a)) => cmd_paper::run(a),
        Some(Command::Run(a)) => cmd_run::run(a),
        Some(Command::Batch(a)) => cmd_batch::run(a),
        Some(Command::Costmap(a)) => cmd_costmap::run(a),
        Some(Command::Maps(a)) => cmd_maps::run(a),
        Some(Command::Limits(a)) => cmd_limits::run(a),
        Some(Command::Schema(a)) => cmd_schema::run(a),
        Some(Command::Track(a)) => cmd_track::run(a),
        Some(Command::Commonroad(a)) => cmd_commonroad::run(a),
        Some(Command::CommonroadBatch(a)) => cmd_commonroad_batch::run(a),
        Some(Command::Predict(a)) => cmd_predict::run(a),
        Some(Command::Crowd(a)) => cmd_crowd::run(a),
        Some(Command::Demo(a)) => cmd_demo::run(a),
        // `cargo run --release` in the repository is the main job; an installed binary run bare
        // does not write a folder into wherever it was started: it says what it can do.
        None if std::env::var_os("CARGO_MANIFEST_DIR").is_some() => cmd_demo::run(cmd_demo::Args::default()),
        None => bare_usage(),
    };
    match result {
        Ok(code) => code,
        // The reader went away (`navband plan --json | head -c 600`): it has what it wanted.
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("navband: error: {}", message(&e));
            ExitCode::from(2)
        }
    }
}

/// Sets the limits from the environment, then from `--limit` settings.
fn set_limits(settings: &[String]) -> Result<(), navband::limits::LimitError> {
    navband::limits::apply_env()?;
    for s in settings {
        let (limit, value) = navband::limits::parse_setting("--limit", s)?;
        limit.set(value);
    }
    Ok(())
}

/// The usage, and how to run the main job.
fn bare_usage() -> Outcome {
    use clap::CommandFactory;
    let mut cmd = Cli::command();
    outln!("{}", cmd.render_help());
    outln!("The main job (the paper's closed loops, Table 2, Fig. 1, the filter experiments, random batches, ETH/UCY, CommonRoad, the ROS 2 node over DDS) is `navband demo [--out navband-out]`; in the repository `cargo run --release` runs it.");
    Ok(ExitCode::SUCCESS)
}

/// Whether `e` is a write to a pipe whose reader has closed it.
fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// The error and its causes joined by ": ", leaving out a cause already in the text before it
/// (library errors show their OS error themselves).
fn message(e: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if out.contains(&text) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(&text);
    }
    out
}
