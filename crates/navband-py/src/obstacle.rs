//! Obstacles as the Python package hands them to the planners: `Obstacle` objects (point,
//! circle, polygon or segment shapes, static or moving) or an (N, 3 | 5 | 7) array.

use crate::conv;
use crate::err::bad_input;
use navband::geom::Vec2;
use navband::obstacle::{ObstacleMotion, PredictedObstacle, Shape};
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyList;

/// An obstacle as the planners see it: a shape (a point, a circle of `radius` (m), a polygon of
/// (N, 2) vertices or a segment (a, b), relative to `position`) at `position` (m), static or
/// moving at `velocity` (m/s) with `acceleration` (m/s²) from the planning epoch t = 0.
#[pyclass(module = "navband", frozen)]
#[derive(Clone)]
pub struct Obstacle {
    pub(crate) inner: PredictedObstacle,
}

fn shape_of(
    radius: Option<f64>,
    polygon: Option<&Bound<'_, PyAny>>,
    segment: Option<&Bound<'_, PyAny>>,
) -> PyResult<Shape> {
    match (radius, polygon, segment) {
        (None, None, None) => Ok(Shape::Point),
        (Some(r), None, None) => {
            if r.is_finite() && r >= 0.0 {
                Ok(Shape::Circle { radius: r })
            } else {
                Err(bad_input(format!(
                    "radius: expected a finite number >= 0 (m), found {r}"
                )))
            }
        }
        (None, Some(p), None) => {
            let vertices = conv::points(p, "polygon")?;
            if vertices.is_empty() {
                return Err(bad_input("polygon: expected at least one vertex"));
            }
            Ok(Shape::Polygon { vertices })
        }
        (None, None, Some(s)) => {
            let ends = conv::points(s, "segment")?;
            if ends.len() != 2 {
                return Err(bad_input("segment: expected two points ((ax, ay), (bx, by))"));
            }
            Ok(Shape::Segment { a: ends[0], b: ends[1] })
        }
        _ => Err(bad_input("give at most one of radius, polygon and segment")),
    }
}

#[pymethods]
impl Obstacle {
    #[new]
    #[pyo3(signature = (position, *, radius = None, polygon = None, segment = None, velocity = None, acceleration = None))]
    fn new(
        position: &Bound<'_, PyAny>,
        radius: Option<f64>,
        polygon: Option<&Bound<'_, PyAny>>,
        segment: Option<&Bound<'_, PyAny>>,
        velocity: Option<&Bound<'_, PyAny>>,
        acceleration: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let shape = shape_of(radius, polygon, segment)?;
        let position = conv::point(position, "position")?;
        let v = velocity.map(|v| conv::point(v, "velocity")).transpose()?;
        let a = acceleration.map(|a| conv::point(a, "acceleration")).transpose()?;
        let motion = match (v, a) {
            (None, None) => ObstacleMotion::Static { position },
            (v, Some(acceleration)) => ObstacleMotion::ConstantAcceleration {
                position,
                velocity: v.unwrap_or_default(),
                acceleration,
            },
            (Some(velocity), None) => ObstacleMotion::ConstantVelocity { position, velocity },
        };
        Ok(Self {
            inner: PredictedObstacle::moving(shape, motion),
        })
    }

    /// An obstacle moving through timed samples: `times` (N,) increasing (s from the planning
    /// epoch), `positions` (N, 2) (m), linearly interpolated and held at the ends.
    #[staticmethod]
    #[pyo3(signature = (times, positions, *, radius = None, polygon = None))]
    fn from_samples(
        times: &Bound<'_, PyAny>,
        positions: &Bound<'_, PyAny>,
        radius: Option<f64>,
        polygon: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let shape = shape_of(radius, polygon, None)?;
        let ts: Vec<f64> = times
            .extract()
            .map_err(|_| bad_input("times: expected a sequence of numbers (s)"))?;
        let ps = conv::points(positions, "positions")?;
        if ts.is_empty() || ts.len() != ps.len() {
            return Err(bad_input(format!(
                "times and positions: expected the same non-zero length, found {} and {}",
                ts.len(),
                ps.len()
            )));
        }
        if ts.iter().any(|t| !t.is_finite()) || ts.windows(2).any(|w| w[1] <= w[0]) {
            return Err(bad_input("times: expected finite, strictly increasing values (s)"));
        }
        let samples = ts.into_iter().zip(ps).collect();
        Ok(Self {
            inner: PredictedObstacle::moving(shape, ObstacleMotion::Samples { samples }),
        })
    }

    /// Position at the planning epoch (m).
    #[getter]
    fn position(&self) -> (f64, f64) {
        (self.inner.position.x, self.inner.position.y)
    }
    /// Whether it moves.
    #[getter]
    fn is_dynamic(&self) -> bool {
        self.inner.is_dynamic()
    }
    /// The shape as a dict (`{"type": "circle", "radius": ...}`).
    #[getter]
    fn shape<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        conv::to_py(py, &self.inner.shape)
    }
    /// The motion model as a dict (`{"kind": "constant_velocity", ...}`), None when static.
    #[getter]
    fn motion<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        conv::to_py(py, &self.inner.motion)
    }
    /// Predicted positions at `times` (s from the epoch): (N, 2).
    fn at<'py>(&self, py: Python<'py>, times: Vec<f64>) -> Bound<'py, PyArray2<f64>> {
        conv::positions_at(py, &times, |t| self.inner.at(t))
    }
    fn __repr__(&self) -> String {
        format!(
            "Obstacle(position=({}, {}), shape={:?}, moving={})",
            self.inner.position.x,
            self.inner.position.y,
            self.inner.shape,
            self.inner.is_dynamic()
        )
    }
}

/// Obstacles from a list of `Obstacle`s, or an (N, 3 | 5 | 7) array of x, y, radius[, vx, vy[, ax, ay]].
pub fn obstacles(v: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<PredictedObstacle>> {
    let Some(v) = v else { return Ok(Vec::new()) };
    if v.is_none() {
        return Ok(Vec::new());
    }
    // A list or tuple of Obstacle objects (an empty one included).
    if v.cast::<PyList>().is_ok() || v.cast::<pyo3::types::PyTuple>().is_ok() {
        if let Ok(objs) = v.extract::<Vec<PyRef<'_, Obstacle>>>() {
            return Ok(objs.iter().map(|o| o.inner.clone()).collect());
        }
    }
    let (_, c, d) = conv::matrix(v, "obstacles", &[3, 5, 7])?;
    d.chunks(c)
        .enumerate()
        .map(|(i, r)| {
            if r[2] < 0.0 {
                return Err(bad_input(format!("obstacles: row {i}: radius must be >= 0 (m)")));
            }
            let shape = Shape::Circle { radius: r[2] };
            let position = Vec2::new(r[0], r[1]);
            Ok(match c {
                3 => PredictedObstacle::fixed(shape, position),
                5 => PredictedObstacle::moving(
                    shape,
                    ObstacleMotion::ConstantVelocity {
                        position,
                        velocity: Vec2::new(r[3], r[4]),
                    },
                ),
                _ => PredictedObstacle::moving(
                    shape,
                    ObstacleMotion::ConstantAcceleration {
                        position,
                        velocity: Vec2::new(r[3], r[4]),
                        acceleration: Vec2::new(r[5], r[6]),
                    },
                ),
            })
        })
        .collect()
}
