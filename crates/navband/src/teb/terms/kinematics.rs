//! Non-holonomic kinematics of interval k (teb's EdgeKinematicsDiffDrive / -CarLike):
//! - r_nh = √w_nh · ((cos θ_k + cos θ_{k+1}) d_y − (sin θ_k + sin θ_{k+1}) d_x): zero when both
//!   headings make equal angles with the chord d (a circular arc);
//! - diff drive, forward preference: √w_fd · max(0, −d·h_k);
//! - car-like: √w_tr · max(0, |Δθ| R_min − ‖d‖), which is ρ = ‖d‖/|Δθ| ≥ R_min without the
//!   division.

use super::Sink;
use crate::geom::normalize_angle;

#[cfg(test)]
/// The non-holonomic residual (unweighted) and its partials over (x0, y0, θ0, x1, y1, θ1).
pub fn nh(z: &[f64; 6]) -> (f64, [f64; 6]) {
    let ((s0, c0), (s1, c1)) = (z[2].sin_cos(), z[5].sin_cos());
    nh_sc(z, [s0, c0, s1, c1])
}

/// [`nh`] with [sin θ0, cos θ0, sin θ1, cos θ1] given.
#[inline]
pub fn nh_sc(z: &[f64; 6], trig: [f64; 4]) -> (f64, [f64; 6]) {
    let [x0, y0, _, x1, y1, _] = *z;
    let (dx, dy) = (x1 - x0, y1 - y0);
    let [s0, c0, s1, c1] = trig;
    let r = (c0 + c1) * dy - (s0 + s1) * dx;
    (
        r,
        [
            s0 + s1,
            -(c0 + c1),
            -s0 * dy - c0 * dx,
            -(s0 + s1),
            c0 + c1,
            -s1 * dy - c1 * dx,
        ],
    )
}

#[cfg(test)]
/// Backward travel along the heading of pose k, max(0, −d·h_k), and its partials.
pub fn backward(z: &[f64; 6]) -> (f64, [f64; 6]) {
    let (s, c) = z[2].sin_cos();
    backward_sc(z, s, c)
}

/// [`backward`] with sin θ0 and cos θ0 given.
#[inline]
pub fn backward_sc(z: &[f64; 6], s: f64, c: f64) -> (f64, [f64; 6]) {
    let [x0, y0, _, x1, y1, _] = *z;
    let (dx, dy) = (x1 - x0, y1 - y0);
    let proj = dx * c + dy * s;
    if proj >= 0.0 {
        return (0.0, [0.0; 6]);
    }
    (-proj, [c, s, dx * s - dy * c, -c, -s, 0.0])
}

/// Turning-radius violation max(0, |Δθ| R_min − ‖d‖) and its partials.
pub fn turning(z: &[f64; 6], r_min: f64) -> (f64, [f64; 6]) {
    let [x0, y0, t0, x1, y1, t1] = *z;
    let (dx, dy) = (x1 - x0, y1 - y0);
    let dist = (dx * dx + dy * dy).sqrt().max(1e-12);
    let dth = normalize_angle(t1 - t0);
    let v = dth.abs() * r_min - dist;
    if v <= 0.0 {
        return (0.0, [0.0; 6]);
    }
    let sg = dth.signum() * r_min;
    (v, [dx / dist, dy / dist, -sg, -dx / dist, -dy / dist, sg])
}

/// The kinematic constraints' weights and the minimum turning radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KinematicsSpec {
    /// Minimum turning radius (m); > 0 selects the car-like turning term, otherwise the
    /// differential-drive forward preference.
    pub r_min: f64,
    /// weight_kinematics_nh.
    pub w_nh: f64,
    /// weight_kinematics_forward_drive.
    pub w_fd: f64,
    /// weight_kinematics_turning_radius (adapted).
    pub w_tr: f64,
}

/// Adds the kinematic residuals of an interval given (sin θ0, cos θ0, sin θ1, cos θ1).
#[inline]
pub fn add_sc(sink: &mut Sink, z: &[f64; 6], trig: [f64; 4], idx: [usize; 6], spec: &KinematicsSpec) {
    let (r, j) = nh_sc(z, trig);
    let s = spec.w_nh.sqrt();
    sink.add(s * r, idx, j.map(|d| s * d));
    let ((r, jac), w) = if spec.r_min > 0.0 {
        (turning(z, spec.r_min), spec.w_tr)
    } else {
        (backward_sc(z, trig[0], trig[1]), spec.w_fd)
    };
    if r != 0.0 {
        let s = w.sqrt();
        sink.add(s * r, idx, jac.map(|d| s * d));
    }
}

#[cfg(test)]
mod tests {
    use super::super::fd::check;
    use super::*;

    #[test]
    fn jacobians_match_finite_differences() {
        let z = [0.1, -0.2, 0.3, 0.5, 0.1, 0.9];
        check(|q| nh(q).0, z, nh(&z).1, "nh");
        let zb = [0.5, 0.1, 0.3, 0.1, -0.2, 0.9];
        check(|q| backward(q).0, zb, backward(&zb).1, "backward");
        check(|q| turning(q, 2.0).0, z, turning(&z, 2.0).1, "turning");
        assert!(turning(&z, 2.0).0 > 0.0);
        // An exact arc satisfies the non-holonomic constraint.
        let r = 2.0f64;
        let arc = [0.0, 0.0, 0.0, r * 0.4f64.sin(), r * (1.0 - 0.4f64.cos()), 0.4];
        assert!(nh(&arc).0.abs() < 1e-12);
    }
}
