//! The paper's experiments written as files: Table 2 (`table.md`, `table.json`) with Fig. 5-style
//! and x-y-t figures per scenario, and closed-loop runs (each with its metrics, log, figures and
//! replay), on the built-in scenarios or on a scenario file with a map.

use super::band_svg::band_svg;
use super::run_report::write_run;
use super::xyt_svg::xyt_svg;
use crate::eval::paper::{markdown, run_one, Row, SCENARIOS};
use crate::fsio::{create_dir, write_file, WriteError};
use crate::scenario::file::Scenario;
use std::path::Path;

/// Why an experiment could not be run or its report written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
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

/// Runs every built-in scenario for `cycles` cycles, writes `dir/table.md`, `dir/table.json`,
/// and per scenario `dir/NAME-fig5.svg` and `dir/NAME-xyt.svg`; `progress` hears each name.
pub fn write_report(dir: &Path, cycles: usize, progress: &mut dyn FnMut(&str)) -> Result<Vec<Row>, ReportError> {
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
/// (see [`write_run`]); the metrics in order.
pub fn closed_loop(dir: &Path, progress: &mut dyn FnMut(&str)) -> Result<Vec<crate::sim::Metrics>, ReportError> {
    let mut out = Vec::new();
    for (file, text) in SCENARIOS {
        let sc = Scenario::parse(Path::new(file), text)?;
        progress(&sc.name);
        let log = crate::sim::run(&sc, None).map_err(|source| ReportError::Sim {
            file: file.to_string(),
            source,
        })?;
        write_run(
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

/// The main job's scenarios on the real maps of ../shared/data (paths from the repository root):
/// the TurtleBot3 sandbox without and with room for the band, then people walking on the four
/// ROS maps (docs/scenario.md, `walk`).
pub const MAP_SCENARIOS: [&str; 6] = [
    "scenarios/tb3-sandbox.toml",
    "scenarios/tb3-sandbox-fits.toml",
    "scenarios/people/warehouse-aisles.toml",
    "scenarios/people/depot-crossing.toml",
    "scenarios/people/tb3-doorway.toml",
    "scenarios/people/willow-corridor.toml",
];

/// Drives the scenario file at `path` closed-loop on its map, writing the run's files into
/// `dir/NAME/`; None (skipped) when its map file is absent (the shared data is not there).
pub fn drive_on_map(dir: &Path, path: &Path) -> Result<Option<crate::sim::Metrics>, ReportError> {
    let sc = Scenario::load(path)?;
    if let Some(m) = &sc.map {
        if !path.parent().unwrap_or(Path::new(".")).join(m).exists() {
            return Ok(None);
        }
    }
    let cm = sc.costmap(path)?;
    let log = crate::sim::run(&sc, cm.as_ref()).map_err(|source| ReportError::Sim {
        file: path.display().to_string(),
        source,
    })?;
    write_run(
        &dir.join(&sc.name),
        &log,
        cm.as_ref(),
        sc.vehicle.footprint.bounding_radius(),
        sc.planner.obstacles.min_obstacle_dist,
    )?;
    Ok(Some(log.metrics))
}

/// The seeded random batches of the main job: `n` scenarios of each generator (seed 1), the
/// second also with noisy centroids through the tracker, every run with a deadline that cannot
/// bind (1 s per cycle), so the figures are the scenarios' own.
pub const BATCHES: [(
    &str,
    crate::sim::random::Generator,
    crate::scenario::file::PerceptionKind,
); 3] = [
    (
        "mixed",
        crate::sim::random::Generator::Mixed,
        crate::scenario::file::PerceptionKind::GroundTruth,
    ),
    (
        "patterns",
        crate::sim::random::Generator::Patterns,
        crate::scenario::file::PerceptionKind::GroundTruth,
    ),
    (
        "patterns-centroids",
        crate::sim::random::Generator::Patterns,
        crate::scenario::file::PerceptionKind::Centroids,
    ),
];

/// Runs [`BATCHES`] with `n` scenarios each into `dir/batch-LABEL/` (summary.json, runs.json,
/// failed/*.toml); the label and summary of each.
pub fn random_batches(
    dir: &Path,
    n: u64,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<(String, crate::sim::batch::Summary)>, crate::sim::batch::BatchError> {
    use crate::sim::batch;
    let mut out = Vec::new();
    for (label, generator, perception) in BATCHES {
        progress(label);
        let mut jobs = batch::generated_jobs(generator, 1, n)?;
        batch::set_perception(&mut jobs, perception);
        batch::set_deadline(&mut jobs, 1000.0)?;
        let metrics = batch::run_all(&jobs, 0, &|| {});
        batch::write_outputs(&dir.join(format!("batch-{label}")), &jobs, &metrics, false)?;
        out.push((label.to_string(), batch::summarize(&metrics)));
    }
    Ok(out)
}
