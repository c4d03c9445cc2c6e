//! Velocity limits of interval k (teb's EdgeVelocity):
//! v = sign(d·h_k) ‖d‖ / ΔT, ω = wrap(θ_{k+1} − θ_k) / ΔT, with d = p_{k+1} − p_k and h_k the
//! heading of pose k; residuals √w_v · pen(v; −max_vel_x_backwards, max_vel_x) and
//! √w_ω · pen(ω; ±max_vel_theta), pen the interval penalty with margin penalty_epsilon.

use super::Sink;
use crate::geom::normalize_angle;
use crate::teb::penalty::interval;

/// Signed speed (m/s) of an interval and its partials over (x0, y0, θ0, x1, y1, θ1, ΔT).
pub fn speed(z: &[f64; 7]) -> (f64, [f64; 7]) {
    speed_sc(z, z[2].cos(), z[2].sin())
}

/// [`speed`] with cos θ0 and sin θ0 given.
#[inline]
pub fn speed_sc(z: &[f64; 7], c0: f64, s0: f64) -> (f64, [f64; 7]) {
    let [x0, y0, _t0, x1, y1, _t1, dt] = *z;
    let (dx, dy) = (x1 - x0, y1 - y0);
    let dist = (dx * dx + dy * dy).sqrt();
    if dist < 1e-9 {
        return (0.0, [0.0; 7]);
    }
    let proj = dx * c0 + dy * s0;
    let s = if proj < 0.0 { -1.0 } else { 1.0 };
    let v = s * dist / dt;
    let (ux, uy) = (s * dx / (dist * dt), s * dy / (dist * dt));
    (v, [-ux, -uy, 0.0, ux, uy, 0.0, -v / dt])
}

/// An interval's speed v (m/s) over (x0, y0, θ0, x1, y1, θ1, ΔT) and turn rate ω (rad/s) over
/// (θ0, θ1, ΔT), with partials: computed once per evaluation and shared by the velocity and
/// acceleration terms.
#[derive(Debug, Clone, Copy, Default)]
pub struct Rates {
    /// Speed (m/s).
    pub v: f64,
    /// ∂v over (x0, y0, θ0, x1, y1, θ1, ΔT).
    pub dv: [f64; 7],
    /// Turn rate (rad/s).
    pub w: f64,
    /// ∂ω over (θ0, θ1, ΔT).
    pub dw: [f64; 3],
}

/// The [`Rates`] of interval `z` given cos θ0 and sin θ0.
#[inline]
pub fn rates(z: &[f64; 7], c0: f64, s0: f64) -> Rates {
    let (v, dv) = speed_sc(z, c0, s0);
    let (w, dw) = turn_rate(z[2], z[5], z[6]);
    Rates { v, dv, w, dw }
}

/// Turn rate (rad/s) of an interval and its partials over (θ0, θ1, ΔT).
pub fn turn_rate(t0: f64, t1: f64, dt: f64) -> (f64, [f64; 3]) {
    let w = normalize_angle(t1 - t0) / dt;
    (w, [-1.0 / dt, 1.0 / dt, -w / dt])
}

/// The velocity limits and their weights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocitySpec {
    /// max_vel_x (m/s).
    pub max_fwd: f64,
    /// max_vel_x_backwards (m/s).
    pub max_back: f64,
    /// max_vel_theta (rad/s).
    pub max_w: f64,
    /// Margin inside the limits (m/s, rad/s).
    pub eps: f64,
    /// weight_max_vel_x.
    pub w_v: f64,
    /// weight_max_vel_theta.
    pub w_w: f64,
}

/// Adds the velocity residuals of an interval (its variables at `idx`) from its precomputed [`Rates`].
#[inline]
pub fn add_rates(sink: &mut Sink, r: &Rates, idx: [usize; 7], spec: &VelocitySpec) {
    let (pv, dp) = interval(r.v, -spec.max_back, spec.max_fwd, spec.eps);
    if pv != 0.0 {
        let s = spec.w_v.sqrt();
        sink.add(s * pv, idx, r.dv.map(|d| s * dp * d));
    }
    let (pw, dpw) = interval(r.w, -spec.max_w, spec.max_w, spec.eps);
    if pw != 0.0 {
        let s = spec.w_w.sqrt();
        sink.add(s * pw, [idx[2], idx[5], idx[6]], r.dw.map(|d| s * dpw * d));
    }
}

#[cfg(test)]
mod tests {
    use super::super::fd::check;
    use super::*;

    #[test]
    fn jacobians_match_finite_differences() {
        for z in [
            [0.0, 0.0, 0.1, 0.3, 0.1, 0.2, 0.5],
            [1.0, 2.0, 3.0, 0.5, 1.6, -2.9, 0.2],
        ] {
            let (_, j) = speed(&z);
            check(|q| speed(q).0, z, j, "speed");
            let (_, jw) = turn_rate(z[2], z[5], z[6]);
            check(
                |q: &[f64; 3]| turn_rate(q[0], q[1], q[2]).0,
                [z[2], z[5], z[6]],
                jw,
                "turn rate",
            );
        }
    }
}
