//! A crowd run as files: every variant over the same seeded pairs of one recording
//! (`sim::crowd`), its summary, each variant's runs and replayable failures, and replay pages
//! for the failures and the first few pairs.
//!
//! Layout of `out`: `summary.json` (the [`CrowdReport`]), `VARIANT/summary.json`,
//! `VARIANT/runs.json`, `VARIANT/runs.svg` (every run of the variant on one map:
//! `report::crowd_svg`), `VARIANT/failed/NAME.toml` (replay with `navband run`), and
//! `VARIANT/runs/NAME/` (metrics.json, log.csv, figures, replay.html).

use crate::fsio::{self, WriteError};
use crate::obstacle::recorded::{Recording, RecordingError};
use crate::sim::batch::{self, BatchError};
use crate::sim::crowd::{self, CrowdSummary, Pair, Variant};
use serde::Serialize;
use std::path::Path;

/// Why a crowd run could not be made.
#[derive(Debug, thiserror::Error)]
pub enum CrowdError {
    /// The recording is unusable.
    #[error(transparent)]
    Recording(#[from] RecordingError),
    /// The batch could not be set up or written.
    #[error(transparent)]
    Batch(#[from] BatchError),
    /// An output could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// A replayed run failed to start.
    #[error("{name}: {source}")]
    Replay {
        /// The run.
        name: String,
        /// Why.
        source: crate::sim::SimError,
    },
    /// No start clear of the people could be found.
    #[error("{path}: no start at least 1 m from everyone could be drawn")]
    NoPairs {
        /// The recording.
        path: String,
    },
}

/// What to run.
#[derive(Debug, Clone)]
pub struct CrowdSpec {
    /// Start-goal pairs.
    pub pairs: u64,
    /// Seed of the pairs.
    pub seed: u64,
    /// Variants side by side.
    pub variants: Vec<Variant>,
    /// Worker threads (0: one per core).
    pub threads: usize,
    /// Compute deadline per planning cycle (ms).
    pub deadline_ms: f64,
    /// Replay pages for the first this many pairs of each variant (failures always get one).
    pub replays: usize,
    /// People give way to the robot by this social force (an interactive crowd); None: they
    /// walk their recorded tracks whatever the robot does.
    pub social_force: Option<crate::scenario::file::SocialForce>,
}

/// A crowd run's summary (`summary.json`).
#[derive(Debug, Clone, Serialize)]
pub struct CrowdReport {
    /// The scene's name (the file's stem).
    pub scene: String,
    /// The recording.
    pub file: String,
    /// Seed of the pairs.
    pub seed: u64,
    /// The pairs driven.
    pub pairs: Vec<Pair>,
    /// Deadline per cycle (ms).
    pub deadline_ms: f64,
    /// The social force the people gave way by (absent: they replayed their tracks).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub social_force: Option<crate::scenario::file::SocialForce>,
    /// Each variant over the same pairs.
    pub variants: Vec<CrowdSummary>,
}

/// Runs `spec` on the recording `file` into `out`; `tick` is called after every run.
pub fn run_crowd(
    file: &Path,
    spec: &CrowdSpec,
    out: &Path,
    tick: &(dyn Fn() + Sync),
) -> Result<CrowdReport, CrowdError> {
    let rec = Recording::load(file)?;
    let scene = file
        .file_stem()
        .map_or_else(|| "crowd".to_string(), |s| s.to_string_lossy().into_owned());
    let pairs = crowd::pairs(&rec, spec.pairs, spec.seed);
    if pairs.is_empty() && spec.pairs > 0 {
        return Err(CrowdError::NoPairs {
            path: file.display().to_string(),
        });
    }
    let mut jobs = crowd::jobs(&rec, &scene, &pairs, &spec.variants);
    batch::set_deadline(&mut jobs, spec.deadline_ms)?;
    for (sc, _) in &mut jobs {
        sc.sim.social_force = spec.social_force;
    }
    // The driven paths every 0.5 s, for the variant's figure.
    let (metrics, paths): (Vec<_>, Vec<_>) = batch::run_all_paths(&jobs, spec.threads, 0.5, tick).into_iter().unzip();
    let mut variants = Vec::new();
    for (k, &v) in spec.variants.iter().enumerate() {
        let range = k * pairs.len()..(k + 1) * pairs.len();
        let (vj, vm) = (&jobs[range.clone()], &metrics[range]);
        let dir = out.join(v.name());
        batch::write_outputs(&dir, vj, vm, false)?;
        for (i, ((sc, _), m)) in vj.iter().zip(vm).enumerate() {
            if i < spec.replays || batch::is_failure(m) {
                let log = crate::sim::run(sc, None).map_err(|source| CrowdError::Replay {
                    name: sc.name.clone(),
                    source,
                })?;
                super::run_report::write_run(
                    &dir.join("runs").join(fsio::safe_file_name(&sc.name)),
                    &log,
                    None,
                    sc.vehicle.footprint.bounding_radius(),
                    sc.planner.obstacles.min_obstacle_dist,
                )?;
            }
        }
        let summary = crowd::summarize(v, &pairs, vm);
        let figure = super::crowd_svg::crowd_svg(
            &scene,
            &rec,
            &pairs,
            vm,
            &paths[k * pairs.len()..(k + 1) * pairs.len()],
            &summary,
        );
        fsio::write_file(&dir.join("runs.svg"), figure.as_bytes())?;
        variants.push(summary);
    }
    let report = CrowdReport {
        scene,
        file: file.display().to_string(),
        seed: spec.seed,
        pairs,
        deadline_ms: spec.deadline_ms,
        social_force: spec.social_force,
        variants,
    };
    fsio::write_json(&out.join("summary.json"), &report)?;
    Ok(report)
}
