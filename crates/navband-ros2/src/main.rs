//! `navband-ros2`: the node's command line. It reads the parameter files, builds the bridge and
//! runs the wire; exit code 2 on bad parameters, naming the file and the key.

use anyhow::Context as _;
use clap::Parser;
use navband_ros2::bridge::Bridge;
use navband_ros2::node::{self, WireOptions};
use navband_ros2::params::Config;
use std::path::PathBuf;
use std::process::ExitCode;

/// navband as a ROS 2 node: subscribes /map, /odom, /goal_pose, /speed_limit and obstacles (/obstacles, /scan
/// or a local costmap); publishes /cmd_vel, /plan, /local_plan, /navband/candidates,
/// /navband/predicted_obstacles and /navband/status.
#[derive(Parser, Debug)]
#[command(version)]
struct Args {
    /// ROS parameter YAML, Nav2's layout (controller_server / planner_server / navband_ros2) or
    /// teb_local_planner's (TebLocalPlannerROS:); several apply in order.
    #[arg(long = "params-file", value_name = "YAML")]
    params: Vec<PathBuf>,
    /// DDS domain; default $ROS_DOMAIN_ID, else 0.
    #[arg(long)]
    domain_id: Option<u16>,
    /// Discovery and traffic on 127.0.0.1 only (also when ROS_LOCALHOST_ONLY=1 or
    /// ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST).
    #[arg(long)]
    loopback: bool,
    /// The node's name.
    #[arg(long, default_value = "navband_ros2")]
    node_name: String,
    /// Stop after this many seconds (tests, benchmarks); default: run until killed.
    #[arg(long, value_name = "S")]
    run_for: Option<f64>,
    /// Print the parameters in force as JSON and exit.
    #[arg(long)]
    print_params: bool,
}

fn config(args: &Args) -> anyhow::Result<Config> {
    let mut cfg = Config::default();
    for p in &args.params {
        let text = std::fs::read_to_string(p).with_context(|| format!("{}: cannot read", p.display()))?;
        cfg.apply_yaml(&p.display().to_string(), &text)?;
    }
    cfg.check()?;
    Ok(cfg)
}

fn env_flag(name: &str, value: &str) -> bool {
    std::env::var(name).is_ok_and(|v| v.eq_ignore_ascii_case(value))
}

fn main() -> ExitCode {
    let args = Args::parse();
    // The resource limits (map-cells for incoming maps, ...) from NAVBAND_LIMIT_<NAME>.
    if let Err(e) = navband::limits::apply_env() {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    let cfg = match config(&args) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e:#}");
            return ExitCode::from(2);
        }
    };
    for k in &cfg.not_used {
        eprintln!("not used: {k}");
    }
    if args.print_params {
        let v = serde_json::json!({ "node": cfg.node, "teb": cfg.teb, "footprint": cfg.footprint });
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
        return ExitCode::SUCCESS;
    }
    let domain_id = match args.domain_id {
        Some(d) => d,
        None => match std::env::var("ROS_DOMAIN_ID") {
            Err(_) => 0,
            Ok(s) => match s.trim().parse::<u16>() {
                Ok(d) if d <= 232 => d,
                _ => {
                    eprintln!("error: ROS_DOMAIN_ID: expected an integer 0..232, found `{s}`");
                    return ExitCode::from(2);
                }
            },
        },
    };
    if args.run_for.is_some_and(|s| !(s.is_finite() && s > 0.0)) {
        eprintln!("error: --run-for: expected a time above 0 s");
        return ExitCode::from(2);
    }
    let opts = WireOptions {
        domain_id,
        loopback: args.loopback
            || env_flag("ROS_LOCALHOST_ONLY", "1")
            || env_flag("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST"),
        node_name: args.node_name.clone(),
        run_for_s: args.run_for,
        stop: None,
    };
    let bridge = match Bridge::new(cfg) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    eprintln!(
        "navband-ros2: node /{} on domain {domain_id}{}",
        opts.node_name,
        if opts.loopback { ", loopback only" } else { "" }
    );
    match node::run(bridge, &opts) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}
