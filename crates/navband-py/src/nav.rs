//! The Navigator, the controller a robot embeds: odometry and obstacles in, a command out.

use crate::conv;
use crate::err::{bad_input, planning};
use crate::local::{self, Band};
use crate::map::Costmap;
use navband::nav::{self as lib, Mode, NavError, NavParams, Odometry};
use navband::vehicle::Kinematics;
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Mutex;

/// The navigation controller: global re-planning on the costmap, the local planner (homotopy
/// classes by default), follow / evade / escape / safe stop, recoveries and giving up with a
/// reason. teb parameters as keyword arguments (or `params_file`), the navigator's own settings
/// in `nav` (deadline_ms, global_rate, blocked_after_s, no_progress_window_s, ..., `global` for
/// the global planner's), `costmap` for walls and the route (world metres). One per robot.
#[pyclass(module = "navband", frozen)]
pub struct Navigator {
    nav: Mutex<lib::Navigator>,
    kin: Kinematics,
}

/// A command: `v` (m/s), `omega` (rad/s), `steering` (rad, car-like; None otherwise), `mode`
/// (follow, evade, escape, align, safe_stop, reached), `mode_info` (the mode with its figures, a dict),
/// `reason` (why it stopped, in words; None unless stopping), `is_final` (reached or given up).
#[pyclass(module = "navband", frozen)]
pub struct Command {
    /// Forward speed (m/s).
    #[pyo3(get)]
    v: f64,
    /// Turn rate (rad/s).
    #[pyo3(get)]
    omega: f64,
    /// Steering angle (rad) of a car-like robot; None for differential drive.
    #[pyo3(get)]
    steering: Option<f64>,
    /// The mode's name.
    #[pyo3(get)]
    mode: &'static str,
    /// The followed band's class id, when a band is followed.
    #[pyo3(get)]
    class_id: Option<u64>,
    /// Why the robot stops, in words.
    #[pyo3(get)]
    reason: Option<String>,
    /// Whether the navigator has finished (goal reached, or gave up).
    #[pyo3(get)]
    is_final: bool,
    mode_value: Mode,
}

#[pymethods]
impl Command {
    /// The mode with its figures as a dict (`{"mode": "safe_stop", "kind": "no_progress", ...}`).
    #[getter]
    fn mode_info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        conv::to_py(py, &self.mode_value)
    }
    fn __repr__(&self) -> String {
        format!(
            "Command(v={:.3}, omega={:.3}, mode={:?}{})",
            self.v,
            self.omega,
            self.mode,
            self.reason
                .as_ref()
                .map(|r| format!(", reason={r:?}"))
                .unwrap_or_default()
        )
    }
}

fn nav_error(py: Python<'_>, e: NavError) -> PyErr {
    match &e {
        NavError::GoalInWall { .. } | NavError::GoalInUnknown { .. } => planning(py, "goal_blocked", &e),
        NavError::NoGlobalPath { .. } => planning(py, "no_path", &e),
        _ => bad_input(e),
    }
}

fn odometry(v: &Bound<'_, PyAny>) -> PyResult<Odometry> {
    let xs: Vec<f64> = v
        .extract()
        .map_err(|_| bad_input("odom: expected (x, y, yaw[, v, omega]) numbers (m, rad, m/s, rad/s)"))?;
    if !(xs.len() == 3 || xs.len() == 5) || xs.iter().any(|x| !x.is_finite()) {
        return Err(bad_input(format!(
            "odom: expected (x, y, yaw) or (x, y, yaw, v, omega) with finite numbers, found {xs:?}"
        )));
    }
    Ok(Odometry {
        pose: navband::geom::Pose2::new(xs[0], xs[1], xs[2]),
        v: xs.get(3).copied().unwrap_or(0.0),
        omega: xs.get(4).copied().unwrap_or(0.0),
    })
}

#[pymethods]
impl Navigator {
    #[new]
    #[pyo3(signature = (*, kinematics = None, footprint = None, costmap = None, nav = None, params_file = None, **params))]
    fn new(
        py: Python<'_>,
        kinematics: Option<&Bound<'_, PyAny>>,
        footprint: Option<&Bound<'_, PyAny>>,
        costmap: Option<PyRef<'_, Costmap>>,
        nav: Option<&Bound<'_, PyDict>>,
        params_file: Option<PathBuf>,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let teb = local::teb_params(py, params_file.as_ref(), params)?;
        let kin = local::kinematics(kinematics, &teb)?;
        let fp = local::footprint(footprint)?;
        let np: NavParams = conv::with_overrides(&NavParams::default(), conv::kwargs_json(nav)?, "nav")?;
        let cm = costmap.map(|c| c.cm.clone());
        let n = lib::Navigator::new(teb, np, kin, fp, cm).map_err(|e| nav_error(py, e))?;
        Ok(Self {
            nav: Mutex::new(n),
            kin,
        })
    }

    /// Sets the goal (x, y, yaw) (m, rad); on a map, a goal inside a wall raises PlanningError.
    fn set_goal(&self, py: Python<'_>, goal: &Bound<'_, PyAny>) -> PyResult<()> {
        let g = conv::pose(goal, "goal")?;
        let mut n = self.nav.lock().unwrap_or_else(|e| e.into_inner());
        n.set_goal(g).map_err(|e| nav_error(py, e))
    }

    /// Plans the route from `start` (x, y, yaw) at time `t` (s) now rather than in the first
    /// update, so that an unreachable goal raises PlanningError at once.
    fn plan_route(&self, py: Python<'_>, start: &Bound<'_, PyAny>, t: f64) -> PyResult<()> {
        let s = conv::pose(start, "start")?;
        py.detach(|| {
            let mut n = self.nav.lock().unwrap_or_else(|e| e.into_inner());
            n.plan_route(s, t)
        })
        .map_err(|e| nav_error(py, e))
    }

    /// One control cycle at time `t` (s): `odom` (x, y, yaw[, v, omega]) and the obstacles seen
    /// now (a list of Obstacle, or an (N, 3 | 5 | 7) array; see TebPlanner.plan). Returns the
    /// Command. The GIL is released while planning.
    #[pyo3(signature = (t, odom, obstacles = None))]
    fn update(
        &self,
        py: Python<'_>,
        t: f64,
        odom: &Bound<'_, PyAny>,
        obstacles: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Command> {
        if !t.is_finite() {
            return Err(bad_input(format!("t: expected a finite time (s), found {t}")));
        }
        let o = odometry(odom)?;
        let obs = crate::obstacle::obstacles(obstacles)?;
        let c = py.detach(|| {
            let mut n = self.nav.lock().unwrap_or_else(|e| e.into_inner());
            n.update(t, &o, &obs)
        });
        let reason = match c.mode {
            Mode::SafeStop(r) => Some(r.to_string()),
            _ => None,
        };
        Ok(Command {
            v: c.v,
            omega: c.omega,
            steering: c.steering,
            mode: c.mode.name(),
            class_id: c.mode.class(),
            reason,
            is_final: c.is_final(),
            mode_value: c.mode,
        })
    }

    /// Caps the band's speed at `limit` (m/s) from the next update on, or lifts the cap (None),
    /// as Nav2's speed limit does; raises ValueError unless finite and at least 0.001 m/s.
    #[pyo3(signature = (limit))]
    fn set_speed_limit(&self, py: Python<'_>, limit: Option<f64>) -> PyResult<()> {
        let mut n = self.nav.lock().unwrap_or_else(|e| e.into_inner());
        n.set_speed_limit(limit).map_err(|e| nav_error(py, e))
    }

    /// Drops the goal; the next command is a safe stop (cancelled).
    fn cancel(&self) {
        self.nav.lock().unwrap_or_else(|e| e.into_inner()).cancel();
    }

    /// Whether `odom` (x, y, yaw[, v, omega]) is at the goal within the tolerances.
    fn goal_reached(&self, odom: &Bound<'_, PyAny>) -> PyResult<bool> {
        let o = odometry(odom)?;
        Ok(self.nav.lock().unwrap_or_else(|e| e.into_inner()).goal_reached(&o))
    }

    /// Counters: cycles, deadline_misses, deadline_stops, safe_stops, oscillation_recoveries,
    /// shrink_horizon_backups, braking_guard_cycles, stall_resets (dict).
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = *self.nav.lock().unwrap_or_else(|e| e.into_inner()).stats();
        conv::to_py(py, &s)
    }

    /// The route the band is seeded along, (N, 2) (m); None before the first plan or without a map.
    #[getter]
    fn route<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        let n = self.nav.lock().unwrap_or_else(|e| e.into_inner());
        n.route().map(|r| {
            let rows: Vec<[f64; 2]> = r.iter().map(|p| [p.x, p.y]).collect();
            conv::array2(py, &rows)
        })
    }

    /// The last cycle's local plan (every candidate), None before the first update.
    #[getter]
    fn last_band(&self) -> Option<Band> {
        let n = self.nav.lock().unwrap_or_else(|e| e.into_inner());
        n.last_cycle().map(|c| Band {
            plan: c.plan.clone(),
            kin: self.kin,
        })
    }
}
