//! The pedestrian prediction benchmark as files: every shared ETH/UCY scene scored under both
//! window rules with every model (prediction.json), the leave-one-out table
//! (prediction-loo.json), and a figure of error and 1σ coverage per horizon step
//! (prediction.svg).

use super::timeseries::{grid_svg, Series, TimePanel};
use crate::eval::prediction::{self, LeaveOneOut, Protocol, SceneScore, EXPECTED_1SIGMA, PREDICTED};
use crate::obstacle::recorded::{Recording, RecordingError, SAMPLE_PERIOD_S};
use crate::track::predict::Predictor;
use std::path::{Path, PathBuf};

/// The scenes of the shared data folder, in report order.
pub const SCENES: [&str; 3] = ["biwi_eth", "biwi_hotel", "crowds_zara01"];

/// Why the benchmark's files could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PredictionReportError {
    /// A recording is unusable.
    #[error(transparent)]
    Recording(#[from] RecordingError),
    /// An output could not be written.
    #[error(transparent)]
    Write(#[from] crate::fsio::WriteError),
}

/// What [`write_report`] measured.
#[derive(Debug, Clone)]
pub struct PredictionReport {
    /// (scene, its score) per scene and rule.
    pub scores: Vec<(String, SceneScore)>,
    /// Tuned on each scene in turn.
    pub leave_one_out: Vec<LeaveOneOut>,
}

/// The recordings of [`SCENES`] found in `data` (`../shared/data/pedestrians`), or `None` when
/// the folder is absent.
pub fn shared_scenes(data: &Path) -> Option<Vec<PathBuf>> {
    let files: Vec<PathBuf> = SCENES
        .iter()
        .map(|s| data.join(format!("{s}.txt")))
        .filter(|p| p.is_file())
        .collect();
    (!files.is_empty()).then_some(files)
}

/// Scores every model on each file (one scene per file) under both rules and runs the
/// leave-one-out tuning; writes prediction.json, prediction-loo.json and prediction.svg in `dir`.
pub fn write_report(dir: &Path, files: &[PathBuf]) -> Result<PredictionReport, PredictionReportError> {
    let recordings = files
        .iter()
        .map(|f| Recording::load(f))
        .collect::<Result<Vec<_>, _>>()?;
    let mut scores = Vec::new();
    for r in &recordings {
        let name = r
            .path
            .file_stem()
            .map_or_else(|| r.path.display().to_string(), |s| s.to_string_lossy().into_owned());
        for p in Protocol::ALL {
            scores.push((
                name.clone(),
                prediction::evaluate(std::slice::from_ref(r), p, &Predictor::all()),
            ));
        }
    }
    let leave_one_out = prediction::leave_one_out(&recordings);
    crate::fsio::write_json(
        &dir.join("prediction.json"),
        &scores.iter().map(|s| &s.1).collect::<Vec<_>>(),
    )?;
    crate::fsio::write_json(&dir.join("prediction-loo.json"), &leave_one_out)?;
    crate::fsio::write_file(&dir.join("prediction.svg"), figure(&scores).as_bytes())?;
    Ok(PredictionReport { scores, leave_one_out })
}

const COLORS: [&str; 4] = ["#444444", "#1f77b4", "#d62728", "#2ca02c"];

/// Per scene and rule: mean error per horizon step for every model, and the 1σ coverage of the
/// models with a covariance beside the calibrated value.
pub fn figure(scores: &[(String, SceneScore)]) -> String {
    let t: Vec<f64> = (1..=PREDICTED).map(|h| h as f64 * SAMPLE_PERIOD_S).collect();
    let mut panels = Vec::new();
    for (scene, s) in scores {
        let rule = s.protocol.name();
        panels.push(TimePanel {
            limits: Vec::new(),
            title: format!("{scene}, {rule} rule: mean error (m) vs horizon (s)"),
            series: s
                .models
                .iter()
                .zip(COLORS.iter().cycle())
                .map(|(m, c)| Series {
                    label: &m.model,
                    color: c,
                    values: m.errors.error_by_step.clone(),
                    dots: false,
                })
                .collect(),
        });
        let mut coverage: Vec<Series> = s
            .models
            .iter()
            .zip(COLORS.iter().cycle())
            .filter_map(|(m, c)| {
                m.errors.calibration.as_ref().map(|cal| Series {
                    label: &m.model,
                    color: c,
                    values: cal.within_1sigma.clone(),
                    dots: false,
                })
            })
            .collect();
        coverage.push(Series {
            label: "calibrated",
            color: "#999999",
            values: vec![EXPECTED_1SIGMA; PREDICTED],
            dots: true,
        });
        panels.push(TimePanel {
            limits: Vec::new(),
            title: format!("{scene}, {rule} rule: fraction inside the 1σ ellipse"),
            series: coverage,
        });
    }
    grid_svg("ETH/UCY prediction: observe 3.2 s, predict 4.8 s", &t, &panels, 2)
}
