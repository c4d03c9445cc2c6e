//! The paper's motion-planning experiments (its Table 2 and Fig. 5): the static,
//! constant-velocity and constant-acceleration scenarios (and all three obstacles together, and
//! teb's test_optim set-up) planned with the homotopy-class planner, warm-started over a number
//! of cycles from the fixed start; a table beside the paper's figures and Fig. 5-style figures.

use crate::fsio::{create_dir, write_file, WriteError};
use crate::homotopy::HomotopyPlanner;
use crate::report::band_svg::band_svg;
use crate::report::xyt_svg::xyt_svg;
use crate::scenario::file::Scenario;
use crate::stats::percentile;
use crate::teb::{run_cycles, LocalPlan};
use serde::Serialize;
use std::path::Path;

/// The built-in scenario files: (file name, text).
pub const SCENARIOS: [(&str, &str); 5] = [
    ("paper-static.toml", include_str!("../../scenarios/paper-static.toml")),
    (
        "paper-constant-velocity.toml",
        include_str!("../../scenarios/paper-constant-velocity.toml"),
    ),
    (
        "paper-constant-acceleration.toml",
        include_str!("../../scenarios/paper-constant-acceleration.toml"),
    ),
    ("paper-all.toml", include_str!("../../scenarios/paper-all.toml")),
    ("test-optim.toml", include_str!("../../scenarios/test-optim.toml")),
];

/// The paper's Table 2 figures: (states, trajectory duration (s), cycle time (ms) on a 1.8 GHz
/// dual core) for the static, constant-velocity and constant-acceleration scenarios.
pub const PAPER: [(&str, usize, f64, f64); 3] = [
    ("paper-static", 81, 20.14, 14.91),
    ("paper-constant-velocity", 75, 19.22, 23.1),
    ("paper-constant-acceleration", 85, 21.12, 27.32),
];

/// One row of the table.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// Scenario name.
    pub scenario: String,
    /// Status of the selected band.
    pub status: String,
    /// Candidate classes in the last cycle.
    pub classes: usize,
    /// Poses ("states") of the selected band.
    pub states: usize,
    /// Its duration (s).
    pub duration_s: f64,
    /// Median cycle time (ms).
    pub cycle_ms_median: f64,
    /// 90th-percentile cycle time (ms).
    pub cycle_ms_p90: f64,
    /// Dense clearance over time from the predicted obstacles (m).
    pub min_predicted_clearance_m: f64,
    /// Largest relative limit excess.
    pub limit_violation: f64,
    /// The paper's states, duration (s) and cycle time (ms), where it gives them.
    pub paper: Option<(usize, f64, f64)>,
}

/// Why an experiment could not be run or written.
#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    /// A built-in scenario did not parse.
    #[error(transparent)]
    Scenario(#[from] crate::scenario::file::ScenarioError),
    /// Its planner parameters were refused.
    #[error(transparent)]
    Params(#[from] crate::teb::TebParamError),
    /// The simulator refused it.
    #[error("{file}: {source}")]
    Sim {
        /// The scenario.
        file: String,
        /// Why.
        source: crate::sim::SimError,
    },
    /// An output could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// Runs one scenario for `cycles` warm-started cycles; the row and the last cycle's plan.
pub fn run_one(sc: &Scenario, cycles: usize) -> Result<(Row, LocalPlan), crate::teb::TebParamError> {
    let obstacles = sc.predicted_obstacles();
    let vias = sc.via_point_list();
    let req = sc.request(&obstacles, None, &vias);
    let mut planner = HomotopyPlanner::new(sc.planner.clone())?;
    let timed = run_cycles(&mut planner, &req, 0.0, cycles);
    let (out, mut ms) = (timed.last, timed.ms);
    ms.sort_by(f64::total_cmp);
    let q = |p: f64| percentile(&ms, p);
    let best = out.best();
    let row = Row {
        scenario: sc.name.clone(),
        status: best.status.as_str().into(),
        classes: out.classes(),
        states: best.band.len(),
        duration_s: best.band.duration(),
        cycle_ms_median: q(0.5),
        cycle_ms_p90: q(0.9),
        min_predicted_clearance_m: best.figures.min_predicted_clearance_m,
        limit_violation: best.figures.limit_violation,
        paper: PAPER.iter().find(|p| p.0 == sc.name).map(|&(_, s, d, c)| (s, d, c)),
    };
    Ok((row, out))
}

/// The table as Markdown.
pub fn markdown(rows: &[Row]) -> String {
    let mut s = String::from(
        "| scenario | status | classes | states (paper) | duration [s] (paper) | cycle median [ms] (paper) | predicted clearance [m] | limit violation |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for r in rows {
        let (ps, pd, pc) = match r.paper {
            Some((a, b, c)) => (a.to_string(), format!("{b:.2}"), format!("{c:.2}")),
            None => ("-".into(), "-".into(), "-".into()),
        };
        s += &format!(
            "| {} | {} | {} | {} ({ps}) | {:.2} ({pd}) | {:.2} ({pc}) | {:.3} | {:.4} |\n",
            r.scenario,
            r.status,
            r.classes,
            r.states,
            r.duration_s,
            r.cycle_ms_median,
            r.min_predicted_clearance_m,
            r.limit_violation
        );
    }
    s
}

/// Runs every built-in scenario for `cycles` cycles, writes `dir/table.md`, `dir/table.json`,
/// and per scenario `dir/NAME-fig5.svg` and `dir/NAME-xyt.svg`; `progress` hears each name.
pub fn write_report(dir: &Path, cycles: usize, progress: &mut dyn FnMut(&str)) -> Result<Vec<Row>, EvalError> {
    create_dir(dir)?;
    let mut rows = Vec::new();
    for (file, text) in SCENARIOS {
        let sc = Scenario::parse(Path::new(file), text)?;
        progress(&sc.name);
        let (row, out) = run_one(&sc, cycles)?;
        let obstacles = sc.predicted_obstacles();
        let alts: Vec<&crate::teb::Band> = out
            .candidates
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != out.selected)
            .map(|(_, c)| &c.plan.band)
            .collect();
        let best = &out.best().band;
        let write = |name: String, body: String| {
            let path = dir.join(name);
            write_file(&path, body.as_bytes())
        };
        write(
            format!("{}-fig5.svg", sc.name),
            band_svg(
                &sc.name,
                best,
                &alts,
                &obstacles,
                sc.planner.obstacles.min_obstacle_dist,
            ),
        )?;
        write(
            format!("{}-xyt.svg", sc.name),
            xyt_svg(&sc.name, best, &alts, &obstacles),
        )?;
        rows.push(row);
    }
    let md = format!(
        "# navband: the paper's motion-planning experiments\n\n{} warm-started cycles per scenario, homotopy-class planner (5 classes), teb's default limits.\n\n{}",
        cycles,
        markdown(&rows)
    );
    write_file(&dir.join("table.md"), md.as_bytes())?;
    crate::fsio::write_json(&dir.join("table.json"), &rows)?;
    Ok(rows)
}

/// The paper's motion-planning scenarios driven closed-loop (static, constant velocity,
/// constant acceleration, then all three and test_optim): each run's files into `dir/NAME/`
/// (see [`crate::report::run_report::write_run`]); the metrics in order.
pub fn closed_loop(dir: &Path, progress: &mut dyn FnMut(&str)) -> Result<Vec<crate::sim::Metrics>, EvalError> {
    let mut out = Vec::new();
    for (file, text) in SCENARIOS {
        let sc = Scenario::parse(Path::new(file), text)?;
        progress(&sc.name);
        let log = crate::sim::run(&sc, None).map_err(|source| EvalError::Sim {
            file: file.to_string(),
            source,
        })?;
        crate::report::run_report::write_run(
            &dir.join(&sc.name),
            &log,
            None,
            sc.vehicle.footprint.bounding_radius(),
            sc.planner.obstacles.min_obstacle_dist,
        )?;
        out.push(log.metrics);
    }
    Ok(out)
}

/// Drives the scenario file at `path` closed-loop on its map, writing the run's files into
/// `dir/NAME/`; None (skipped) when its map file is absent (the shared data is not there).
pub fn drive_on_map(dir: &Path, path: &Path) -> Result<Option<crate::sim::Metrics>, EvalError> {
    let sc = Scenario::load(path)?;
    if let Some(m) = &sc.map {
        if !path.parent().unwrap_or(Path::new(".")).join(m).exists() {
            return Ok(None);
        }
    }
    let cm = sc.costmap(path)?;
    let log = crate::sim::run(&sc, cm.as_ref()).map_err(|source| EvalError::Sim {
        file: path.display().to_string(),
        source,
    })?;
    crate::report::run_report::write_run(
        &dir.join(&sc.name),
        &log,
        cm.as_ref(),
        sc.vehicle.footprint.bounding_radius(),
        sc.planner.obstacles.min_obstacle_dist,
    )?;
    Ok(Some(log.metrics))
}
