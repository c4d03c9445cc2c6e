//! The global planner: global_planner's parameter names as keyword arguments, the same defaults
//! and the same coordinates as `navband plan`.

use crate::conv;
use crate::err::{bad_input, planning};
use crate::map::Costmap;
use navband::geom::Pose2;
use navband::global::path::{smoothness, Smoothness};
use navband::global::{self as lib, GlobalPlannerParams, PlanError};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Mutex;

/// The potential-field global planner (A* or Dijkstra expansion, simple or quadratic potential,
/// gradient or grid traceback). Keyword arguments are ROS global_planner's names (use_dijkstra,
/// use_quadratic, use_grid_path, lethal_cost, neutral_cost, cost_factor, allow_unknown,
/// default_tolerance (m), orientation_mode, ...); `params_file` reads a global_planner YAML
/// first. One planner per thread: a call made while another thread plans with it waits.
#[pyclass(module = "navband", frozen)]
pub struct GlobalPlanner {
    /// The planner and the size (width, height) of the costmap of its last plan.
    planner: Mutex<(lib::GlobalPlanner, (usize, usize))>,
}

/// A global plan: `path` (N, 3) x, y, yaw in the map's user coordinates (m, rad; MovingAI maps:
/// cells), `length_m`, `expanded_cells`, `goal_used`, `plan_ms`, `smoothness`; `status` is "ok",
/// or, with `plan(..., check=False)`, why there is no path (then `path` is empty).
#[pyclass(module = "navband", frozen)]
pub struct GlobalPlan {
    /// "ok", or start_blocked, goal_blocked, no_path, traceback_failed.
    #[pyo3(get)]
    status: String,
    /// Why there is no path, None when there is one.
    #[pyo3(get)]
    message: Option<String>,
    /// Path length (m).
    #[pyo3(get)]
    length_m: f64,
    /// Cells expanded by the search.
    #[pyo3(get)]
    expanded_cells: usize,
    /// Wall time of the plan (ms).
    #[pyo3(get)]
    plan_ms: f64,
    /// The goal planned to (the requested one or the nearest free within default_tolerance).
    #[pyo3(get)]
    goal_used: Option<(f64, f64, f64)>,
    #[pyo3(get)]
    path: Py<PyArray2<f64>>,
    smooth: Option<Smoothness>,
}

#[pymethods]
impl GlobalPlan {
    /// Smoothness figures of the path (total turn (rad), curvature), as `navband plan --json`.
    #[getter]
    fn smoothness<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        conv::to_py(py, &self.smooth)
    }
    fn __len__(&self, py: Python<'_>) -> usize {
        self.path.bind(py).shape()[0]
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "GlobalPlan(status={:?}, {} poses, length_m={:.3})",
            self.status,
            self.__len__(py),
            self.length_m
        )
    }
}

use numpy::PyUntypedArrayMethods;

#[pymethods]
impl GlobalPlanner {
    #[new]
    #[pyo3(signature = (*, params_file = None, **params))]
    fn new(params_file: Option<PathBuf>, params: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let base = match &params_file {
            Some(f) => {
                let text = navband::fsio::read_text(f).map_err(bad_input)?;
                GlobalPlannerParams::from_yaml(f, &text).map_err(bad_input)?
            }
            None => GlobalPlannerParams::default(),
        };
        let p = conv::with_overrides(&base, conv::kwargs_json(params)?, "GlobalPlanner")?;
        let planner = lib::GlobalPlanner::new(p).map_err(bad_input)?;
        Ok(Self {
            planner: Mutex::new((planner, (0, 0))),
        })
    }

    /// Plans on `costmap` from `start` (x, y[, yaw]) to `goal` (x, y[, yaw]) in the map's user
    /// coordinates; `octile` runs the exact 8-connected search instead of the potential field.
    /// A plan that cannot be made raises PlanningError (with `.status`), or with `check=False`
    /// returns a GlobalPlan whose `status` says why. The GIL is released while planning.
    #[pyo3(signature = (costmap, start, goal, *, octile = false, check = true))]
    fn plan(
        &self,
        py: Python<'_>,
        costmap: PyRef<'_, Costmap>,
        start: &Bound<'_, PyAny>,
        goal: &Bound<'_, PyAny>,
        octile: bool,
        check: bool,
    ) -> PyResult<GlobalPlan> {
        let frame = costmap.frame();
        let s = frame.to_world(conv::pose(start, "start")?);
        let g = frame.to_world(conv::pose(goal, "goal")?);
        let cm = &costmap.cm;
        let (result, ms) = py.detach(|| {
            let mut guard = self.planner.lock().unwrap_or_else(|e| e.into_inner());
            guard.1 = (cm.info.width, cm.info.height);
            let p = &mut guard.0;
            let t0 = std::time::Instant::now();
            let r = if octile {
                p.plan_octile(cm, s, g)
            } else {
                p.plan(cm, s, g)
            };
            (r, t0.elapsed().as_secs_f64() * 1e3)
        });
        match result {
            Ok(plan) => {
                let user: Vec<Pose2> = plan.poses.iter().map(|&q| frame.to_user(q)).collect();
                let goal = frame.to_user(plan.goal);
                Ok(GlobalPlan {
                    status: "ok".into(),
                    message: None,
                    length_m: plan.length_m,
                    expanded_cells: plan.expanded_cells,
                    plan_ms: ms,
                    goal_used: Some((goal.x, goal.y, goal.theta)),
                    path: conv::poses_array(py, &user).unbind(),
                    smooth: Some(smoothness(&plan.points(), cm.info.resolution)),
                })
            }
            Err(e) => fail(py, &e, check, ms),
        }
    }

    /// The potential of the last plan, (H, W) float32 (cells not reached hold 1e10).
    #[getter]
    fn potential<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let guard = self.planner.lock().unwrap_or_else(|e| e.into_inner());
        let pot = guard.0.potential().to_vec();
        let (w, h) = guard.1;
        Array2::from_shape_vec((h, w), pot)
            .map(|a| a.into_pyarray(py))
            .map_err(|_| bad_input("no plan has been made yet"))
    }
}

fn fail(py: Python<'_>, e: &PlanError, check: bool, ms: f64) -> PyResult<GlobalPlan> {
    if e.is_bad_input() {
        return Err(bad_input(e));
    }
    if check {
        return Err(planning(py, e.status(), e));
    }
    Ok(GlobalPlan {
        status: e.status().into(),
        message: Some(e.to_string()),
        length_m: 0.0,
        expanded_cells: 0,
        plan_ms: ms,
        goal_used: None,
        path: Array2::<f64>::zeros((0, 3)).into_pyarray(py).unbind(),
        smooth: None,
    })
}
