//! The paper's Fig. 1 comparison: the gradient path and the grid path over the same potential,
//! with length and smoothness figures for each.

use crate::geom::Pose2;
use crate::global::path::{smoothness, Smoothness};
use crate::global::{GlobalPlan, GlobalPlanner, PlanError, Traceback};
use crate::map::Costmap;

/// Both tracebacks of one query and their figures.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The gradient-descent path.
    pub gradient: GlobalPlan,
    /// The grid (lowest-neighbour) path.
    pub grid: GlobalPlan,
    /// Smoothness of the gradient path.
    pub gradient_smoothness: Smoothness,
    /// Smoothness of the grid path.
    pub grid_smoothness: Smoothness,
}

/// Plans `start` -> `goal` once per traceback; smoothness is measured after resampling at
/// `spacing` (m) (one cell is a fair choice: both paths get the same treatment).
pub fn compare_tracebacks(
    planner: &mut GlobalPlanner,
    cm: &Costmap,
    start: Pose2,
    goal: Pose2,
    spacing: f64,
) -> Result<Comparison, PlanError> {
    let grid = planner.plan_with(cm, start, goal, Traceback::Grid)?;
    let gradient = planner.plan_with(cm, start, goal, Traceback::Gradient)?;
    Ok(Comparison {
        gradient_smoothness: smoothness(&gradient.points(), spacing),
        grid_smoothness: smoothness(&grid.points(), spacing),
        gradient,
        grid,
    })
}
