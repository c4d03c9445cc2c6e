//! Maps, costmaps and distance fields: files or numpy arrays in, read-only numpy views out.

use crate::conv::{self, bad_input_map};
use crate::err::bad_input;
use navband::geom::Vec2;
use navband::map::{self as lib, GridInfo, MapFile, OccupancyGrid};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};

/// An occupancy grid: ROS map_server values (-1 unknown, 0 free .. 100 occupied); `occupancy[y, x]`
/// with row 0 at the origin (ROS OccupancyGrid order, not image order).
#[pyclass(module = "navband", frozen)]
pub struct Map {
    pub(crate) file: MapFile,
    occupancy: Py<PyArray2<i8>>,
}

fn read_only<'py, T: numpy::Element>(a: Bound<'py, PyArray2<T>>) -> PyResult<Py<PyArray2<T>>> {
    a.getattr("flags")?.setattr("writeable", false)?;
    Ok(a.unbind())
}

impl Map {
    fn wrap(py: Python<'_>, file: MapFile) -> PyResult<Self> {
        let info = file.grid.info;
        let occ = Array2::from_shape_vec((info.height, info.width), file.grid.data.clone())
            .map_err(bad_input)?
            .into_pyarray(py);
        Ok(Self {
            occupancy: read_only(occ)?,
            file,
        })
    }
}

#[pymethods]
impl Map {
    /// Loads a ROS map_server YAML (with its PGM/PNG), a MovingAI `.map` (coordinates in benchmark
    /// cells, y down, as `navband plan` takes them), or a bare PGM/PNG (1 m per cell).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let file = py.detach(|| MapFile::load(&path)).map_err(bad_input_map)?;
        Self::wrap(py, file)
    }

    /// A map from an (H, W) integer array of occupancy values (-1 unknown, 0 .. 100), row 0 at
    /// the origin; `resolution` (m per cell), `origin` (x, y, yaw) of cell (0, 0)'s corner (m, rad).
    #[staticmethod]
    #[pyo3(signature = (occupancy, resolution, origin = None))]
    fn from_array(
        py: Python<'_>,
        occupancy: &Bound<'_, PyAny>,
        resolution: f64,
        origin: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let np = py.import("numpy")?;
        let a = np.call_method1("asarray", (occupancy,))?;
        let kind: String = a.getattr("dtype")?.getattr("kind")?.extract()?;
        if !matches!(kind.as_str(), "i" | "u" | "b") {
            return Err(bad_input(format!(
                "occupancy: expected an integer array (-1 unknown, 0 .. 100), found dtype kind `{kind}`"
            )));
        }
        let a: numpy::PyReadonlyArray2<i64> = a
            .call_method1("astype", ("int64",))?
            .extract()
            .map_err(|_| bad_input("occupancy: expected a 2-d array (H, W)"))?;
        let view = a.as_array();
        let (h, w) = view.dim();
        if h == 0 || w == 0 {
            return Err(bad_input(format!(
                "occupancy: expected a non-empty array, found ({h}, {w})"
            )));
        }
        let mut data = Vec::with_capacity(h * w);
        for ((y, x), &v) in view.indexed_iter() {
            if !(-1..=100).contains(&v) {
                return Err(bad_input(format!(
                    "occupancy[{y}, {x}]: expected -1 (unknown) or 0 .. 100, found {v}"
                )));
            }
            data.push(v as i8);
        }
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(bad_input(format!(
                "resolution: expected a positive number (m per cell), found {resolution}"
            )));
        }
        let o = match origin {
            Some(o) => conv::pose(o, "origin")?,
            None => Default::default(),
        };
        let info = GridInfo {
            width: w,
            height: h,
            resolution,
            origin: Vec2::new(o.x, o.y),
            origin_yaw: o.theta,
        };
        Self::wrap(py, MapFile::from_grid(OccupancyGrid { info, data }))
    }

    /// Width (cells).
    #[getter]
    fn width(&self) -> usize {
        self.file.grid.info.width
    }
    /// Height (cells).
    #[getter]
    fn height(&self) -> usize {
        self.file.grid.info.height
    }
    /// Resolution (m per cell).
    #[getter]
    fn resolution(&self) -> f64 {
        self.file.grid.info.resolution
    }
    /// Origin (x, y, yaw) of cell (0, 0)'s corner (m, rad).
    #[getter]
    fn origin(&self) -> (f64, f64, f64) {
        let i = self.file.grid.info;
        (i.origin.x, i.origin.y, i.origin_yaw)
    }
    /// Whether coordinates are MovingAI benchmark cells (x right, y down).
    #[getter]
    fn is_movingai(&self) -> bool {
        self.file.movingai_height.is_some()
    }
    /// The occupancy values, (H, W) int8, read-only.
    #[getter]
    fn occupancy(&self, py: Python<'_>) -> Py<PyArray2<i8>> {
        self.occupancy.clone_ref(py)
    }
    fn __repr__(&self) -> String {
        let i = self.file.grid.info;
        format!(
            "Map({} x {} cells, {} m/cell, origin ({}, {}){})",
            i.width,
            i.height,
            i.resolution,
            i.origin.x,
            i.origin.y,
            if self.is_movingai() { ", MovingAI cells" } else { "" }
        )
    }
}

/// A costmap_2d costmap (0 free, 253 inscribed, 254 lethal, 255 unknown) of a map with the static
/// and inflation layers; keyword arguments are costmap_2d's names (robot_radius (m),
/// inflation_radius (m), cost_scaling_factor (1/m), lethal_cost_threshold, track_unknown_space,
/// trinary_costmap), defaults as `navband plan` (costmap_2d's; no inflation on MovingAI maps).
#[pyclass(module = "navband", frozen)]
pub struct Costmap {
    pub(crate) cm: lib::Costmap,
    pub(crate) movingai_height: Option<usize>,
    costs: Py<PyArray2<u8>>,
}

impl Costmap {
    /// The map file's coordinate conventions, without its grid.
    pub(crate) fn frame(&self) -> MapFile {
        MapFile {
            grid: OccupancyGrid {
                info: self.cm.info,
                data: Vec::new(),
            },
            movingai_height: self.movingai_height,
        }
    }
}

#[pymethods]
impl Costmap {
    #[new]
    #[pyo3(signature = (map, **params))]
    fn new(py: Python<'_>, map: PyRef<'_, Map>, params: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let p = conv::with_overrides(
            &map.file.default_costmap_params(),
            conv::kwargs_json(params)?,
            "Costmap",
        )?;
        p.validate(Path::new("Costmap")).map_err(bad_input)?;
        let grid = &map.file.grid;
        let cm = py.detach(|| lib::Costmap::from_occupancy(grid, &p));
        let info = cm.info;
        let costs = Array2::from_shape_vec((info.height, info.width), cm.cost.clone())
            .map_err(bad_input)?
            .into_pyarray(py);
        Ok(Self {
            costs: read_only(costs)?,
            movingai_height: map.file.movingai_height,
            cm,
        })
    }

    /// The cost bytes, (H, W) uint8, row 0 at the origin, read-only.
    #[getter]
    fn costs(&self, py: Python<'_>) -> Py<PyArray2<u8>> {
        self.costs.clone_ref(py)
    }
    /// Resolution (m per cell).
    #[getter]
    fn resolution(&self) -> f64 {
        self.cm.info.resolution
    }
    /// Origin (x, y, yaw) of cell (0, 0)'s corner (m, rad).
    #[getter]
    fn origin(&self) -> (f64, f64, f64) {
        let i = self.cm.info;
        (i.origin.x, i.origin.y, i.origin_yaw)
    }
    /// The walls as a signed distance field (lethal cells, and unknown ones when
    /// `unknown_is_wall`), as the local planners and the navigator use it.
    #[pyo3(signature = (unknown_is_wall = true))]
    fn distance_field(&self, py: Python<'_>, unknown_is_wall: bool) -> DistanceField {
        let cm = &self.cm;
        DistanceField {
            field: py.detach(|| lib::DistanceField::from_costmap(cm, unknown_is_wall)),
        }
    }
    fn __repr__(&self) -> String {
        format!(
            "Costmap({} x {} cells, {} m/cell)",
            self.cm.info.width, self.cm.info.height, self.cm.info.resolution
        )
    }
}

/// A signed distance field of walls (m, negative inside), bilinear between cell centres.
#[pyclass(module = "navband", frozen)]
pub struct DistanceField {
    pub(crate) field: lib::DistanceField,
}

#[pymethods]
impl DistanceField {
    /// Distance (m) at each of `points` ((N, 2), m): (N,) float64.
    fn distance<'py>(&self, py: Python<'py>, points: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let pts = conv::points(points, "points")?;
        let d: Vec<f64> = pts.iter().map(|&p| self.field.distance(p)).collect();
        Ok(Array1::from(d).into_pyarray(py))
    }
}
