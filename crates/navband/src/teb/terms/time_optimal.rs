//! The time-optimal objective of interval k: residual √(w_opt · w_k) · ΔT_k, so the cost is
//! Σ w_k ΔT_k² — the paper's eq. 2 with the density weight w_k of [`crate::teb::Band::density_weight`]
//! (eq. 1 when density is off, w_k = 1).

use super::Sink;

/// Adds the time residual of an interval with ΔT at index `idx`.
pub fn add(sink: &mut Sink, dt: f64, idx: usize, w_opt: f64, w_k: f64) {
    let s = (w_opt * w_k).sqrt();
    sink.add(s * dt, [idx], [s]);
}
