//! Acceleration limits (teb's EdgeAcceleration, -Start, -Goal): between intervals k and k+1,
//! a = 2 (v_{k+1} − v_k) / (ΔT_k + ΔT_{k+1}) and α likewise from the turn rates; at the start
//! a = (v_0 − v_start) / ΔT_0; at the goal a = (v_goal − v_last) / ΔT_last with v_goal = 0
//! unless free_goal_vel. Residuals √w · pen(a; ±acc_lim), margin penalty_epsilon.

use super::velocity::Rates;
#[cfg(test)]
use super::velocity::{rates, turn_rate};
use super::Sink;
use crate::teb::penalty::interval;

#[cfg(test)]
/// Acceleration (m/s²) over two intervals and its partials over
/// (x0, y0, θ0, ΔT0, x1, y1, θ1, ΔT1, x2, y2, θ2) — the variable order of the band.
pub fn linear(z: &[f64; 11]) -> (f64, [f64; 11]) {
    let (r1, r2) = pair_rates(z);
    linear_from(&r1, &r2, z[3], z[7])
}

#[cfg(test)]
/// The [`Rates`] of the two intervals of `z` (the variable order of [`linear`]).
fn pair_rates(z: &[f64; 11]) -> (Rates, Rates) {
    let a7 = [z[0], z[1], z[2], z[4], z[5], z[6], z[3]];
    let b7 = [z[4], z[5], z[6], z[8], z[9], z[10], z[7]];
    (rates(&a7, z[2].cos(), z[2].sin()), rates(&b7, z[6].cos(), z[6].sin()))
}

/// [`linear`] from the two intervals' [`Rates`] and lengths ΔT0, ΔT1 (s).
#[inline]
pub fn linear_from(r1: &Rates, r2: &Rates, dt0: f64, dt1: f64) -> (f64, [f64; 11]) {
    let (d1, d2) = (&r1.dv, &r2.dv);
    let sum = dt0 + dt1;
    let a = 2.0 * (r2.v - r1.v) / sum;
    let k = 2.0 / sum;
    let mut j = [0.0; 11];
    // v1 over (x0 y0 θ0 x1 y1 θ1 ΔT0) -> indices 0 1 2 4 5 6 3.
    for (i, &m) in [0usize, 1, 2, 4, 5, 6, 3].iter().enumerate() {
        j[m] -= k * d1[i];
    }
    for (i, &m) in [4usize, 5, 6, 8, 9, 10, 7].iter().enumerate() {
        j[m] += k * d2[i];
    }
    j[3] -= a / sum;
    j[7] -= a / sum;
    (a, j)
}

#[cfg(test)]
/// Angular acceleration (rad/s²) and its partials over (θ0, ΔT0, θ1, ΔT1, θ2).
pub fn angular(z: &[f64; 5]) -> (f64, [f64; 5]) {
    let (w1, d1) = turn_rate(z[0], z[2], z[1]);
    let (w2, d2) = turn_rate(z[2], z[4], z[3]);
    let r1 = Rates {
        w: w1,
        dw: d1,
        ..Rates::default()
    };
    let r2 = Rates {
        w: w2,
        dw: d2,
        ..Rates::default()
    };
    angular_from(&r1, &r2, z[1], z[3])
}

/// [`angular`] from the two intervals' [`Rates`] and lengths ΔT0, ΔT1 (s).
#[inline]
pub fn angular_from(r1: &Rates, r2: &Rates, dt0: f64, dt1: f64) -> (f64, [f64; 5]) {
    let (d1, d2) = (&r1.dw, &r2.dw);
    let sum = dt0 + dt1;
    let a = 2.0 * (r2.w - r1.w) / sum;
    let k = 2.0 / sum;
    let j = [
        -k * d1[0],
        -k * d1[2] - a / sum,
        -k * d1[1] + k * d2[0],
        k * d2[2] - a / sum,
        k * d2[1],
    ];
    (a, j)
}

/// The acceleration limits and their weights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AccelerationSpec {
    /// acc_lim_x (m/s²).
    pub acc: f64,
    /// acc_lim_theta (rad/s²).
    pub acc_th: f64,
    /// Margin inside the limits (m/s², rad/s²).
    pub eps: f64,
    /// weight_acc_lim_x.
    pub w_a: f64,
    /// weight_acc_lim_theta.
    pub w_th: f64,
}

/// A fixed velocity at one end of the band: forward speed (m/s) and turn rate (rad/s); `at_start`
/// orders the difference (start: interval − fixed; goal: fixed − interval).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boundary {
    /// Forward speed (m/s).
    pub v: f64,
    /// Turn rate (rad/s).
    pub w: f64,
    /// Whether this is the start (else the goal).
    pub at_start: bool,
}

/// Adds the interior acceleration residuals (variables at `idx`, the 11 of [`linear`]) from the
/// two intervals' precomputed [`Rates`] and lengths ΔT0, ΔT1 (s).
#[inline]
pub fn add_rates(
    sink: &mut Sink,
    (r1, r2): (&Rates, &Rates),
    (dt0, dt1): (f64, f64),
    idx: [usize; 11],
    spec: &AccelerationSpec,
) {
    // The accelerations are cheap; their Jacobians are built only for an active penalty.
    let sum = dt0 + dt1;
    let (p, dp) = interval(2.0 * (r2.v - r1.v) / sum, -spec.acc, spec.acc, spec.eps);
    if p != 0.0 {
        let (_, j) = linear_from(r1, r2, dt0, dt1);
        let s = spec.w_a.sqrt();
        sink.add(s * p, idx, j.map(|d| s * dp * d));
    }
    let (p, dp) = interval(2.0 * (r2.w - r1.w) / sum, -spec.acc_th, spec.acc_th, spec.eps);
    if p != 0.0 {
        let (_, ja) = angular_from(r1, r2, dt0, dt1);
        let s = spec.w_th.sqrt();
        sink.add(s * p, [idx[2], idx[3], idx[6], idx[7], idx[10]], ja.map(|d| s * dp * d));
    }
}

/// Adds a boundary acceleration residual of an interval (variables at `idx`: x0 y0 θ0 x1 y1 θ1 ΔT)
/// from its precomputed [`Rates`] and length ΔT (s), against the fixed velocity of `end`.
pub fn add_boundary_rates(
    sink: &mut Sink,
    r: &Rates,
    dt: f64,
    idx: [usize; 7],
    end: Boundary,
    spec: &AccelerationSpec,
) {
    let AccelerationSpec {
        acc,
        acc_th,
        eps,
        w_a,
        w_th,
    } = *spec;
    let Boundary {
        v: v_fixed,
        w: w_fixed,
        at_start,
    } = end;
    let sgn = if at_start { 1.0 } else { -1.0 };
    let a = sgn * (r.v - v_fixed) / dt;
    let mut j = r.dv.map(|d| sgn * d / dt);
    j[6] -= a / dt;
    let (p, dp) = interval(a, -acc, acc, eps);
    let s = w_a.sqrt();
    sink.add(s * p, idx, j.map(|d| s * dp * d));
    let dw = r.dw;
    let al = sgn * (r.w - w_fixed) / dt;
    let ja = [sgn * dw[0] / dt, sgn * dw[1] / dt, sgn * dw[2] / dt - al / dt];
    let (p, dp) = interval(al, -acc_th, acc_th, eps);
    let s = w_th.sqrt();
    sink.add(s * p, [idx[2], idx[5], idx[6]], ja.map(|d| s * dp * d));
}

#[cfg(test)]
mod tests {
    use super::super::fd::check;
    use super::*;

    #[test]
    fn jacobians_match_finite_differences() {
        let z = [0.0, 0.0, 0.1, 0.4, 0.2, 0.05, 0.3, 0.25, 0.45, 0.1, 0.55];
        let (_, j) = linear(&z);
        check(|q| linear(q).0, z, j, "linear acceleration");
        let za = [0.1, 0.4, 0.3, 0.25, -0.2];
        let (_, ja) = angular(&za);
        check(|q| angular(q).0, za, ja, "angular acceleration");
    }
}
