//! The soft-constraint penalties of teb_local_planner, each with its derivative.

/// Distance of `v` outside [lo + eps, hi - eps] (0 inside) and its derivative d/dv.
#[inline]
pub fn interval(v: f64, lo: f64, hi: f64, eps: f64) -> (f64, f64) {
    let (a, b) = (lo + eps, hi - eps);
    if v < a {
        (a - v, -1.0)
    } else if v > b {
        (v - b, 1.0)
    } else {
        (0.0, 0.0)
    }
}

/// Amount by which `v` is below `bound + eps` (0 above) and its derivative d/dv.
#[inline]
pub fn below(v: f64, bound: f64, eps: f64) -> (f64, f64) {
    let a = bound + eps;
    if v < a {
        (a - v, -1.0)
    } else {
        (0.0, 0.0)
    }
}
