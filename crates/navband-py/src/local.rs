//! The Timed Elastic Band and the homotopy-class planner: teb_local_planner's
//! parameter names as keyword arguments, bands out as numpy arrays.

use crate::conv;
use crate::err::bad_input;
use crate::map::{Costmap, DistanceField};
use crate::obstacle::obstacles;
use navband::geom::Vec2;
use navband::homotopy;
use navband::obstacle::PredictedObstacle;
use navband::teb::{self, LocalPlan, LocalPlanner, Request, TebParams};
use navband::vehicle::{Footprint, Kinematics};
use numpy::ndarray::Array1;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Mutex;

/// teb parameters: defaults, then `params_file` (a teb ROS YAML; keys navband does not use are
/// warned about), then the keyword arguments (an unknown name is an error).
pub fn teb_params(
    py: Python<'_>,
    params_file: Option<&PathBuf>,
    params: Option<&Bound<'_, PyDict>>,
) -> PyResult<TebParams> {
    let mut p = TebParams::default();
    if let Some(f) = params_file {
        let name = f.display().to_string();
        let text = navband::fsio::read_text(f).map_err(bad_input)?;
        let entries = TebParams::yaml_entries(&name, &text).map_err(bad_input)?;
        let has_footprint = entries.contains_key("footprint_model");
        let unknown = p.merge_map(&name, entries).map_err(bad_input)?;
        warn_unknown(py, &name, &unknown)?;
        if has_footprint {
            let msg = format!(
                "{}: footprint_model is not applied through params_file; pass footprint=navband.load_teb_yaml(path)[\"footprint\"]",
                f.display()
            );
            py.import("warnings")?.call_method1("warn", (msg,))?;
        }
    }
    let unknown = p
        .merge_map_with("keyword arguments", conv::kwargs_json(params)?, true)
        .map_err(bad_input)?;
    if !unknown.is_empty() {
        return Err(unknown_names("", &unknown));
    }
    Ok(p)
}

/// A TypeError for keyword names that are not parameters navband uses, with the closest names.
pub fn unknown_names(prefix: &str, unknown: &[String]) -> PyErr {
    let known = TebParams::names();
    let named: Vec<String> = unknown
        .iter()
        .map(|n| match TebParams::check_name("", n, &known) {
            Some(navband::teb::TebParamError::Unknown { hint: Some(h), .. }) => format!("{n} (did you mean {h}?)"),
            Some(_) => n.clone(),
            None => format!("{n} (a teb_local_planner parameter navband does not use)"),
        })
        .collect();
    pyo3::exceptions::PyTypeError::new_err(format!(
        "{prefix}unknown teb parameter(s): {} (navband's names are teb_local_planner's: see navband.teb_defaults())",
        named.join(", ")
    ))
}

fn warn_unknown(py: Python<'_>, source: &str, unknown: &[String]) -> PyResult<()> {
    if unknown.is_empty() {
        return Ok(());
    }
    let msg = format!("{source}: parameters not used by navband: {}", unknown.join(", "));
    py.import("warnings")?.call_method1("warn", (msg,))?;
    Ok(())
}

/// Kinematics from None (differential drive), "diff_drive", "car_like" (with the parameters'
/// min_turning_radius and wheelbase) or a dict `{"type": "car_like", "min_turning_radius": ..., "wheelbase": ...}`.
pub fn kinematics(v: Option<&Bound<'_, PyAny>>, p: &TebParams) -> PyResult<Kinematics> {
    let Some(v) = v else { return Ok(Kinematics::DiffDrive) };
    if let Ok(s) = v.extract::<String>() {
        return match s.as_str() {
            "diff_drive" => Ok(Kinematics::DiffDrive),
            "car_like" => Ok(Kinematics::CarLike {
                min_turning_radius: p.robot.min_turning_radius,
                wheelbase: p.robot.wheelbase,
            }),
            _ => Err(bad_input(format!(
                "kinematics: expected \"diff_drive\", \"car_like\" or a dict, found {s:?}"
            ))),
        };
    }
    serde_json::from_value(conv::to_json(v)?).map_err(|e| bad_input(format!("kinematics: {e}")))
}

/// A footprint from None (a point), a radius (m) or a dict in teb's footprint models
/// (`{"type": "circular", "radius": 0.2}`, two_circles, line, polygon).
pub fn footprint(v: Option<&Bound<'_, PyAny>>) -> PyResult<Footprint> {
    let Some(v) = v else { return Ok(Footprint::Point) };
    if let Ok(r) = v.extract::<f64>() {
        if !(r.is_finite() && r >= 0.0) {
            return Err(bad_input(format!("footprint: expected a radius >= 0 (m), found {r}")));
        }
        return Ok(Footprint::Circular { radius: r });
    }
    let f: Footprint = serde_json::from_value(conv::to_json(v)?).map_err(|e| bad_input(format!("footprint: {e}")))?;
    f.check()
        .map_err(|(_, expected)| bad_input(format!("footprint: expected {expected}")))?;
    Ok(f)
}

/// What a plan call carries across the GIL release.
struct Inputs {
    start: navband::geom::Pose2,
    goal: navband::geom::Pose2,
    start_vel: (f64, f64),
    obstacles: Vec<PredictedObstacle>,
    via: Vec<Vec2>,
    initial: Option<Vec<Vec2>>,
}

#[allow(clippy::too_many_arguments)]
fn inputs(
    start: &Bound<'_, PyAny>,
    goal: &Bound<'_, PyAny>,
    obstacles_arg: Option<&Bound<'_, PyAny>>,
    via: Option<&Bound<'_, PyAny>>,
    start_vel: (f64, f64),
    initial_path: Option<&Bound<'_, PyAny>>,
) -> PyResult<Inputs> {
    if !(start_vel.0.is_finite() && start_vel.1.is_finite()) {
        return Err(bad_input("start_vel: expected finite (v m/s, omega rad/s)"));
    }
    Ok(Inputs {
        start: conv::pose(start, "start")?,
        goal: conv::pose(goal, "goal")?,
        start_vel,
        obstacles: obstacles(obstacles_arg)?,
        via: via.map(|v| conv::points(v, "via")).transpose()?.unwrap_or_default(),
        initial: initial_path.map(|v| conv::points(v, "initial_path")).transpose()?,
    })
}

/// The walls for a plan: a DistanceField, or a Costmap (turned into one on every call).
enum Walls<'a> {
    None,
    Field(&'a navband::map::DistanceField),
    Owned(navband::map::DistanceField),
}

fn walls<'a>(v: &'a Option<Bound<'_, PyAny>>) -> PyResult<Walls<'a>> {
    let Some(v) = v else { return Ok(Walls::None) };
    if v.is_none() {
        return Ok(Walls::None);
    }
    if let Ok(f) = v.cast::<DistanceField>() {
        // Frozen classes hand out shared references that live as long as the object.
        let f: &'a DistanceField = f.get();
        return Ok(Walls::Field(&f.field));
    }
    if let Ok(c) = v.cast::<Costmap>() {
        return Ok(Walls::Owned(navband::map::DistanceField::from_costmap(
            &c.get().cm,
            true,
        )));
    }
    Err(bad_input(
        "distance_field: expected a navband.DistanceField or a navband.Costmap",
    ))
}

/// A local planner of either kind behind one lock, with the vehicle it plans for.
pub struct Local<P> {
    planner: Mutex<P>,
    kin: Kinematics,
    footprint: Footprint,
}

impl<P: LocalPlanner> Local<P> {
    #[allow(clippy::too_many_arguments)]
    fn plan(
        &self,
        py: Python<'_>,
        start: &Bound<'_, PyAny>,
        goal: &Bound<'_, PyAny>,
        obstacles: Option<&Bound<'_, PyAny>>,
        via: Option<&Bound<'_, PyAny>>,
        distance_field: Option<Bound<'_, PyAny>>,
        start_vel: (f64, f64),
        initial_path: Option<&Bound<'_, PyAny>>,
        now: f64,
        cycles: usize,
    ) -> PyResult<Band> {
        if cycles == 0 {
            return Err(bad_input("cycles: expected at least 1"));
        }
        if !now.is_finite() {
            return Err(bad_input("now: expected a finite time (s)"));
        }
        let inp = inputs(start, goal, obstacles, via, start_vel, initial_path)?;
        let w = walls(&distance_field)?;
        let field = match &w {
            Walls::None => None,
            Walls::Field(f) => Some(*f),
            Walls::Owned(f) => Some(f),
        };
        let kin = self.kin;
        let fp = self.footprint.clone();
        let plan = py.detach(|| {
            let req = Request::new(inp.start, inp.goal)
                .with_start_vel(inp.start_vel.0, inp.start_vel.1)
                .with_obstacles(&inp.obstacles)
                .with_vehicle(kin, fp)
                .with_field(field)
                .with_via_points(&inp.via)
                .with_initial_path(inp.initial.as_deref());
            let mut p = self.planner.lock().unwrap_or_else(|e| e.into_inner());
            teb::run_cycles(&mut *p, &req, now, cycles).last
        });
        Ok(Band { plan, kin })
    }

    fn reset(&self) {
        self.planner.lock().unwrap_or_else(|e| e.into_inner()).reset();
    }

    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let p = self.planner.lock().unwrap_or_else(|e| e.into_inner());
        conv::to_py(py, p.params())
    }
}

/// One Timed Elastic Band, warm-started from call to call (teb_local_planner without homotopy
/// classes). Keyword arguments are teb's parameter names (max_vel_x (m/s), acc_lim_x (m/s²),
/// dt_ref (s), min_obstacle_dist (m), weight_optimaltime, ...); `params_file` reads a teb ROS
/// YAML first; `kinematics` and `footprint` describe the vehicle. One planner per thread.
#[pyclass(module = "navband", frozen)]
pub struct TebPlanner {
    local: Local<teb::TebPlanner>,
}

/// Bands in several homotopy classes optimised in parallel, the cheapest selected with teb's
/// hysteresis (teb_local_planner with enable_homotopy_class_planning); the same arguments as
/// TebPlanner, plus the homotopy parameters (max_number_classes, selection_cost_hysteresis, ...).
#[pyclass(module = "navband", frozen)]
pub struct HomotopyPlanner {
    local: Local<homotopy::HomotopyPlanner>,
}

macro_rules! local_planner_methods {
    ($ty:ident, $lib:ty) => {
        #[pymethods]
        impl $ty {
            #[new]
            #[pyo3(signature = (*, kinematics = None, footprint = None, params_file = None, **params))]
            fn new(
                py: Python<'_>,
                kinematics: Option<&Bound<'_, PyAny>>,
                footprint: Option<&Bound<'_, PyAny>>,
                params_file: Option<PathBuf>,
                params: Option<&Bound<'_, PyDict>>,
            ) -> PyResult<Self> {
                let p = teb_params(py, params_file.as_ref(), params)?;
                let kin = self::kinematics(kinematics, &p)?;
                let footprint = self::footprint(footprint)?;
                let planner = <$lib>::new(p).map_err(bad_input)?;
                Ok(Self {
                    local: Local {
                        planner: Mutex::new(planner),
                        kin,
                        footprint,
                    },
                })
            }

            /// Plans a band from `start` (x, y, yaw) to `goal` (x, y, yaw) (m, rad) among
            /// `obstacles` (a list of Obstacle, or an (N, 3 | 5 | 7) array x, y, radius[, vx, vy[,
            /// ax, ay]]), through `via` points ((N, 2), m), away from the walls of
            /// `distance_field` (a DistanceField, or a Costmap converted on every call), from
            /// `start_vel` (v m/s, omega rad/s), seeded along `initial_path` ((N, 2), m), at time
            /// `now` (s). `cycles` warm-started cycles are run on the same request (as
            /// `navband optimize --cycles`); the band of the last is returned. The GIL is
            /// released while planning.
            #[pyo3(signature = (start, goal, *, obstacles = None, via = None, distance_field = None, start_vel = (0.0, 0.0), initial_path = None, now = 0.0, cycles = 1))]
            #[allow(clippy::too_many_arguments)]
            fn plan(
                &self,
                py: Python<'_>,
                start: &Bound<'_, PyAny>,
                goal: &Bound<'_, PyAny>,
                obstacles: Option<&Bound<'_, PyAny>>,
                via: Option<&Bound<'_, PyAny>>,
                distance_field: Option<Bound<'_, PyAny>>,
                start_vel: (f64, f64),
                initial_path: Option<&Bound<'_, PyAny>>,
                now: f64,
                cycles: usize,
            ) -> PyResult<Band> {
                self.local.plan(
                    py,
                    start,
                    goal,
                    obstacles,
                    via,
                    distance_field,
                    start_vel,
                    initial_path,
                    now,
                    cycles,
                )
            }

            /// Forgets every warm-start band.
            fn reset(&self) {
                self.local.reset()
            }

            /// The parameters in force (teb's flat names).
            #[getter]
            fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
                self.local.params(py)
            }
        }
    };
}

local_planner_methods!(TebPlanner, teb::TebPlanner);
local_planner_methods!(HomotopyPlanner, homotopy::HomotopyPlanner);

/// A local plan: the selected band (`poses` (N, 3), `dt` (N-1,), `times` (N,)), its `status`
/// ("ok" or "infeasible") and `reason`, `figures`, and every candidate (`candidates`, `classes`).
#[pyclass(module = "navband", frozen)]
pub struct Band {
    pub(crate) plan: LocalPlan,
    pub(crate) kin: Kinematics,
}

#[pymethods]
impl Band {
    /// Poses x, y, yaw (m, rad): (N, 3) float64.
    #[getter]
    fn poses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        conv::poses_array(py, &self.plan.best().band.poses)
    }
    /// Time intervals between consecutive poses (s): (N-1,) float64.
    #[getter]
    fn dt<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Array1::from(self.plan.best().band.dts.clone()).into_pyarray(py)
    }
    /// Time of each pose from the start (s): (N,) float64.
    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let mut t = 0.0;
        let mut ts = vec![0.0];
        for dt in &self.plan.best().band.dts {
            t += dt;
            ts.push(t);
        }
        Array1::from(ts).into_pyarray(py)
    }
    /// The trajectory as `navband optimize --json` prints it: (N, 4) rows.
    #[getter]
    fn trajectory<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        conv::array2(py, &self.plan.best().trajectory())
    }
    /// "ok", or "infeasible" (a limit or the clearance does not hold; see `reason`).
    #[getter]
    fn status(&self) -> &'static str {
        self.plan.best().status.as_str()
    }
    /// Why the band is infeasible, in words; None when it is feasible.
    #[getter]
    fn reason(&self) -> Option<String> {
        self.plan.best().status.infeasibility().map(|r| r.to_string())
    }
    /// The infeasibility with its figures as a dict; None when feasible.
    #[getter]
    fn infeasibility<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        conv::to_py(py, &self.plan.best().status.infeasibility())
    }
    /// Duration of the band (s).
    #[getter]
    fn duration_s(&self) -> f64 {
        self.plan.best().band.duration()
    }
    /// Figures of the band: min_clearance_m, min_predicted_clearance_m, max_speed_mps, ... (dict).
    #[getter]
    fn figures<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        conv::to_py(py, &self.plan.best().figures)
    }
    /// Homotopy classes among the candidates.
    #[getter]
    fn classes(&self) -> usize {
        self.plan.classes()
    }
    /// Index of the selected candidate in `candidates`.
    #[getter]
    fn selected(&self) -> usize {
        self.plan.selected
    }
    /// Every candidate: dicts with id, cost, initial_plan_class, status, duration_s, poses (N, 3).
    #[getter]
    fn candidates<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.plan
            .candidates
            .iter()
            .map(|c| {
                let d = PyDict::new(py);
                d.set_item("id", c.id)?;
                d.set_item("cost", c.cost)?;
                d.set_item("initial_plan_class", c.initial)?;
                d.set_item("status", c.plan.status.as_str())?;
                d.set_item("duration_s", c.plan.band.duration())?;
                d.set_item("poses", conv::poses_array(py, &c.plan.band.poses))?;
                Ok(d)
            })
            .collect()
    }
    /// The command to send now: (v m/s, omega rad/s, steering rad or None).
    fn command(&self) -> (f64, f64, Option<f64>) {
        self.plan.best().command(self.kin)
    }
    fn __len__(&self) -> usize {
        self.plan.best().band.len()
    }
    fn __repr__(&self) -> String {
        let b = self.plan.best();
        format!(
            "Band(status={:?}, {} poses, duration_s={:.3}, classes={})",
            b.status.as_str(),
            b.band.len(),
            b.band.duration(),
            self.plan.classes()
        )
    }
}

/// Reads a teb_local_planner ROS parameter YAML (under `TebLocalPlannerROS:` or at the top level)
/// into a dict of the parameters navband uses (pass it as `TebPlanner(**d)`), its
/// `footprint_model` as `"footprint"`; teb keys navband does not use are warned about, and a key
/// neither has is a ValueError naming the closest one.
#[pyfunction]
pub fn load_teb_yaml<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyAny>> {
    let name = path.display().to_string();
    let text = navband::fsio::read_text(&path).map_err(bad_input)?;
    let entries = TebParams::yaml_entries(&name, &text).map_err(bad_input)?;
    let footprint = TebParams::footprint_model(&name, &entries).map_err(bad_input)?;
    let unknown = TebParams::default()
        .merge_map(&name, entries.clone())
        .map_err(bad_input)?;
    warn_unknown(py, &name, &unknown)?;
    let mut known: serde_json::Map<_, _> = entries
        .into_iter()
        .filter(|(k, _)| !unknown.contains(k) && k != "footprint_model")
        .collect();
    if let Some(f) = footprint {
        known.insert(
            "footprint".into(),
            serde_json::to_value(f).map_err(|e| bad_input(format!("{name}: footprint_model: {e}")))?,
        );
    }
    conv::to_py(py, &known)
}

/// Every teb parameter navband uses with its default (teb_local_planner's `.cfg` defaults).
#[pyfunction]
pub fn teb_defaults<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
    conv::to_py(py, &TebParams::default())
}
