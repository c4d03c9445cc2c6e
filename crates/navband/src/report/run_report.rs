//! The files of a run: `metrics.json`, `log.csv`, `run.svg` (the map view), `timeseries.svg`,
//! `xyt.svg` and `replay.html`, each written whole or not at all.

use super::replay::replay_html;
use super::run_svg::{driven_band, run_svg, run_timeseries_svg, true_obstacles, wall_rects};
use super::xyt_svg::xyt_svg;
use crate::fsio::{create_dir, write_file, write_json, WriteError};
use crate::map::Costmap;
use crate::sim::RunLog;
use std::path::Path;

/// Writes the files of `log` into `dir` (created); `radius` is the footprint's bounding radius
/// and `safety` min_obstacle_dist (m).
pub fn write_run(
    dir: &Path,
    log: &RunLog,
    costmap: Option<&Costmap>,
    radius: f64,
    safety: f64,
) -> Result<(), WriteError> {
    create_dir(dir)?;
    let walls = costmap.map(wall_rects).unwrap_or_default();
    let n = log.cycles.len();
    let moments: Vec<usize> = if n == 0 {
        vec![]
    } else {
        vec![n / 5, n / 2, (4 * n) / 5]
    };
    let write = |name: &str, body: &[u8]| write_file(&dir.join(name), body);
    write_json(&dir.join("metrics.json"), &log.metrics)?;
    write("log.csv", log.csv().as_bytes())?;
    write("run.svg", run_svg(log, &walls, safety, &moments).as_bytes())?;
    write("timeseries.svg", run_timeseries_svg(log).as_bytes())?;
    let driven = driven_band(log, 10);
    write(
        "xyt.svg",
        xyt_svg(&log.metrics.scenario, &driven, &[], &true_obstacles(log)).as_bytes(),
    )?;
    write("replay.html", replay_html(log, &walls, radius, safety).as_bytes())?;
    Ok(())
}
