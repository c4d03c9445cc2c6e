//! The main job: the paper's Fig. 1 on the built-in parking lot — gradient path vs grid path —
//! and its three Kalman filter experiments (scenarios/kf-*.toml, built in),
//! written to `navband-out/`.

use crate::cli_map::write_out;
use crate::Outcome;
use navband::global::compare::compare_tracebacks;
use navband::global::{GlobalPlanner, GlobalPlannerParams, POT_HIGH};
use navband::map::Costmap;
use navband::report::filter_plot::figure;
use navband::report::svg::comparison_svg;
use navband::scenario::parking;
use navband::track::experiment::{self, FilterKind};
use navband::track::Formulation;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `navband demo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder.
    #[arg(long, default_value = "navband-out")]
    out: PathBuf,
}

impl Default for Args {
    fn default() -> Self {
        Self {
            out: PathBuf::from("navband-out"),
        }
    }
}

/// Runs the main job.
pub fn run(a: Args) -> Outcome {
    let grid = parking::occupancy();
    let cm = Costmap::from_occupancy(&grid, &parking::costmap_params());
    let mut planner = GlobalPlanner::new(GlobalPlannerParams::default())?;
    let (start, goal) = (parking::START, parking::GOAL);
    let c = compare_tracebacks(&mut planner, &cm, start, goal, cm.info.resolution)?;
    let svg = comparison_svg(&cm, planner.potential(), POT_HIGH, &c, start, goal);
    std::fs::create_dir_all(&a.out)?;
    let file = a.out.join("fig1-parking.svg");
    write_out(&file, svg.as_bytes())?;
    println!("navband main job: the paper's Fig. 1 on the built-in parking lot (40 m x 30 m, 0.1 m cells)");
    println!(
        "{:<10} {:>9} {:>15} {:>18} {:>6}",
        "path", "length_m", "total_turn_rad", "max_curvature_1pm", "kinks"
    );
    for (name, s) in [("gradient", &c.gradient_smoothness), ("grid", &c.grid_smoothness)] {
        println!(
            "{:<10} {:>9.2} {:>15.2} {:>18.2} {:>6}",
            name, s.length_m, s.total_turn_rad, s.max_curvature, s.kinks
        );
    }
    println!("expanded cells: {}", c.gradient.expanded_cells);
    println!("figure: {}", file.display());
    println!();
    println!("the paper's Kalman filter experiments (constant-acceleration filter, standard equations)");
    println!(
        "{:<18} {:>16} {:>14} {:>16} {:>18}",
        "experiment", "measured_pos_m", "pos_m", "vel_mps", "acc_mps2"
    );
    for e in experiment::builtin() {
        let name = &e.name;
        let r = experiment::run(&e, FilterKind::Ca(Formulation::Standard));
        let fig = a.out.join(format!("{name}.svg"));
        write_out(&fig, figure(&e.name, "constant-acceleration (standard)", &r).as_bytes())?;
        let m = &r.rmse;
        let pair = |v: [f64; 2]| format!("{:.3}/{:.3}", v[0], v[1]);
        println!(
            "{:<18} {:>16} {:>14} {:>16} {:>18}",
            name,
            pair(m.measured_pos),
            pair(m.pos),
            pair(m.vel),
            pair(m.acc)
        );
    }
    println!("(x/y per column; figures: {}/kf-*.svg)", a.out.display());
    Ok(ExitCode::SUCCESS)
}
