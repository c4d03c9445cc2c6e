//! Clearance of pose k from a moving obstacle at the pose's time t_k = Σ_{i<k} ΔT_i (teb's
//! EdgeDynamicObstacle): with c the footprint's clearance from the obstacle at its predicted
//! position o(t_k), √w_d · max(0, min_obstacle_dist + ε − c) and
//! √w_di · max(0, dynamic_obstacle_inflation_dist − c), where c is counted less the
//! prediction's uncertainty margin m(t_k) when the obstacle has one (a tracked obstacle's
//! covariance propagated over the band).
//!
//! teb evaluates o at times frozen when the graph is built; here t_k follows the band, and
//! ∂c/∂ΔT_i = −∇ₚc · ȯ(t_k) for every i < k (translation invariance: moving robot and obstacle
//! together keeps c), so the optimiser may wait for or hurry past a crossing obstacle.
//! The Jacobian row is dense over ΔT_0..ΔT_{k−1}; the gradient is exact, and the Gauss-Newton
//! matrix keeps the couplings inside the band and moves each dropped one onto the two diagonals
//! (|J_u J_v| on both), which keeps the approximation positive semi-definite.

use super::obstacle::ClearanceSpec;
use super::{pdt, Sink};
use crate::geom::Pose2;
use crate::obstacle::PredictedObstacle;
use crate::teb::penalty::below;
use crate::teb::solver::BANDWIDTH;
use crate::vehicle::Footprint;

/// Adds the clearance residuals of `footprint` at pose `k` (`pose`, variables `idx` = its x, y, θ)
/// from `obstacle` predicted at `t_k` (s); with `with_time`, the residuals also depend on
/// ΔT_0..ΔT_{k−1}.
#[allow(clippy::too_many_arguments)]
pub fn add(
    sink: &mut Sink,
    footprint: &Footprint,
    pose: Pose2,
    k: usize,
    obstacle: &PredictedObstacle,
    t_k: f64,
    idx: [usize; 3],
    spec: &ClearanceSpec,
    with_time: bool,
) {
    let at = obstacle.at(t_k);
    let (c, g) = footprint.clearance(pose, &obstacle.shape, at);
    // The clearance less the prediction's uncertainty margin m(t_k).
    let (m, dm_dt) = obstacle.margin(t_k);
    let c = c - m;
    let v = obstacle.velocity(t_k);
    let dc_dt = if with_time {
        -(g[0] * v.x + g[1] * v.y) - dm_dt
    } else {
        0.0
    };
    let parts = [
        (spec.min_dist, spec.eps, spec.w_o, true),
        (spec.inflation, 0.0, spec.w_inf, spec.inflation > spec.min_dist),
    ];
    for (bound, eps, w, on) in parts {
        if !on {
            continue;
        }
        let (r, dr) = below(c, bound, eps);
        let s = w.sqrt();
        add_timed(sink, s * r, idx, g.map(|x| s * dr * x), k, s * dr * dc_dt);
    }
}

/// Adds residual `r` with Jacobian `jac` over the pose variables `idx` and the same entry `jt`
/// over every interval ΔT_i, i < k.
fn add_timed(sink: &mut Sink, r: f64, idx: [usize; 3], jac: [f64; 3], k: usize, jt: f64) {
    sink.add(r, idx, jac);
    if jt == 0.0 {
        return;
    }
    let Some((h, g)) = sink.lin.as_mut() else { return };
    let near = BANDWIDTH / 4; // intervals within the band of each other
    for i in 0..k {
        let ui = pdt(i);
        g[ui] += jt * r;
        // Interval-interval couplings: inside the band kept, the rest moved to the diagonal.
        let lo = i.saturating_sub(near);
        let hi = (i + near).min(k - 1);
        let dropped = k - (hi - lo + 1);
        h.add(ui, ui, jt * jt * (1 + dropped) as f64);
        for j in lo..i {
            h.add(ui, pdt(j), jt * jt);
        }
        // Pose-interval couplings.
        for (a, &u) in idx.iter().enumerate() {
            let v = jac[a] * jt;
            if v == 0.0 {
                continue;
            }
            if u - ui <= BANDWIDTH {
                h.add(u, ui, v);
            } else {
                h.add(u, u, v.abs());
                h.add(ui, ui, v.abs());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Vec2;
    use crate::obstacle::{ObstacleMotion, Shape};

    /// d(residual)/d(x, y, θ, ΔT_0, ΔT_1) against central differences, for a crossing obstacle
    /// under constant acceleration and a two-circle footprint, without and with an uncertainty
    /// margin growing over time.
    #[test]
    fn jacobian_over_pose_and_every_earlier_interval_matches_finite_differences() {
        let o = PredictedObstacle::moving(
            Shape::Circle { radius: 0.1 },
            ObstacleMotion::ConstantAcceleration {
                position: Vec2::new(0.5, -1.0),
                velocity: Vec2::new(0.1, 0.4),
                acceleration: Vec2::new(0.02, -0.03),
            },
        );
        let spread = crate::obstacle::Spread {
            axes: [(0.01, 0.002, 0.01), (0.0025, -0.001, 0.02)],
            sigmas: 1.0,
            max_m: 0.5,
        };
        let (m, dm) = spread.margin(1.6);
        assert!(
            m > 0.1 && m < 0.5 && dm > 0.0,
            "the margin grows at t = 1.6 s: {m} {dm}"
        );
        check(&o, "dynamic obstacle");
        check(&o.clone().with_spread(spread), "dynamic obstacle with a margin");
    }

    fn check(o: &PredictedObstacle, what: &str) {
        let fp = Footprint::TwoCircles {
            front_offset: 0.2,
            front_radius: 0.15,
            rear_offset: 0.1,
            rear_radius: 0.15,
        };
        let spec = ClearanceSpec {
            min_dist: 0.5,
            inflation: 0.6,
            eps: 0.1,
            w_o: 50.0,
            w_inf: 0.1,
        };
        // z = (x, y, θ, ΔT_0, ΔT_1); pose k = 2.
        let put = |s: &mut Sink, z: &[f64; 5]| {
            add(
                s,
                &fp,
                Pose2::new(z[0], z[1], z[2]),
                2,
                o,
                z[3] + z[4],
                [8, 9, 10],
                &spec,
                true,
            );
        };
        let cost = |z: &[f64; 5]| {
            let mut s = Sink { cost: 0.0, lin: None };
            put(&mut s, z);
            s.cost
        };
        let z = [0.6, 0.1, 0.4, 0.7, 0.9];
        let mut h = crate::teb::solver::BandMatrix::default();
        h.reset(11);
        let mut g = vec![0.0; 11];
        let mut s = Sink {
            cost: 0.0,
            lin: Some((&mut h, &mut g)),
        };
        put(&mut s, &z);
        assert!(s.cost > 0.0, "the obstacle is close enough to matter");
        // ∂cost/∂z = 2 Jᵀr.
        let grad = [2.0 * g[8], 2.0 * g[9], 2.0 * g[10], 2.0 * g[pdt(0)], 2.0 * g[pdt(1)]];
        crate::teb::terms::fd::check(cost, z, grad, what);
        assert!(grad[3].abs() > 1e-3, "the time derivative is not zero here");
    }
}
