//! CommonRoad scenarios as files: every scenario of a folder driven with the recorded and the
//! constant-velocity prediction (vehicle 2, a deadline that cannot bind, so the same bytes on any
//! machine), each solution written where every planning problem was solved
//! (`<scenario>-<prediction>.xml`), and the summaries (summary.json).

use crate::scenario::commonroad::{self, vehicle, CrError};
use crate::sim::commonroad::{solve, CrOptions, CrPrediction, CrSummary};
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
    /// The solution file, relative to the report folder, when written.
    pub solution: Option<String>,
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

/// Drives every file of `files` with both predictions and writes the solutions and summary.json
/// into `out`.
pub fn write_report(out: &Path, files: &[PathBuf]) -> Result<Vec<CommonRoadRow>, CommonRoadReportError> {
    crate::fsio::create_dir(out)?;
    let mut rows = Vec::new();
    for f in files {
        let sc = commonroad::read(f)?;
        let stem = f.file_stem().map_or(String::new(), |s| s.to_string_lossy().to_string());
        for (tag, prediction) in CrPrediction::ALL {
            let opts = CrOptions {
                vehicle: vehicle::VEHICLES[1],
                prediction,
                resolution: 0.2,
                deadline_ms: 1e5,
                planner: crate::nav::LocalPlannerKind::Homotopy,
            };
            let (summary, xml) = solve(&sc, &opts);
            let solution = match xml {
                Some(x) => {
                    let name = crate::fsio::safe_file_name(&format!("{stem}-{tag}.xml"));
                    crate::fsio::write_file(&out.join(&name), x.as_bytes())?;
                    Some(name)
                }
                None => None,
            };
            rows.push(CommonRoadRow {
                scenario: stem.clone(),
                prediction,
                solution,
                summary,
            });
        }
    }
    crate::fsio::write_json(&out.join("summary.json"), &rows)?;
    Ok(rows)
}
