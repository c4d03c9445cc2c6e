//! `navband optimize`: warm-started TEB planning from a scenario's fixed start, as
//! teb_local_planner's test_optim_node does.

use crate::cli_map::write_out;
use crate::Outcome;
use navband::homotopy::HomotopyPlanner;
use navband::report::band_svg::band_svg;
use navband::report::xyt_svg::xyt_svg;
use navband::scenario::file::Scenario;
use navband::stats::Summary;
use navband::teb::{run_cycles, LocalPlanner, TebPlanner};
use serde_json::json;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `navband optimize`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario file (TOML), e.g. scenarios/test-optim.toml.
    scenario: PathBuf,
    /// Planning cycles, each warm-started from the previous band (20, as teb's test_optim_node
    /// runs it in the README's tour).
    #[arg(long, default_value_t = 20)]
    cycles: usize,
    #[command(flatten)]
    params: crate::cli_scenario::ParamFlags,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Draw the band as arrows and the obstacles with their safety circles into this SVG file.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Draw the x-y-t views (perspective, top, front, left) into this SVG file.
    #[arg(long)]
    xyt_svg: Option<PathBuf>,
    /// Planner: a single band (`teb`) or the homotopy-class planner (`homotopy`).
    #[arg(long, value_enum, default_value_t = PlannerKind::Teb)]
    planner: PlannerKind,
    /// Homotopy planner: most classes (teb's max_number_classes).
    #[arg(long)]
    max_classes: Option<usize>,
}

/// Which local planner `optimize` runs.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlannerKind {
    /// One band.
    Teb,
    /// Several bands in distinct homotopy classes, the cheapest selected.
    Homotopy,
}

/// Runs the subcommand; exit code 1 when the final plan is not feasible.
pub fn run(a: Args) -> Outcome {
    let mut sc = Scenario::load(&a.scenario)?;
    let unknown = a.params.apply(&mut sc, true)?;
    let mut params = sc.planner.clone();
    let max = navband::limits::Limit::Cycles;
    anyhow::ensure!(
        (1..=max.get_usize()).contains(&a.cycles),
        "--cycles: expected 1 to {}, found {} ({})",
        max.get(),
        a.cycles,
        max.hint()
    );
    if let Some(n) = a.max_classes {
        params.homotopy.max_number_classes = n;
    }
    let obstacles = sc.predicted_obstacles();
    let field = sc.distance_field(&a.scenario)?;
    let vias = sc.via_point_list();
    let req = sc.request(&obstacles, field.as_ref(), &vias);
    let min_dist = params.obstacles.min_obstacle_dist;
    let mut planner: Box<dyn LocalPlanner> = match a.planner {
        PlannerKind::Teb => Box::new(TebPlanner::new(params)?),
        PlannerKind::Homotopy => Box::new(HomotopyPlanner::new(params)?),
    };
    let timed = run_cycles(planner.as_mut(), &req, 0.0, a.cycles);
    let out = timed.last;
    let cycle_ms = Summary::of(&timed.ms);
    let classes = out.classes();
    let plan = out.best().clone();
    let alternatives: Vec<_> = out.alternatives().cloned().collect();
    let alt_bands: Vec<&navband::teb::Band> = alternatives.iter().map(|c| &c.plan.band).collect();
    if let Some(f) = &a.svg {
        write_out(
            f,
            band_svg(&sc.name, &plan.band, &alt_bands, &obstacles, min_dist).as_bytes(),
        )?;
    }
    if let Some(f) = &a.xyt_svg {
        write_out(f, xyt_svg(&sc.name, &plan.band, &alt_bands, &obstacles).as_bytes())?;
    }
    let fig = plan.figures;
    let infeasibility = plan.status.infeasibility();
    let reason = infeasibility.map(|r| r.to_string());
    if a.json {
        let out = json!({
            "status": plan.status.as_str(),
            "reason": reason,
            "infeasibility": infeasibility,
            "poses": plan.band.len(),
            "duration_s": plan.band.duration(),
            "cycle_ms": {"median": cycle_ms.median, "p90": cycle_ms.p90, "max": cycle_ms.max},
            "min_clearance_m": fig.min_clearance_m,
            "min_predicted_clearance_m": fig.min_predicted_clearance_m,
            "max_speed_mps": fig.max_speed_mps,
            "max_abs_omega": fig.max_abs_omega,
            "max_abs_acc": fig.max_abs_acc,
            "limit_violation": fig.limit_violation,
            "classes": classes,
            "alternatives": alternatives.iter().map(|c| json!({
                "status": c.plan.status.as_str(),
                "duration_s": c.plan.band.duration(),
                "poses": c.plan.band.len(),
                "cost": c.cost,
                "initial_plan_class": c.initial,
                "min_predicted_clearance_m": c.plan.figures.min_predicted_clearance_m,
            })).collect::<Vec<_>>(),
            "unknown_params": unknown,
            "trajectory": plan.trajectory(),
        });
        outln!("{out}");
    } else {
        outln!(
            "{}: {} ({}), {}, {} poses, {:.2} s, clearance {:.3} m (predicted {:.3} m), max speed {:.3} m/s, limit violation {:.4}, cycle median {:.2} ms",
            sc.name,
            plan.status.as_str(),
            reason.as_deref().unwrap_or("limits and clearance hold"),
            navband::report::words::count(classes, "class", "classes"),
            plan.band.len(),
            plan.band.duration(),
            fig.min_clearance_m,
            fig.min_predicted_clearance_m,
            fig.max_speed_mps,
            fig.limit_violation,
            cycle_ms.median
        );
    }
    Ok(if plan.status == navband::teb::Status::Ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
