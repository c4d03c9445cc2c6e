//! The global planner: the expansion fills the potential over the costmap, the traceback reads
//! the path from it, and the orientation mode sets the headings; buffers are kept per map size.

use super::expander::{Expansion, Workspace};
use super::octile::{OctileAStar, OctileGrid};
use super::params::{GlobalPlannerParams, ParamError};
use super::path::{self, OrientationMode};
use super::potential::PotentialCalculator;
use super::traceback::{gradient_path, grid_path, TracebackError};
use crate::geom::{Pose2, Vec2};
use crate::map::{cost, Costmap};

/// How the path is read off the potential.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Traceback {
    /// Half-cell gradient-descent steps (the paper's Algorithm 2).
    Gradient,
    /// Lowest-neighbour walk over cell centres (the paper's "normal A*").
    Grid,
}

/// Why no plan was made. Each variant is a defined outcome, see [`PlanError::status`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The start lies outside the costmap.
    #[error("start ({0:.3}, {1:.3}) m is outside the map")]
    StartOutside(f64, f64),
    /// The goal lies outside the costmap.
    #[error("goal ({0:.3}, {1:.3}) m is outside the map")]
    GoalOutside(f64, f64),
    /// The start cell is lethal, on the map's outlined border, or unknown with `allow_unknown: false`.
    #[error("start cell ({0}, {1}) is blocked (cost {2})")]
    StartBlocked(usize, usize, u8),
    /// The start cell is on the map's border, which is outlined as an obstacle (`outline_map`).
    #[error("start cell ({0}, {1}) is on the map's border, which is outlined as an obstacle (outline_map)")]
    StartOnBorder(usize, usize),
    /// The goal cell may not be entered and no free cell lies within `default_tolerance`.
    #[error("goal cell ({0}, {1}) is blocked (cost {2}) and no free cell lies within default_tolerance")]
    GoalBlocked(usize, usize, u8),
    /// The goal is not connected to the start.
    #[error("no path: the goal is not reachable from the start ({expanded} cells expanded)")]
    NoPath {
        /// Cells expanded before the search ran out.
        expanded: usize,
    },
    /// The traceback failed on a potential that reached the goal.
    #[error("traceback failed: {0}")]
    Traceback(TracebackError),
}

impl PlanError {
    /// Machine-readable status: `start_outside`, `goal_outside`, `start_blocked`,
    /// `goal_blocked`, `no_path` or `traceback_failed`.
    pub fn status(&self) -> &'static str {
        match self {
            Self::StartOutside(..) => "start_outside",
            Self::GoalOutside(..) => "goal_outside",
            Self::StartBlocked(..) | Self::StartOnBorder(..) => "start_blocked",
            Self::GoalBlocked(..) => "goal_blocked",
            Self::NoPath { .. } => "no_path",
            Self::Traceback(_) => "traceback_failed",
        }
    }
    /// True for requests that are malformed rather than unsolvable (exit code 2 in the CLI).
    pub fn is_bad_input(&self) -> bool {
        matches!(self, Self::StartOutside(..) | Self::GoalOutside(..))
    }
}

/// A global plan.
#[derive(Debug, Clone, PartialEq)]
pub struct GlobalPlan {
    /// Poses from start to goal, world (m, rad).
    pub poses: Vec<Pose2>,
    /// Path length (m).
    pub length_m: f64,
    /// Cells expanded by the search.
    pub expanded_cells: usize,
    /// The goal actually planned to: the requested one, or the nearest free cell within
    /// `default_tolerance` (m).
    pub goal: Pose2,
}

impl GlobalPlan {
    /// The positions of the poses (m).
    pub fn points(&self) -> Vec<Vec2> {
        self.poses.iter().map(|p| p.pos()).collect()
    }
}

/// The global planner with its reusable buffers (allocated once per map size).
#[derive(Debug)]
pub struct GlobalPlanner {
    params: GlobalPlannerParams,
    step_cost: [f32; 256],
    ws: Workspace,
}

impl GlobalPlanner {
    /// A planner with validated parameters.
    pub fn new(params: GlobalPlannerParams) -> Result<Self, ParamError> {
        params.validate()?;
        let step_cost = params.step_cost_table();
        Ok(Self {
            params,
            step_cost,
            ws: Workspace::default(),
        })
    }

    /// The parameters in force.
    pub fn params(&self) -> &GlobalPlannerParams {
        &self.params
    }

    /// The potential field of the last plan, [`super::POT_HIGH`] where not reached.
    pub fn potential(&self) -> &[f32] {
        &self.ws.potential
    }

    /// Plans with the configured traceback (`use_grid_path`).
    pub fn plan(&mut self, cm: &Costmap, start: Pose2, goal: Pose2) -> Result<GlobalPlan, PlanError> {
        let tb = if self.params.use_grid_path {
            Traceback::Grid
        } else {
            Traceback::Gradient
        };
        self.plan_with(cm, start, goal, tb)
    }

    /// Plans from `start` to `goal` (world) and reads the path with `traceback`.
    pub fn plan_with(
        &mut self,
        cm: &Costmap,
        start: Pose2,
        goal: Pose2,
        traceback: Traceback,
    ) -> Result<GlobalPlan, PlanError> {
        let info = cm.info;
        let ((sx, sy), (gx, gy)) = self.endpoints(cm, start, goal)?;
        let s = info.index(sx, sy);
        let tol_cells = self.params.default_tolerance / info.resolution;
        let enterable = |i: usize| self.enterable(cm, i);
        let mut target = (gx, gy);
        let mut exact_goal = true;
        if !enterable(info.index(gx, gy)) {
            target = nearest_within(info.width, info.height, (gx, gy), tol_cells, |x, y| {
                enterable(info.index(x, y))
            })
            .ok_or(PlanError::GoalBlocked(gx, gy, cm.cost[info.index(gx, gy)]))?;
            exact_goal = false;
        }
        let calc = if self.params.use_quadratic {
            PotentialCalculator::Quadratic
        } else {
            PotentialCalculator::Simple
        };
        let expansion = if self.params.use_dijkstra {
            Expansion::Dijkstra
        } else {
            Expansion::AStar
        };
        self.ws.reset(info.width, info.height);
        let stats = self.ws.expand(
            &self.step_cost,
            &cm.cost,
            s,
            Some(info.index(target.0, target.1)),
            expansion,
            calc,
            self.params.neutral_cost as f32,
        );
        if !stats.reached {
            // The search exhausted the start's component: plan to its nearest cell within tolerance.
            let ws = &self.ws;
            target = nearest_within(info.width, info.height, (gx, gy), tol_cells, |x, y| {
                ws.is_closed(info.index(x, y))
            })
            .ok_or(PlanError::NoPath {
                expanded: stats.expanded,
            })?;
            exact_goal = false;
        }
        let (w, h) = (info.width, info.height);
        let pot = &self.ws.potential;
        let cells = match traceback {
            Traceback::Gradient => {
                let from = if exact_goal {
                    let (mx, my) = info.world_to_map_f(goal.pos());
                    (mx - 0.5, my - 0.5)
                } else {
                    (target.0 as f64, target.1 as f64)
                };
                gradient_path(pot, w, h, (sx, sy), from, 0.5, self.params.gradient_fallback)
            }
            Traceback::Grid => grid_path(pot, w, h, (sx, sy), target),
        }
        .map_err(PlanError::Traceback)?;
        let mut points: Vec<Vec2> = cells
            .iter()
            .rev()
            .map(|&(x, y)| info.map_f_to_world(x + 0.5, y + 0.5))
            .collect();
        if let Some(first) = points.first_mut() {
            *first = start.pos();
        }
        let goal_used = if exact_goal {
            if let Some(last) = points.last_mut() {
                *last = goal.pos();
            }
            goal
        } else {
            let c = info.cell_center(target.0, target.1);
            Pose2::new(c.x, c.y, goal.theta)
        };
        if points.len() == 1 {
            points.push(goal_used.pos());
        }
        let mode = OrientationMode::from_index(self.params.orientation_mode).unwrap_or_default();
        let poses = path::orient(
            &points,
            start.theta,
            goal.theta,
            mode,
            self.params.orientation_window_size,
        );
        Ok(GlobalPlan {
            length_m: path::length(&points),
            poses,
            expanded_cells: stats.expanded,
            goal: goal_used,
        })
    }
}

impl GlobalPlanner {
    /// Exact shortest 8-connected path (octile A*, no corner cutting) over the cells the planner
    /// may enter, from the start cell to the goal cell; the same start/goal outcomes as [`Self::plan`].
    pub fn plan_octile(&mut self, cm: &Costmap, start: Pose2, goal: Pose2) -> Result<GlobalPlan, PlanError> {
        let info = cm.info;
        let ((sx, sy), (gx, gy)) = self.endpoints(cm, start, goal)?;
        let mut passable: Vec<bool> = (0..cm.cost.len()).map(|i| self.enterable(cm, i)).collect();
        if !passable[info.index(gx, gy)] {
            return Err(PlanError::GoalBlocked(gx, gy, cm.get(gx, gy)));
        }
        passable[info.index(sx, sy)] = true;
        let grid = OctileGrid::new(info.width, info.height, &passable);
        let p = OctileAStar::default()
            .search(&grid, (sx, sy), (gx, gy))
            .ok_or(PlanError::NoPath { expanded: 0 })?;
        let mut points: Vec<Vec2> = p.cells.iter().map(|&(x, y)| info.cell_center(x, y)).collect();
        if points.len() == 1 {
            points.push(goal.pos());
        }
        let mode = OrientationMode::from_index(self.params.orientation_mode).unwrap_or_default();
        Ok(GlobalPlan {
            length_m: path::length(&points),
            poses: path::orient(
                &points,
                start.theta,
                goal.theta,
                mode,
                self.params.orientation_window_size,
            ),
            expanded_cells: p.expanded,
            goal,
        })
    }
}

impl GlobalPlanner {
    /// Whether cell `i` may be entered: its step cost is finite and it is not on the map's
    /// border, which is outlined as global_planner's `outline_map` does.
    fn enterable(&self, cm: &Costmap, i: usize) -> bool {
        let (x, y) = cm.info.coords(i);
        let inside = x > 0 && y > 0 && x + 1 < cm.info.width && y + 1 < cm.info.height;
        inside && self.step_cost[cm.cost[i] as usize].is_finite()
    }

    /// The start and goal cells, checked: both inside the map, the start not lethal, not
    /// unknown unless `allow_unknown`, and not on the outlined border (its own inscribed or
    /// inflated cost is tolerated, as global_planner clears the robot's cell).
    fn endpoints(&self, cm: &Costmap, start: Pose2, goal: Pose2) -> Result<(Cell, Cell), PlanError> {
        let info = cm.info;
        let s = info
            .world_to_cell(start.pos())
            .ok_or(PlanError::StartOutside(start.x, start.y))?;
        let g = info
            .world_to_cell(goal.pos())
            .ok_or(PlanError::GoalOutside(goal.x, goal.y))?;
        let sc = cm.get(s.0, s.1);
        let on_border = s.0 == 0 || s.1 == 0 || s.0 + 1 == info.width || s.1 + 1 == info.height;
        if sc == cost::LETHAL || (sc == cost::NO_INFORMATION && !self.params.allow_unknown) {
            return Err(PlanError::StartBlocked(s.0, s.1, sc));
        }
        if on_border {
            return Err(PlanError::StartOnBorder(s.0, s.1));
        }
        Ok((s, g))
    }
}

/// Cell coordinates (x, y).
type Cell = (usize, usize);

/// The cell nearest to `c` (Euclidean, ties by row-major order) within `radius` cells that
/// satisfies `ok`.
fn nearest_within(
    w: usize,
    h: usize,
    c: (usize, usize),
    radius: f64,
    ok: impl Fn(usize, usize) -> bool,
) -> Option<(usize, usize)> {
    if !(radius > 0.0) {
        return None;
    }
    let r = radius.ceil() as isize;
    let mut best: Option<(f64, (usize, usize))> = None;
    for dy in -r..=r {
        for dx in -r..=r {
            let (x, y) = (c.0 as isize + dx, c.1 as isize + dy);
            if x < 0 || y < 0 || x >= w as isize || y >= h as isize {
                continue;
            }
            let d = ((dx * dx + dy * dy) as f64).sqrt();
            if d > radius || best.is_some_and(|(bd, _)| bd <= d) {
                continue;
            }
            if ok(x as usize, y as usize) {
                best = Some((d, (x as usize, y as usize)));
            }
        }
    }
    best.map(|(_, c)| c)
}
