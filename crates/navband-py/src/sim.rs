//! The closed loop and batches from Python: the same scenarios, the same metrics dicts (the keys
//! and values of metrics.json / runs.json / summary.json) as `navband run` and `navband batch`.

use crate::conv;
use crate::err::bad_input;
use navband::scenario::file::Scenario;
use navband::sim::batch::{self as runs, Job};
use navband::sim::Metrics;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use std::path::{Path, PathBuf};

/// A scenario from a path (str or os.PathLike), TOML text (a str with a newline) or a dict of the
/// file's tables; its map, if any, is read relative to the file (to the working folder otherwise).
fn scenario(v: &Bound<'_, PyAny>) -> PyResult<(Scenario, PathBuf)> {
    if let Ok(d) = v.cast::<PyDict>() {
        let json = conv::to_json(d.as_any())?;
        let text = toml::to_string(&json).map_err(|e| bad_input(format!("scenario dict: {e}")))?;
        let path = PathBuf::from("<dict>");
        let sc = Scenario::parse(&path, &text).map_err(bad_input)?;
        return Ok((sc, path));
    }
    if let Ok(s) = v.cast::<PyString>() {
        let s: String = s.extract()?;
        if s.contains('\n') {
            let path = PathBuf::from("<string>");
            return Ok((Scenario::parse(&path, &s).map_err(bad_input)?, path));
        }
    }
    let path: PathBuf = v
        .extract()
        .map_err(|_| bad_input("scenario: expected a path, TOML text or a dict"))?;
    if !path.exists() {
        return Err(pyo3::exceptions::PyFileNotFoundError::new_err(format!(
            "{}: no such scenario file",
            path.display()
        )));
    }
    Ok((Scenario::load(&path).map_err(bad_input)?, path))
}

fn job(v: &Bound<'_, PyAny>, params: Option<&Bound<'_, PyDict>>) -> PyResult<Job> {
    let (mut sc, path) = scenario(v)?;
    override_params(&mut sc, params)?;
    let cm = sc.costmap(&path).map_err(bad_input)?;
    Ok((sc, cm))
}

/// Sets teb parameters of the scenario's `[planner]` table by name; unknown names are errors.
fn override_params(sc: &mut Scenario, params: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
    let map = conv::kwargs_json(params)?;
    if map.is_empty() {
        return Ok(());
    }
    let unknown = sc.planner.merge_map_with("params", map, true).map_err(bad_input)?;
    if !unknown.is_empty() {
        return Err(crate::local::unknown_names("params: ", &unknown));
    }
    Ok(())
}

fn metrics_list<'py>(py: Python<'py>, m: &[Metrics]) -> PyResult<Bound<'py, PyAny>> {
    conv::to_py(py, &m)
}

/// Runs one scenario closed-loop (as `navband run`) and returns its metrics (the dict of
/// metrics.json). `deadline_ms` overrides the compute deadline per cycle (ms) (a long one makes
/// the run reproducible on a loaded machine); `params` overrides teb parameters by name; `out`
/// writes the run's files there (metrics.json, log.csv, figures, replay.html). `single_thread`
/// optimises the homotopy candidates in turn, as batch runs do (the result does not change).
#[pyfunction]
#[pyo3(signature = (scenario, *, deadline_ms = None, params = None, out = None, single_thread = false))]
pub fn run<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    deadline_ms: Option<f64>,
    params: Option<&Bound<'py, PyDict>>,
    out: Option<PathBuf>,
    single_thread: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let mut jobs = vec![job(scenario, params)?];
    if let Some(d) = deadline_ms {
        runs::set_deadline(&mut jobs, d).map_err(bad_input)?;
    }
    let (mut sc, cm) = jobs.pop().ok_or_else(|| bad_input("no scenario"))?;
    if single_thread {
        sc.planner.homotopy.enable_multithreading = false;
    }
    let log = py
        .detach(|| navband::sim::run(&sc, cm.as_ref()))
        .map_err(|e| bad_input(format!("{}: {e}", sc.name)))?;
    if let Some(dir) = out {
        navband::report::run_report::write_run(
            &dir,
            &log,
            cm.as_ref(),
            sc.vehicle.footprint.bounding_radius(),
            sc.planner.obstacles.min_obstacle_dist,
        )
        .map_err(bad_input)?;
    }
    conv::to_py(py, &log.metrics)
}

/// Runs many scenarios closed-loop in parallel (as `navband batch`): `scenarios` is a folder of
/// scenario files or a list of scenarios (paths, TOML text, dicts), or `random` seeded random
/// scenarios from `seed` (`generator` "mixed" or "patterns"); `perception` ("ground_truth",
/// "centroids", "costmap") overrides every scenario's. Returns the runs' metrics in order (the
/// dicts of runs.json); `out` also writes summary.json, runs.json and failed/*.toml there. `jobs`
/// threads (0: one per core).
#[pyfunction]
#[pyo3(signature = (scenarios = None, *, random = None, seed = 1, generator = "mixed", perception = None, jobs = 0, deadline_ms = None, params = None, out = None, keep_all = false))]
#[allow(clippy::too_many_arguments)]
pub fn batch<'py>(
    py: Python<'py>,
    scenarios: Option<&Bound<'py, PyAny>>,
    random: Option<u64>,
    seed: u64,
    generator: &str,
    perception: Option<&str>,
    jobs: usize,
    deadline_ms: Option<f64>,
    params: Option<&Bound<'py, PyDict>>,
    out: Option<PathBuf>,
    keep_all: bool,
) -> PyResult<Bound<'py, PyAny>> {
    runs::check_threads(jobs).map_err(|e| bad_input(format!("jobs: {e}")))?;
    let mut list: Vec<Job> = match (scenarios, random) {
        (Some(s), None) => {
            if let Ok(l) = s.cast::<PyList>() {
                l.iter().map(|x| job(&x, None)).collect::<PyResult<_>>()?
            } else {
                let dir: PathBuf = s
                    .extract()
                    .map_err(|_| bad_input("scenarios: expected a folder or a list of scenarios"))?;
                runs::load_dir(&dir).map_err(bad_input)?
            }
        }
        (None, Some(n)) => {
            let g = generator.parse().map_err(|e| bad_input(format!("generator: {e}")))?;
            runs::generated_jobs(g, seed, n).map_err(|e| bad_input(format!("random: {e}")))?
        }
        _ => return Err(bad_input("give either scenarios (a folder or a list) or random=N")),
    };
    if params.is_some() {
        for (sc, _) in &mut list {
            override_params(sc, params)?;
        }
    }
    if let Some(p) = perception {
        runs::set_perception(&mut list, p.parse().map_err(|e| bad_input(format!("perception: {e}")))?);
    }
    if let Some(d) = deadline_ms {
        runs::set_deadline(&mut list, d).map_err(bad_input)?;
    }
    let metrics = py.detach(|| runs::run_all(&list, jobs, &|| {}));
    if let Some(dir) = out {
        runs::write_outputs(&dir, &list, &metrics, keep_all).map_err(bad_input)?;
    }
    metrics_list(py, &metrics)
}

/// The summary of a list of runs' metrics dicts (the dict of summary.json).
#[pyfunction]
pub fn summarize<'py>(py: Python<'py>, runs: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let json = conv::to_json(runs)?;
    let m: Vec<Metrics> =
        serde_json::from_value(json).map_err(|e| bad_input(format!("runs: expected metrics dicts: {e}")))?;
    conv::to_py(py, &runs::summarize(&m))
}

/// The scenario files of a folder that `batch` runs, in its order (sorted; filter-experiment
/// files left out).
#[pyfunction]
pub fn scenario_files(dir: PathBuf) -> PyResult<Vec<PathBuf>> {
    runs::scenario_files(&dir).map_err(bad_input)
}

/// A scenario file as TOML text that runs the same from anywhere: parsed and checked, its map
/// path made absolute (a sweep sends scenarios to workers as text).
#[pyfunction]
pub fn scenario_toml(path: PathBuf) -> PyResult<String> {
    if !path.exists() {
        return Err(pyo3::exceptions::PyFileNotFoundError::new_err(format!(
            "{}: no such scenario file",
            path.display()
        )));
    }
    let mut sc = Scenario::load(&path).map_err(bad_input)?;
    if let Some(m) = &sc.map {
        let file = path.parent().unwrap_or(Path::new(".")).join(m);
        sc.map = Some(std::path::absolute(&file).map_err(|e| bad_input(format!("{}: {e}", file.display())))?);
    }
    toml::to_string(&sc).map_err(bad_input)
}

/// The seeded random scenario number `index` of `seed` (as `navband batch --random` makes it;
/// `generator` "mixed" or "patterns") as TOML text, which `run` takes.
#[pyfunction]
#[pyo3(signature = (seed, index, generator = "mixed"))]
pub fn random_scenario(seed: u64, index: u64, generator: &str) -> PyResult<String> {
    let g: navband::sim::random::Generator = generator.parse().map_err(|e| bad_input(format!("generator: {e}")))?;
    toml::to_string(&g.scenario(seed, index)).map_err(bad_input)
}

/// Times `cycles` warm TEB cycles of a scenario file inside Rust (the bindings' overhead
/// benchmark's reference): returns each cycle's wall time (ms). `planner` is "teb" or "homotopy".
#[pyfunction]
#[pyo3(signature = (scenario, cycles, planner = "teb"))]
pub fn bench_teb_cycles(py: Python<'_>, scenario: PathBuf, cycles: usize, planner: &str) -> PyResult<Vec<f64>> {
    let sc = Scenario::load(Path::new(&scenario)).map_err(bad_input)?;
    let obstacles = sc.predicted_obstacles();
    let field = sc.distance_field(&scenario).map_err(bad_input)?;
    let vias = sc.via_point_list();
    let mut p: Box<dyn navband::teb::LocalPlanner> = match planner {
        "teb" => Box::new(navband::teb::TebPlanner::new(sc.planner.clone()).map_err(bad_input)?),
        "homotopy" => Box::new(navband::homotopy::HomotopyPlanner::new(sc.planner.clone()).map_err(bad_input)?),
        _ => return Err(bad_input("planner: expected \"teb\" or \"homotopy\"")),
    };
    Ok(py.detach(|| {
        let req = sc.request(&obstacles, field.as_ref(), &vias);
        // Each cycle's plan is dropped before the next, as a Python caller's is: the allocator
        // then sees the same pattern in both loops.
        (0..cycles.max(1))
            .map(|_| {
                let t0 = std::time::Instant::now();
                let plan = p.plan_cycle(&req, 0.0);
                let ms = t0.elapsed().as_secs_f64() * 1e3;
                drop(plan);
                ms
            })
            .collect()
    }))
}

/// A robot among the people of an ETH/UCY recording (as `navband crowd`): `pairs` seeded
/// start-goal pairs, each of `variants` ("acv", "acv-inflated", "paper-ca", "frozen"; all when
/// None) on the same pairs, into `out`; `social_force`: people give way to the robot (an
/// interactive crowd, navband's defaults). Returns the dict of `out/summary.json`.
#[pyfunction]
#[pyo3(signature = (file, *, pairs = 20, seed = 1, variants = None, jobs = 0, deadline_ms = 1000.0, replays = 2, social_force = false, out = PathBuf::from("navband-out/crowd")))]
#[allow(clippy::too_many_arguments)]
pub fn crowd<'py>(
    py: Python<'py>,
    file: PathBuf,
    pairs: u64,
    seed: u64,
    variants: Option<Vec<String>>,
    jobs: usize,
    deadline_ms: f64,
    replays: usize,
    social_force: bool,
    out: PathBuf,
) -> PyResult<Bound<'py, PyAny>> {
    use navband::report::crowd_report::{run_crowd, CrowdSpec};
    use navband::sim::crowd::Variant;
    runs::check_threads(jobs).map_err(|e| bad_input(format!("jobs: {e}")))?;
    let variants = match variants {
        None => Variant::ALL.iter().map(|(_, v)| *v).collect(),
        Some(v) => v
            .iter()
            .map(|n| n.parse::<Variant>().map_err(|e| bad_input(format!("variants: {e}"))))
            .collect::<PyResult<_>>()?,
    };
    let spec = CrowdSpec {
        pairs,
        seed,
        variants,
        threads: jobs,
        deadline_ms,
        replays,
        social_force: social_force.then(navband::scenario::file::SocialForce::default),
    };
    // The error becomes its message inside the detached closure: no large value crosses back.
    let report = py
        .detach(|| run_crowd(&file, &spec, &out, &|| {}).map_err(|e| e.to_string()))
        .map_err(bad_input)?;
    conv::to_py(py, &report)
}
