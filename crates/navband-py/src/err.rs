//! Errors as Python sees them: bad input is a ValueError with the library's message (naming the
//! file, field or argument); a planning failure is a `navband.PlanningError` with a `status`.

use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    navband,
    NavbandError,
    PyException,
    "Base class of navband's own errors."
);
pyo3::create_exception!(
    navband,
    PlanningError,
    NavbandError,
    "A plan that could not be made; `status` names why (start_blocked, goal_blocked, no_path, ...)."
);

/// A ValueError carrying `e`'s message.
pub fn bad_input(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A PlanningError with `status` set.
pub fn planning(py: Python<'_>, status: &str, msg: impl std::fmt::Display) -> PyErr {
    let e = PlanningError::new_err(format!("{status}: {msg}"));
    // Setting an attribute on a fresh exception cannot fail in practice; the message names the status anyway.
    let _ = e.value(py).setattr("status", status);
    e
}
