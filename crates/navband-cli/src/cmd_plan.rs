//! `navband plan`: one global plan, printed as JSON and/or drawn as SVG.

use crate::cli_map::{self, CostmapArgs};
use crate::Outcome;
use anyhow::Context;
use clap::ValueEnum;
use navband::eval::tracebacks::compare_tracebacks;
use navband::global::path::smoothness;
use navband::global::{GlobalPlan, GlobalPlanner, GlobalPlannerParams, PlanError, POT_HIGH};
use navband::report::svg::{comparison_svg, panels_svg, Panel, PathLayer};
use serde_json::json;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(ValueEnum, Clone, Copy, Debug)]
enum PlannerKind {
    Astar,
    Dijkstra,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq)]
enum PathKind {
    Gradient,
    Grid,
    Octile,
}

/// Arguments of `navband plan`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The map: ROS map_server YAML (world metres), MovingAI .map (benchmark cells), PGM or PNG.
    #[arg(long)]
    map: PathBuf,
    /// Start as X,Y or X,Y,YAW (m or cells; rad).
    #[arg(long, allow_hyphen_values = true)]
    start: String,
    /// Goal as X,Y or X,Y,YAW (m or cells; rad).
    #[arg(long, allow_hyphen_values = true)]
    goal: String,
    /// Expansion filling the potential (default: astar, or use_dijkstra from --params).
    #[arg(long, value_enum)]
    planner: Option<PlannerKind>,
    /// Path extraction: gradient descent, grid walk, or the exact octile A* (default: gradient).
    #[arg(long = "path", value_enum)]
    path_kind: Option<PathKind>,
    /// global_planner parameter YAML (top level or under `GlobalPlanner:`).
    #[arg(long)]
    params: Option<PathBuf>,
    /// Goal tolerance (m) (global_planner default_tolerance).
    #[arg(long)]
    tolerance: Option<f64>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Draw the map, the potential as a heat map and the path into this SVG file.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// With --svg: add a second panel with the grid path over the same potential.
    #[arg(long)]
    compare: bool,
    /// Write the potential heat map as PNG.
    #[arg(long)]
    potential_png: Option<PathBuf>,
    #[command(flatten)]
    costmap: CostmapArgs,
}

fn params_of(a: &Args) -> anyhow::Result<GlobalPlannerParams> {
    let mut p = match &a.params {
        Some(f) => {
            let text = navband::fsio::read_text(f)?;
            GlobalPlannerParams::from_yaml(f, &text)?
        }
        None => GlobalPlannerParams::default(),
    };
    match a.planner {
        Some(PlannerKind::Astar) => p.use_dijkstra = false,
        Some(PlannerKind::Dijkstra) => p.use_dijkstra = true,
        None => {}
    }
    match a.path_kind {
        Some(PathKind::Grid) => p.use_grid_path = true,
        Some(PathKind::Gradient) => p.use_grid_path = false,
        _ => {}
    }
    if let Some(t) = a.tolerance {
        p.default_tolerance = t;
    }
    Ok(p)
}

/// Runs the subcommand.
pub fn run(a: Args) -> Outcome {
    let params = params_of(&a)?;
    let map = cli_map::load(&a.map, &a.costmap)?;
    let start = map.to_world(cli_map::parse_pose(&a.start).context("--start")?);
    let goal = map.to_world(cli_map::parse_pose(&a.goal).context("--goal")?);
    let mut planner = GlobalPlanner::new(params).context("global planner parameters")?;
    let cm = &map.costmap;
    let t0 = Instant::now();
    let result = if a.path_kind == Some(PathKind::Octile) {
        planner.plan_octile(cm, start, goal)
    } else {
        planner.plan(cm, start, goal)
    };
    let plan_ms = t0.elapsed().as_secs_f64() * 1e3;
    let plan = match result {
        Ok(p) => p,
        Err(e) => return report_failure(&e, a.json),
    };
    if let Some(f) = &a.potential_png {
        let img = navband::map::export::potential_rgb(cm, planner.potential(), POT_HIGH);
        cli_map::write_out(f, &navband::map::export::png(&img))?;
    }
    if let Some(f) = &a.svg {
        let svg = figure(&a, &mut planner, &map, &plan, start, goal)?;
        cli_map::write_out(f, svg.as_bytes())?;
    }
    let sm = smoothness(&plan.points(), cm.info.resolution);
    if a.json {
        let path: Vec<[f64; 3]> = plan
            .poses
            .iter()
            .map(|&p| {
                let q = map.to_user(p);
                [q.x, q.y, q.theta]
            })
            .collect();
        let g = map.to_user(plan.goal);
        let out = json!({
            "status": "ok",
            "path": path,
            "length_m": plan.length_m,
            "expanded_cells": plan.expanded_cells,
            "plan_ms": plan_ms,
            "goal_used": [g.x, g.y, g.theta],
            "smoothness": sm,
        });
        outln!("{out}");
    } else {
        outln!(
            "ok: {} poses, length {:.3}, {} cells expanded, {:.2} ms, total turn {:.2} rad",
            plan.poses.len(),
            plan.length_m,
            plan.expanded_cells,
            plan_ms,
            sm.total_turn_rad
        );
    }
    Ok(ExitCode::SUCCESS)
}

fn report_failure(e: &PlanError, json: bool) -> Outcome {
    if e.is_bad_input() {
        anyhow::bail!("{e}");
    }
    if json {
        outln!("{}", json!({"status": e.status(), "message": e.to_string()}));
    } else {
        eprintln!("navband: {}: {e}", e.status());
    }
    Ok(ExitCode::from(1))
}

fn figure(
    a: &Args,
    planner: &mut GlobalPlanner,
    map: &cli_map::LoadedMap,
    plan: &GlobalPlan,
    start: navband::geom::Pose2,
    goal: navband::geom::Pose2,
) -> anyhow::Result<String> {
    let cm = &map.costmap;
    let res = cm.info.resolution;
    if a.compare && a.path_kind != Some(PathKind::Octile) {
        let c = compare_tracebacks(planner, cm, start, goal, res)?;
        return Ok(comparison_svg(cm, planner.potential(), POT_HIGH, &c, start, goal));
    }
    let pts = plan.points();
    let sm = smoothness(&pts, res);
    let panel = Panel {
        title: format!(
            "{} path",
            a.path_kind
                .map_or("gradient".into(), |k| format!("{k:?}").to_lowercase())
        ),
        costmap: cm,
        potential: (a.path_kind != Some(PathKind::Octile)).then(|| (planner.potential(), POT_HIGH)),
        paths: vec![PathLayer {
            label: "path".into(),
            color: "#d7191c",
            points: &pts,
        }],
        start,
        goal,
        notes: vec![format!(
            "length {:.2}, {} cells expanded, total turn {:.2} rad",
            plan.length_m, plan.expanded_cells, sm.total_turn_rad
        )],
    };
    Ok(panels_svg(&[panel]))
}
