//! What the band's optimisation minimises besides the band itself: the parameters, obstacles,
//! footprint, start velocity, walls and via-points of one planning request (the problem, kept
//! apart from the solver that minimises it and the assembly that evaluates it), and the seam
//! that makes a generic Levenberg-Marquardt loop a TEB: which variables are fixed (the start and
//! goal poses) and how a step is applied to a band (angles wrapped, intervals kept above a floor).

use super::band::Band;
use super::params::TebParams;
use super::terms::{pdt, px};
use crate::geom::normalize_angle;
use crate::geom::Vec2;
use crate::obstacle::PredictedObstacle;

/// What the optimisation needs besides the band.
#[derive(Debug, Clone, Copy)]
pub struct Context<'a> {
    /// Parameters.
    pub params: &'a TebParams,
    /// Obstacles.
    pub obstacles: &'a [PredictedObstacle],
    /// The vehicle's footprint.
    pub footprint: &'a crate::vehicle::Footprint,
    /// Velocity at the start: forward speed (m/s) and turn rate (rad/s).
    pub start_vel: (f64, f64),
    /// Minimum turning radius (m) (0: differential drive).
    pub r_min: f64,
    /// The walls of a map as a signed distance field, if any.
    pub field: Option<&'a crate::map::DistanceField>,
    /// Via-points the band should pass (m).
    pub via_points: &'a [Vec2],
    /// Stop with the best band so far once this instant has passed.
    pub deadline: Option<std::time::Instant>,
    /// Iterations of this optimisation.
    pub budget: Budget,
}

/// Iterations of one optimisation: teb's no_outer_iterations × no_inner_iterations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Budget {
    /// Outer iterations (resize, re-linearise, adapt weights).
    pub outer: usize,
    /// Levenberg-Marquardt iterations per outer iteration.
    pub inner: usize,
}

impl Budget {
    /// The whole budget of `p`.
    pub fn of(p: &TebParams) -> Self {
        Self {
            outer: p.optim.no_outer_iterations,
            inner: p.optim.no_inner_iterations,
        }
    }
}

/// Shortest interval a step may leave (s).
const DT_FLOOR_S: f64 = 1e-3;

/// The variables an optimisation of an `n`-pose band keeps fixed: the start and goal poses.
pub(crate) fn fixed_variables(n: usize) -> [usize; 6] {
    [0, 1, 2, px(n - 1), px(n - 1) + 1, px(n - 1) + 2]
}

/// `band` moved by the step `delta` into `out`: poses shifted with their angles wrapped to
/// (−π, π], intervals kept at least DT_FLOOR_S.
pub(crate) fn retract(band: &Band, delta: &[f64], out: &mut Band) {
    out.clone_from(band);
    let n = band.len();
    for k in 0..n {
        let q = &mut out.poses[k];
        q.x += delta[px(k)];
        q.y += delta[px(k) + 1];
        q.theta = normalize_angle(q.theta + delta[px(k) + 2]);
        if k + 1 < n {
            out.dts[k] = (out.dts[k] + delta[pdt(k)]).max(DT_FLOOR_S);
        }
    }
}
