//! A global plan on a ROS map_server map: load the YAML + PGM, build the costmap with
//! costmap_2d's inflation, plan with the paper's A* potential and gradient descent.
//!
//! `cargo run --release -p navband --example plan_on_ros_map [MAP.yaml START_X START_Y GOAL_X GOAL_Y]`
//! (default: the built-in parking lot of `scenarios/maps/parking.yaml` and the paper's Fig. 1 query).

use navband::geom::Pose2;
use navband::global::{GlobalPlanner, GlobalPlannerParams};
use navband::map::{load_map, Costmap, CostmapParams};
use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let default_map = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/maps/parking.yaml");
    let map = args.first().map_or(default_map, PathBuf::from);
    let num = |i: usize, d: f64| args.get(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let start = Pose2::new(num(1, 2.0), num(2, 8.0), 0.0);
    let goal = Pose2::new(num(3, 24.25), num(4, 17.6), -1.57);
    let grid = match load_map(&map) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let params = CostmapParams {
        robot_radius: 0.9,
        inflation_radius: 2.0,
        cost_scaling_factor: 2.5,
        ..CostmapParams::default()
    };
    let costmap = Costmap::from_occupancy(&grid, &params);
    let mut planner = GlobalPlanner::new(GlobalPlannerParams::default()).expect("default parameters are valid");
    match planner.plan(&costmap, start, goal) {
        Ok(plan) => {
            println!(
                "{}: {} poses, {:.2} m, {} cells expanded",
                map.display(),
                plan.poses.len(),
                plan.length_m,
                plan.expanded_cells
            );
            for p in plan.poses.iter().step_by((plan.poses.len() / 8).max(1)) {
                println!("  ({:.2}, {:.2}, {:.2})", p.x, p.y, p.theta);
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("no plan: {e}");
            ExitCode::from(1)
        }
    }
}
