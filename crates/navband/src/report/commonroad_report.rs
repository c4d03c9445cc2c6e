//! CommonRoad scenarios as files: every scenario of a folder driven with each prediction
//! (vehicle 2, a deadline that cannot bind, so the same bytes on any machine), each solution
//! written where every planning problem was solved (`<scenario>-<prediction>.xml`), a figure of
//! each drive (`<scenario>-<prediction>.svg`), the replay page of its first planning problem
//! (`<scenario>-<prediction>.html`), and the summaries (summary.json); and the batch of
//! `navband commonroad-batch` (one row per file, an unreadable file a row with its reason).

use crate::scenario::commonroad::{self, vehicle, CrError, CrScenario};
use crate::sim::commonroad::{solve, CrOptions, CrPrediction, CrStatus, CrSummary};
use std::path::{Path, PathBuf};

/// Why the report could not be made.
#[derive(Debug, thiserror::Error)]
pub enum CommonRoadReportError {
    /// A scenario is unreadable.
    #[error(transparent)]
    Scenario(#[from] CrError),
    /// An output could not be written.
    #[error(transparent)]
    Write(#[from] crate::fsio::WriteError),
}

/// One scenario under one prediction.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CommonRoadRow {
    /// The file's stem.
    pub scenario: String,
    /// The prediction.
    pub prediction: CrPrediction,
    /// The via-point spacing along the lane route (m; <= 0: none, the default).
    pub viapoint_sep: f64,
    /// The solution file, relative to the report folder, when written.
    pub solution: Option<String>,
    /// The figure of the drive, relative to the report folder.
    pub figure: String,
    /// The replay page of the first planning problem's drive, relative to the report folder
    /// (None for a scenario without planning problems).
    pub replay: Option<String>,
    /// What the drive measured.
    pub summary: CrSummary,
}

/// The CommonRoad scenario files of `dir` (`*.xml` not starting with `sol_`), sorted; None when
/// the folder is absent.
pub fn scenario_files(dir: &Path) -> Option<Vec<PathBuf>> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension().is_some_and(|x| x == "xml")
                && p.file_name().is_some_and(|n| !n.to_string_lossy().starts_with("sol_"))
        })
        .collect();
    v.sort();
    Some(v)
}

/// Drives `sc` (the file's stem `stem`) under `opts` and writes its solution (when solved) and
/// its figure into `out`.
fn drive_into(
    out: &Path,
    sc: &CrScenario,
    stem: &str,
    opts: &CrOptions,
) -> Result<CommonRoadRow, CommonRoadReportError> {
    let tag = if opts.viapoint_sep > 0.0 {
        format!("{}-via{}m", opts.prediction.name(), opts.viapoint_sep)
    } else {
        opts.prediction.name().to_string()
    };
    let (summary, xml) = solve(sc, opts);
    let solution = match xml {
        Some(x) => {
            let name = crate::fsio::safe_file_name(&format!("{stem}-{tag}.xml"));
            crate::fsio::write_file(&out.join(&name), x.as_bytes())?;
            Some(name)
        }
        None => None,
    };
    let figure = crate::fsio::safe_file_name(&format!("{stem}-{tag}.svg"));
    let svg = super::commonroad_svg::commonroad_svg(sc, &opts.vehicle, opts.prediction, &summary);
    crate::fsio::write_file(&out.join(&figure), svg.as_bytes())?;
    let replay = match summary.problems.first() {
        Some(run) => {
            let name = crate::fsio::safe_file_name(&format!("{stem}-{tag}.html"));
            let page = super::commonroad_replay::commonroad_replay_html(sc, &opts.vehicle, opts.prediction, run);
            crate::fsio::write_file(&out.join(&name), page.as_bytes())?;
            Some(name)
        }
        None => None,
    };
    Ok(CommonRoadRow {
        scenario: stem.to_string(),
        prediction: opts.prediction,
        viapoint_sep: opts.viapoint_sep,
        solution,
        figure,
        replay,
        summary,
    })
}

/// A file's stem, or "scenario".
fn stem_of(f: &Path) -> String {
    f.file_stem()
        .map_or_else(|| "scenario".to_string(), |s| s.to_string_lossy().to_string())
}

/// Drives every file of `files` with every prediction, and with the recorded one again with
/// via-points every metre along the lane route (`--viapoint-sep 1`), and writes the solutions,
/// figures and summary.json into `out`.
pub fn write_report(out: &Path, files: &[PathBuf]) -> Result<Vec<CommonRoadRow>, CommonRoadReportError> {
    crate::fsio::create_dir(out)?;
    let mut rows = Vec::new();
    for f in files {
        let sc = commonroad::read(f)?;
        let stem = stem_of(f);
        for (_, prediction) in CrPrediction::ALL {
            rows.push(drive_into(
                out,
                &sc,
                &stem,
                &CrOptions::new(vehicle::VEHICLES[1], prediction),
            )?);
        }
        let via = CrOptions {
            viapoint_sep: 1.0,
            ..CrOptions::new(vehicle::VEHICLES[1], CrPrediction::Recorded)
        };
        rows.push(drive_into(out, &sc, &stem, &via)?);
    }
    crate::fsio::write_json(&out.join("summary.json"), &rows)?;
    Ok(rows)
}

/// One file of a batch.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BatchRow {
    /// The file.
    pub file: String,
    /// Its stem.
    pub scenario: String,
    /// `solved`, the first failure's kind, or `unreadable`.
    pub status: String,
    /// Why it is not solved: each failed problem's outcome, or the read error; None when solved.
    pub reason: Option<String>,
    /// The step each problem reached its goal at.
    pub goal_reached_step: Vec<Option<i64>>,
    /// Smallest clearance to another road user (m).
    pub min_clearance_m: Option<f64>,
    /// Cycle compute times (ms); None for an unreadable file.
    pub plan_ms: Option<crate::stats::Summary>,
    /// Scenario time driven over the planning time summed ([`CrSummary::realtime_factor`]).
    pub realtime_factor: Option<f64>,
    /// The solution file (relative to the output folder), when solved.
    pub solution: Option<String>,
    /// The figure (relative to the output folder), when the file was read.
    pub figure: Option<String>,
    /// The replay page of its first planning problem (relative to the output folder), when the
    /// file was read.
    pub replay: Option<String>,
}

/// The failed problems of `s`, those that failed alike together ("problems 100, 101: no lane
/// leads …"), in the order of their first.
fn failures(s: &CrSummary) -> Vec<String> {
    let mut groups: Vec<(String, Vec<i64>)> = Vec::new();
    for p in s
        .problems
        .iter()
        .filter(|p| !matches!(p.status, CrStatus::Reached { .. }))
    {
        let why = p.status.to_string();
        match groups.iter_mut().find(|g| g.0 == why) {
            Some(g) => g.1.push(p.problem_id),
            None => groups.push((why, vec![p.problem_id])),
        }
    }
    groups
        .into_iter()
        .map(|(why, ids)| {
            let ids: Vec<String> = ids.iter().map(ToString::to_string).collect();
            let word = if ids.len() == 1 { "problem" } else { "problems" };
            format!("{word} {}: {why}", ids.join(", "))
        })
        .collect()
}

/// Every file of `files` driven under `opts` on `threads` worker threads (0: one per core), the
/// solutions and figures written into `out` with `batch.json` (the rows, in the order of
/// `files`); `tick` is called after each file. A file that cannot be read is a row with its
/// reason, not an error.
pub fn run_batch(
    out: &Path,
    files: &[PathBuf],
    opts: &CrOptions,
    threads: usize,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<BatchRow>, CommonRoadReportError> {
    use rayon::prelude::*;
    crate::fsio::create_dir(out)?;
    let work = || {
        files
            .par_iter()
            .map(|f| {
                let stem = stem_of(f);
                let row = match commonroad::read(f) {
                    Err(e) => BatchRow {
                        file: f.display().to_string(),
                        scenario: stem,
                        status: "unreadable".into(),
                        reason: Some(e.to_string()),
                        goal_reached_step: Vec::new(),
                        min_clearance_m: None,
                        plan_ms: None,
                        realtime_factor: None,
                        solution: None,
                        figure: None,
                        replay: None,
                    },
                    Ok(sc) => {
                        let r = drive_into(out, &sc, &stem, opts)?;
                        let failed = failures(&r.summary);
                        BatchRow {
                            file: f.display().to_string(),
                            scenario: stem,
                            status: r.summary.status.clone(),
                            reason: (!failed.is_empty()).then(|| failed.join("; ")),
                            goal_reached_step: r.summary.goal_reached_step.clone(),
                            min_clearance_m: r.summary.min_clearance_m,
                            plan_ms: Some(r.summary.plan_ms),
                            realtime_factor: r.summary.realtime_factor,
                            solution: r.solution,
                            figure: Some(r.figure),
                            replay: r.replay,
                        }
                    }
                };
                tick();
                Ok(row)
            })
            .collect::<Vec<Result<BatchRow, CommonRoadReportError>>>()
    };
    let rows = crate::sim::batch::in_pool(threads, files.len(), work);
    let rows = rows.into_iter().collect::<Result<Vec<_>, _>>()?;
    crate::fsio::write_json(&out.join("batch.json"), &rows)?;
    Ok(rows)
}
