//! Conversions between Python values and the library's: poses, points, parameter dicts (teb's
//! flat names, checked by the library), JSON-shaped results as dicts.

use crate::err::bad_input;
use navband::geom::{Pose2, Vec2, MAX_COORDINATE_M};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

/// A pose from (x, y) or (x, y, yaw) (m, rad); `what` names the argument in errors.
pub fn pose(v: &Bound<'_, PyAny>, what: &str) -> PyResult<Pose2> {
    let xs: Vec<f64> = v
        .extract()
        .map_err(|_| bad_input(format!("{what}: expected (x, y) or (x, y, yaw), numbers (m, rad)")))?;
    if !(xs.len() == 2 || xs.len() == 3) || xs.iter().any(|x| !x.is_finite()) {
        return Err(bad_input(format!(
            "{what}: expected (x, y) or (x, y, yaw) with finite numbers, found {xs:?}"
        )));
    }
    if xs[0].abs() > MAX_COORDINATE_M || xs[1].abs() > MAX_COORDINATE_M {
        return Err(bad_input(format!(
            "{what}: expected x and y within ±{MAX_COORDINATE_M:e} m, found {xs:?}"
        )));
    }
    Ok(Pose2::new(xs[0], xs[1], xs.get(2).copied().unwrap_or(0.0)))
}

/// A point from (x, y) (m).
pub fn point(v: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec2> {
    let xs: Vec<f64> = v
        .extract()
        .map_err(|_| bad_input(format!("{what}: expected (x, y), numbers (m)")))?;
    if xs.len() != 2 || xs.iter().any(|x| !x.is_finite()) {
        return Err(bad_input(format!(
            "{what}: expected (x, y) with finite numbers, found {xs:?}"
        )));
    }
    Ok(Vec2::new(xs[0], xs[1]))
}

/// An (N, cols) float64 array from any array-like (lists, numpy arrays of any real dtype);
/// `cols` lists the accepted widths.
pub fn matrix<'py>(v: &Bound<'py, PyAny>, what: &str, cols: &[usize]) -> PyResult<(usize, usize, Vec<f64>)> {
    let py = v.py();
    let np = py.import("numpy")?;
    let arr = np
        .call_method1("asarray", (v, "float64"))
        .map_err(|e| bad_input(format!("{what}: expected an array of numbers: {e}")))?;
    let arr = if arr.getattr("ndim")?.extract::<usize>()? == 1 && arr.len()? == 0 {
        np.call_method1("zeros", ((0usize, cols[0]),))?
    } else {
        arr
    };
    let a: PyReadonlyArray2<f64> = arr.extract().map_err(|_| {
        bad_input(format!(
            "{what}: expected a 2-d array of shape (N, {})",
            cols.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(" or ")
        ))
    })?;
    let (n, c) = (a.shape()[0], a.shape()[1]);
    if !cols.contains(&c) {
        return Err(bad_input(format!(
            "{what}: expected shape (N, {}), found ({n}, {c})",
            cols.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(" or ")
        )));
    }
    let data: Vec<f64> = a.as_array().iter().copied().collect();
    if let Some(i) = data.iter().position(|x| !x.is_finite()) {
        return Err(bad_input(format!(
            "{what}: row {}, column {}: expected a finite number, found {}",
            i / c,
            i % c,
            data[i]
        )));
    }
    Ok((n, c, data))
}

/// Points from an (N, 2) array-like (m).
pub fn points(v: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<Vec2>> {
    let (_, _, d) = matrix(v, what, &[2])?;
    Ok(d.chunks(2).map(|r| Vec2::new(r[0], r[1])).collect())
}

/// Rows of equal width as an (N, W) float64 array (no copy of the data).
pub fn array2<'py, const W: usize>(py: Python<'py>, rows: &[[f64; W]]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    Array2::from_shape_vec((rows.len(), W), flat)
        .unwrap_or_else(|_| Array2::zeros((0, W)))
        .into_pyarray(py)
}

/// The positions `at` gives at each of `times` (s) as an (N, 2) array of x, y (m).
pub fn positions_at<'py>(py: Python<'py>, times: &[f64], at: impl Fn(f64) -> Vec2) -> Bound<'py, PyArray2<f64>> {
    let rows: Vec<[f64; 2]> = times
        .iter()
        .map(|&t| {
            let p = at(t);
            [p.x, p.y]
        })
        .collect();
    array2(py, &rows)
}

/// Poses as an (N, 3) array of x (m), y (m), yaw (rad).
pub fn poses_array<'py>(py: Python<'py>, poses: &[Pose2]) -> Bound<'py, PyArray2<f64>> {
    let rows: Vec<[f64; 3]> = poses.iter().map(|p| [p.x, p.y, p.theta]).collect();
    array2(py, &rows)
}

/// Keyword arguments as a JSON object (for the library's serde-named parameters).
pub fn kwargs_json(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<serde_json::Map<String, serde_json::Value>> {
    match kwargs {
        None => Ok(Default::default()),
        Some(d) => match to_json(d.as_any())? {
            serde_json::Value::Object(m) => Ok(m),
            _ => Err(bad_input("expected keyword arguments")),
        },
    }
}

/// Any JSON-shaped Python value (dict, list, str, number, bool, None; numpy scalars and arrays
/// through `tolist`) as JSON.
pub fn to_json(v: &Bound<'_, PyAny>) -> PyResult<serde_json::Value> {
    let py = v.py();
    let json = py.import("json")?;
    let default = py.eval(c"lambda o: o.tolist() if hasattr(o, 'tolist') else str(o)", None, None)?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("default", default)?;
    kwargs.set_item("allow_nan", true)?;
    if let Some((path, x)) = non_finite(v, String::new()) {
        return Err(bad_input(format!("{path}: expected a finite number, found {x}")));
    }
    let text: String = json.call_method("dumps", (v,), Some(&kwargs))?.extract()?;
    serde_json::from_str(&text).map_err(|e| bad_input(format!("expected plain values: {e}")))
}

/// The first NaN or infinite float inside dicts and lists, with its key path.
fn non_finite(v: &Bound<'_, PyAny>, path: String) -> Option<(String, f64)> {
    if let Ok(d) = v.cast::<PyDict>() {
        for (k, x) in d.iter() {
            let name = k.str().map(|s| s.to_string()).unwrap_or_default();
            let p = if path.is_empty() {
                name
            } else {
                format!("{path}.{name}")
            };
            if let Some(found) = non_finite(&x, p) {
                return Some(found);
            }
        }
        return None;
    }
    if let Ok(l) = v.cast::<pyo3::types::PyList>() {
        for (i, x) in l.iter().enumerate() {
            if let Some(found) = non_finite(&x, format!("{path}[{i}]")) {
                return Some(found);
            }
        }
        return None;
    }
    if let Ok(f) = v.cast::<pyo3::types::PyFloat>() {
        let x = f.value();
        if !x.is_finite() {
            return Some((if path.is_empty() { "value".into() } else { path }, x));
        }
    }
    None
}

/// A serialisable library value as the Python value of its JSON (dicts, lists, floats; NaN as None).
pub fn to_py<'py, T: serde::Serialize>(py: Python<'py>, v: &T) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| bad_input(e.to_string()))?;
    py.import("json")?.call_method1("loads", (PyString::new(py, &text),))
}

/// A library parameter struct from its defaults with `overrides` set by name; unknown names and
/// bad values are errors naming them (`what` is the struct's name for the user).
pub fn with_overrides<T>(defaults: &T, overrides: serde_json::Map<String, serde_json::Value>, what: &str) -> PyResult<T>
where
    T: serde::Serialize + serde::de::DeserializeOwned,
{
    let base = serde_json::to_value(defaults).map_err(|e| bad_input(e.to_string()))?;
    let merged = |entries: &mut dyn Iterator<Item = (&String, &serde_json::Value)>| {
        let mut v = base.clone();
        if let serde_json::Value::Object(m) = &mut v {
            for (k, x) in entries {
                m.insert(k.clone(), x.clone());
            }
        }
        serde_json::from_value::<T>(v)
    };
    match merged(&mut overrides.iter()) {
        Ok(t) => Ok(t),
        Err(e) => {
            // Name the argument: serde's message says what was wrong, not where.
            let culprit = overrides
                .iter()
                .find(|(k, x)| merged(&mut std::iter::once((*k, *x))).is_err())
                .map(|(k, _)| k.clone());
            Err(bad_input(match culprit {
                Some(k) => format!("{what}: `{k}`: {e}"),
                None => format!("{what}: {e}"),
            }))
        }
    }
}

/// A map error as Python sees it: FileNotFoundError for a missing file, else ValueError.
pub fn bad_input_map(e: navband::map::MapError) -> PyErr {
    if let navband::map::MapError::Io { source, .. } = &e {
        if source.kind() == std::io::ErrorKind::NotFound {
            return pyo3::exceptions::PyFileNotFoundError::new_err(e.to_string());
        }
    }
    bad_input(e)
}
