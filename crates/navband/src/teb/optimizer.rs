//! The band's optimisation: teb's outer loop (resize, re-linearise, raise the obstacle weight)
//! around Levenberg-Marquardt inner iterations on the banded Gauss-Newton system. Buffers live in
//! [`Workspace`] and are reused across calls.

use super::assemble::{evaluate, Scratch, Stage};
use super::band::Band;
pub use super::problem::Context;
use super::problem::{fixed_variables, retract};
use super::solver::BandMatrix;
use crate::geom::normalize_angle;
use crate::obstacle::PredictedObstacle;

impl Workspace {
    /// Forgets what a warm start carries over (damping, adapted weights): for a cold band.
    pub fn forget(&mut self) {
        self.lambda0 = 0.0;
        self.w_turn = 0.0;
    }

    /// What a warm start carries over: the damping and the turning-radius weight.
    pub(crate) fn warm_state(&self) -> (f64, f64) {
        (self.lambda0, self.w_turn)
    }

    /// Restores what [`Self::warm_state`] returned.
    pub(crate) fn set_warm_state(&mut self, (lambda0, w_turn): (f64, f64)) {
        self.lambda0 = lambda0;
        self.w_turn = w_turn;
    }
}

/// Reusable buffers.
#[derive(Debug, Default)]
pub struct Workspace {
    scratch: Scratch,
    /// Damping carried to the next inner loop (0: none yet).
    lambda0: f64,
    /// Turning-radius weight reached by the last optimisation (0: none yet).
    w_turn: f64,
    h: BandMatrix,
    hf: BandMatrix,
    diag: Vec<f64>,
    g: Vec<f64>,
    delta: Vec<f64>,
    trial: Band,
    weights: Vec<f64>,
    /// Pose times frozen at the start of an outer iteration (teb's behaviour) (s).
    frozen_t: Vec<f64>,
}

/// Statistics of one optimisation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct OptStats {
    /// Final cost Σ r².
    pub cost: f64,
    /// Accepted LM steps.
    pub accepted: usize,
    /// Linear solves.
    pub solves: usize,
    /// Whether the deadline cut the optimisation short.
    pub deadline_hit: bool,
}

/// Largest relative shortfall of an interval's turning radius below `r_min`.
fn turning_excess(band: &Band, r_min: f64) -> f64 {
    (0..band.dts.len())
        .map(|k| {
            let (a, c) = (band.poses[k], band.poses[k + 1]);
            let dth = normalize_angle(c.theta - a.theta).abs();
            if dth < 1e-9 {
                0.0
            } else {
                (r_min / (a.pos().dist(c.pos()) / dth) - 1.0).max(0.0)
            }
        })
        .fold(0.0, f64::max)
}

/// Bounds of the damping carried from one cycle to the next.
const LAMBDA_LO: f64 = 1e-5;
/// Upper bound of the carried damping.
const LAMBDA_HI: f64 = 1.0;
/// Damping of a cold band's first step.
const LAMBDA_COLD: f64 = 1e-4;
/// Smallest damping after accepted steps.
const LAMBDA_MIN: f64 = 1e-9;
/// Damping factor after an accepted step.
const LAMBDA_ACCEPTED: f64 = 0.3;
/// Damping factor after a rejected step.
const LAMBDA_REJECTED: f64 = 5.0;
/// Damping factor after a failed factorisation.
const LAMBDA_SINGULAR: f64 = 10.0;
/// Damped solves tried per inner iteration before it gives up.
const MAX_TRIES: usize = 12;
/// Relative decrease of Σr² below which an inner loop has converged.
const CONVERGED_RELATIVE: f64 = 1e-4;
/// Turning-radius excess (relative) that raises its weight: half the status tolerance.
const TURN_EXCESS: f64 = 0.005;
/// Growth of the turning-radius weight per outer iteration, and its cap.
const TURN_WEIGHT_GROWTH: f64 = 10.0;
/// Cap of the turning-radius weight.
const TURN_WEIGHT_MAX: f64 = 1e6;

/// Runs teb's outer loop on `band` in place.
pub fn optimize(band: &mut Band, ctx: &Context, ws: &mut Workspace) -> OptStats {
    let p = ctx.params;
    let mut stats = OptStats::default();
    ws.scratch.forget_walls();
    let mut stage = Stage::teb(p);
    // A warm band keeps the turning-radius weight its predecessor needed.
    stage.w_turn = stage.w_turn.max(ws.w_turn);
    let mut converged = false;
    // Every outer iteration starts from the damping the previous cycle's first one ended with
    // (light damping for a cold band): a warm band then needs few rejected steps.
    let lambda_start = if ws.lambda0 > 0.0 { ws.lambda0 } else { LAMBDA_COLD };
    for outer in 0..ctx.budget.outer {
        let resized = p.trajectory.teb_autosize
            && band.resize(
                p.trajectory.dt_ref,
                p.trajectory.dt_hysteresis,
                p.trajectory.min_samples,
                p.trajectory.max_samples,
                p.navband.trajectory_density,
                p.navband.trajectory_density_gain,
            );
        // A warm band that neither changed size nor moved in the last inner loop is done.
        if converged && !resized {
            break;
        }
        let mut lambda = lambda_start;
        converged = inner_loop(band, ctx, ws, &stage, &mut lambda, &mut stats);
        if outer == 0 {
            ws.lambda0 = lambda.clamp(LAMBDA_LO, LAMBDA_HI);
        }
        if !converged {
            stage.w_obst *= p.optim.weight_adapt_factor;
            stage.w_dyn *= p.optim.weight_adapt_factor;
        }
        // The turning radius is a length residual that teb's weight (1) barely feels; like an
        // augmented-Lagrangian update, its weight grows tenfold after each outer iteration that
        // ends with the radius violated by more than 0.5% (half the tolerance of the status).
        if ctx.r_min > 0.0 && turning_excess(band, ctx.r_min) > TURN_EXCESS {
            stage.w_turn = (stage.w_turn * TURN_WEIGHT_GROWTH).min(TURN_WEIGHT_MAX);
            converged = false;
        }
    }
    ws.w_turn = stage.w_turn;
    stats
}

/// Levenberg-Marquardt iterations at one stage (damping `lambda`: ×0.3 after an accepted step,
/// ×5 after a rejected one); true when converged (relative decrease below 1e-4, or no step
/// improves).
fn inner_loop(
    band: &mut Band,
    ctx: &Context,
    ws: &mut Workspace,
    stage: &Stage,
    lambda: &mut f64,
    stats: &mut OptStats,
) -> bool {
    let p = ctx.params;
    let n = band.len();
    ws.weights.clear();
    ws.weights.extend(
        (0..n - 1).map(|k| band.density_weight(k, p.navband.trajectory_density, p.navband.trajectory_density_gain)),
    );
    let dim = 4 * n - 1;
    // teb's behaviour: the pose times of the moving-obstacle terms are fixed for this stage.
    let frozen = !p.navband.dynamic_obstacle_time_derivative && ctx.obstacles.iter().any(PredictedObstacle::is_dynamic);
    ws.frozen_t.clear();
    if frozen {
        ws.frozen_t.push(0.0);
        for k in 0..n - 1 {
            let t = ws.frozen_t[k] + band.dts[k];
            ws.frozen_t.push(t);
        }
    }
    for _inner in 0..ctx.budget.inner {
        if ctx.deadline.is_some_and(|d| std::time::Instant::now() >= d) {
            stats.deadline_hit = true;
            return true;
        }
        ws.h.reset(dim);
        ws.g.clear();
        ws.g.resize(dim, 0.0);
        let ft = frozen.then_some(&ws.frozen_t[..]);
        let cost = evaluate(
            band,
            ctx,
            &ws.weights,
            stage,
            ft,
            &mut ws.scratch,
            Some((&mut ws.h, &mut ws.g)),
        );
        stats.cost = cost;
        for fixed in fixed_variables(n) {
            ws.h.fix(fixed);
            ws.g[fixed] = 0.0;
        }
        ws.diag.clear();
        ws.diag.extend((0..dim).map(|i| ws.h.get(i, i)));
        let mut improved = false;
        let mut converged = false;
        for _try in 0..MAX_TRIES {
            ws.h.damp(&ws.diag, *lambda);
            ws.hf.copy_from(&ws.h);
            stats.solves += 1;
            if !ws.hf.cholesky() {
                *lambda *= LAMBDA_SINGULAR;
                continue;
            }
            ws.delta.clear();
            ws.delta.extend(ws.g.iter().map(|v| -v));
            ws.hf.solve(&mut ws.delta);
            // The step's first-order decrease of Σr² is −2 gᵀδ; once even that is below the
            // convergence threshold, more damping cannot find a worthwhile step.
            let first_order = -2.0 * ws.g.iter().zip(&ws.delta).map(|(g, d)| g * d).sum::<f64>();
            if first_order <= CONVERGED_RELATIVE * cost.max(1e-12) {
                converged = true;
                break;
            }
            retract(band, &ws.delta, &mut ws.trial);
            let ft = frozen.then_some(&ws.frozen_t[..]);
            let c = evaluate(&ws.trial, ctx, &ws.weights, stage, ft, &mut ws.scratch, None);
            if c < cost {
                std::mem::swap(band, &mut ws.trial);
                stats.cost = c;
                stats.accepted += 1;
                *lambda = (*lambda * LAMBDA_ACCEPTED).max(LAMBDA_MIN);
                improved = true;
                converged = cost - c <= CONVERGED_RELATIVE * cost.max(1e-12);
                break;
            }
            *lambda *= LAMBDA_REJECTED;
        }
        if !improved || converged {
            return true;
        }
    }
    false
}
