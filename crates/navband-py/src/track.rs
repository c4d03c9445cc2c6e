//! The multi-object tracker: detections as arrays in, tracks with their predictions out.

use crate::conv;
use crate::err::bad_input;
use crate::obstacle::Obstacle;
use navband::geom::Vec2;
use navband::track::{self as lib, Detection, TrackerParams};
use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Mutex;

/// Multi-object tracker (per-axis constant-acceleration Kalman filters, Mahalanobis gating,
/// Hungarian assignment, M-of-N birth, K-miss death). Keyword arguments: sigma_a (m/s²),
/// measurement_std (m), gate, birth_hits, birth_window, death_misses, moving_significance,
/// min_moving_speed (m/s), classifier_sigma_a, initial_velocity_std, initial_acceleration_std,
/// prediction, prediction_margin_sigmas, imm (a dict: quiet_sigma_a, manoeuvre_sigma_a (m/s²),
/// quiet_sojourn_s, manoeuvre_sojourn_s (s): the IMM velocity a constant-velocity prediction uses).
#[pyclass(module = "navband", frozen)]
pub struct Tracker {
    state: Mutex<(lib::Tracker, Option<f64>)>,
}

/// One track: `id`, `position` (m), `velocity` (m/s), `acceleration` (m/s²), `covariance`
/// (2, 3, 3) (the x and y filters' position-velocity-acceleration covariances), `radius` (m),
/// `confirmed`, `moving`, `age` and `misses` (updates).
#[pyclass(module = "navband", frozen)]
pub struct Track {
    inner: lib::Track,
}

#[pymethods]
impl Tracker {
    #[new]
    #[pyo3(signature = (**params))]
    fn new(params: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let p: TrackerParams = conv::with_overrides(&TrackerParams::default(), conv::kwargs_json(params)?, "Tracker")?;
        if let Some((k, expected)) = p.invalid() {
            return Err(bad_input(format!("Tracker: `{k}`: expected {expected}")));
        }
        Ok(Self {
            state: Mutex::new((lib::Tracker::new(p), None)),
        })
    }

    /// Updates with the detections seen at time `t` (s, not decreasing): an (N, 2) array of
    /// centroids (m) or (N, 3) with their radii (m). Returns the confirmed tracks.
    fn update(&self, py: Python<'_>, t: f64, detections: &Bound<'_, PyAny>) -> PyResult<Vec<Track>> {
        if !t.is_finite() {
            return Err(bad_input(format!("t: expected a finite time (s), found {t}")));
        }
        let (_, c, d) = conv::matrix(detections, "detections", &[2, 3])?;
        let dets: Vec<Detection> = d
            .chunks(c)
            .map(|r| Detection {
                position: Vec2::new(r[0], r[1]),
                radius: if c == 3 { r[2].max(0.0) } else { 0.0 },
            })
            .collect();
        let mut st = self.state.lock().unwrap_or_else(|e| e.into_inner());
        let dt = match st.1 {
            Some(prev) if t < prev => {
                return Err(bad_input(format!(
                    "t: expected a time at or after the previous update ({prev} s), found {t}"
                )))
            }
            Some(prev) => t - prev,
            None => 0.0,
        };
        st.1 = Some(t);
        let tracker = &mut st.0;
        py.detach(|| tracker.update(dt, &dets));
        Ok(st.0.confirmed().map(|t| Track { inner: t.clone() }).collect())
    }

    /// Every track, tentative ones included.
    #[getter]
    fn tracks(&self) -> Vec<Track> {
        let st = self.state.lock().unwrap_or_else(|e| e.into_inner());
        st.0.tracks().iter().map(|t| Track { inner: t.clone() }).collect()
    }

    /// The confirmed tracks as obstacles for the planners (as the closed loop hands them over:
    /// moving ones at constant velocity, the others static).
    fn obstacles(&self) -> Vec<Obstacle> {
        let st = self.state.lock().unwrap_or_else(|e| e.into_inner());
        st.0.confirmed()
            .map(|t| Obstacle {
                inner: t.predicted_obstacle(),
            })
            .collect()
    }
}

#[pymethods]
impl Track {
    /// Track id (never reused).
    #[getter]
    fn id(&self) -> u64 {
        self.inner.id
    }
    /// Position estimate (m).
    #[getter]
    fn position(&self) -> (f64, f64) {
        let p = self.inner.position();
        (p.x, p.y)
    }
    /// Velocity estimate (m/s).
    #[getter]
    fn velocity(&self) -> (f64, f64) {
        let p = self.inner.velocity();
        (p.x, p.y)
    }
    /// Acceleration estimate (m/s²).
    #[getter]
    fn acceleration(&self) -> (f64, f64) {
        let p = self.inner.acceleration();
        (p.x, p.y)
    }
    /// Covariances of the x and y filters (position, velocity, acceleration): (2, 3, 3).
    #[getter]
    fn covariance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        let (cx, cy) = self.inner.covariance();
        Array3::from_shape_fn((2, 3, 3), |(a, i, j)| if a == 0 { cx[(i, j)] } else { cy[(i, j)] }).into_pyarray(py)
    }
    /// Radius of the detected extent (m).
    #[getter]
    fn radius(&self) -> f64 {
        self.inner.radius
    }
    /// Whether the track is confirmed.
    #[getter]
    fn confirmed(&self) -> bool {
        self.inner.confirmed
    }
    /// Whether it is classified as moving.
    #[getter]
    fn moving(&self) -> bool {
        self.inner.moving
    }
    /// Updates since birth.
    #[getter]
    fn age(&self) -> u32 {
        self.inner.age
    }
    /// Consecutive misses.
    #[getter]
    fn misses(&self) -> u32 {
        self.inner.misses
    }
    /// Predicted positions at `times` (s from the last update) by the constant-acceleration model
    /// (static when not moving): (N, 2).
    fn predict<'py>(&self, py: Python<'py>, times: Vec<f64>) -> Bound<'py, PyArray2<f64>> {
        conv::positions_at(py, &times, |t| self.inner.position_at(t))
    }
    /// The track as a planner obstacle (constant velocity when moving, static otherwise).
    fn obstacle(&self) -> Obstacle {
        Obstacle {
            inner: self.inner.predicted_obstacle(),
        }
    }
    fn __repr__(&self) -> String {
        let p = self.inner.position();
        format!(
            "Track(id={}, position=({:.3}, {:.3}), confirmed={}, moving={})",
            self.inner.id, p.x, p.y, self.inner.confirmed, self.inner.moving
        )
    }
}

/// Predicted positions (steps, 2) (m) and their covariances (steps, 2, 2) (m²).
type Prediction<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray3<f64>>);

/// Predicts `steps` positions after the last row of `history`, an (N, 2) array of positions (m)
/// sampled every `period_s` (s), with `model` (cvm, kf-cv, kf-ca, acv). Returns (positions
/// (steps, 2) in m, covariances (steps, 2, 2) in m², zero for cvm).
#[pyfunction]
#[pyo3(signature = (history, model = "acv", period_s = 0.4, steps = 12))]
pub fn predict<'py>(
    py: Python<'py>,
    history: &Bound<'py, PyAny>,
    model: &str,
    period_s: f64,
    steps: usize,
) -> PyResult<Prediction<'py>> {
    use navband::track::predict::{Cov2, Predictor};
    let p = Predictor::named(model).map_err(|e| bad_input(format!("model: {e}")))?;
    if !(period_s > 0.0 && period_s.is_finite()) {
        return Err(bad_input(format!(
            "period_s: expected a finite time > 0 (s), found {period_s}"
        )));
    }
    if steps > 10_000 {
        return Err(bad_input(format!("steps: expected at most 10000, found {steps}")));
    }
    let (_, _, d) = conv::matrix(history, "history", &[2])?;
    let h: Vec<Vec2> = d.chunks(2).map(|r| Vec2::new(r[0], r[1])).collect();
    let (mut pos, mut cov) = (vec![Vec2::default(); steps], vec![Cov2::default(); steps]);
    p.predict(&h, period_s, &mut pos, &mut cov);
    let positions =
        numpy::ndarray::Array2::from_shape_fn((steps, 2), |(i, j)| if j == 0 { pos[i].x } else { pos[i].y });
    let covariances = Array3::from_shape_fn((steps, 2, 2), |(i, a, b)| match (a, b) {
        (0, 0) => cov[i].xx,
        (1, 1) => cov[i].yy,
        _ => cov[i].xy,
    });
    Ok((positions.into_pyarray(py), covariances.into_pyarray(py)))
}

/// Scores predictors on ETH/UCY recordings (several files form one scene) under `protocol`
/// (schoeller or sgan): the dict `navband predict --json` prints. `models`: names, all when None.
#[pyfunction]
#[pyo3(signature = (files, protocol = "schoeller", models = None))]
pub fn predict_benchmark<'py>(
    py: Python<'py>,
    files: Vec<std::path::PathBuf>,
    protocol: &str,
    models: Option<Vec<String>>,
) -> PyResult<Bound<'py, PyAny>> {
    use navband::eval::prediction::{evaluate, Protocol};
    use navband::obstacle::recorded::Recording;
    use navband::track::predict::Predictor;
    let protocol: Protocol = protocol.parse().map_err(|e| bad_input(format!("protocol: {e}")))?;
    let models = match models {
        None => Predictor::all().to_vec(),
        Some(m) => m
            .iter()
            .map(|n| Predictor::named(n).map_err(|e| bad_input(format!("models: {e}"))))
            .collect::<PyResult<_>>()?,
    };
    if files.is_empty() {
        return Err(bad_input("files: expected at least one recording"));
    }
    let recs = files
        .iter()
        .map(|f| Recording::load(f).map_err(bad_input))
        .collect::<PyResult<Vec<_>>>()?;
    let score = py.detach(|| evaluate(&recs, protocol, &models));
    conv::to_py(py, &score)
}
