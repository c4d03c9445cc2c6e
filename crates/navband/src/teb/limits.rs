//! The limit figures of a band from its poses and intervals: velocities, accelerations (start
//! and goal included) and turning radius against teb's limits, and the dense clearances.

use super::band::Band;
use super::clearance::{sample, Sampling};
use super::params::TebParams;
use super::terms::velocity::{speed, turn_rate};
use crate::geom::normalize_angle;
use crate::obstacle::PredictedObstacle;
use crate::vehicle::Footprint;
use serde::Serialize;

/// Figures of a band.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Figures {
    /// Largest |speed| (m/s).
    pub max_speed_mps: f64,
    /// Largest |turn rate| (rad/s).
    pub max_abs_omega: f64,
    /// Largest |translational acceleration| (m/s²), start and goal included.
    pub max_abs_acc: f64,
    /// Largest |angular acceleration| (rad/s²).
    pub max_abs_alpha: f64,
    /// Largest relative excess over any limit (0 when none).
    pub limit_violation: f64,
    /// Smallest footprint clearance along the interpolated trajectory (m) from the static
    /// obstacles and walls (moving obstacles count here only when frozen).
    pub min_clearance_m: f64,
    /// Smallest footprint clearance at every instant (samples at most 0.05 s and 5 cm apart) from
    /// every obstacle at its predicted position then, walls included (m).
    pub min_predicted_clearance_m: f64,
}

fn speeds(b: &Band) -> Vec<(f64, f64)> {
    (0..b.dts.len())
        .map(|k| {
            let (a, c) = (b.poses[k], b.poses[k + 1]);
            let (v, _) = speed(&[a.x, a.y, a.theta, c.x, c.y, c.theta, b.dts[k]]);
            let (w, _) = turn_rate(a.theta, c.theta, b.dts[k]);
            (v, w)
        })
        .collect()
}

/// Accelerations (linear, angular) at each junction, with the start (from `v0`) and the goal
/// (to rest unless `free_goal_vel`).
pub(crate) fn accelerations(b: &Band, vw: &[(f64, f64)], v0: (f64, f64), free_goal_vel: bool) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(vw.len() + 1);
    out.push(((vw[0].0 - v0.0) / b.dts[0], (vw[0].1 - v0.1) / b.dts[0]));
    for k in 0..vw.len().saturating_sub(1) {
        let s = 0.5 * (b.dts[k] + b.dts[k + 1]);
        out.push(((vw[k + 1].0 - vw[k].0) / s, (vw[k + 1].1 - vw[k].1) / s));
    }
    if !free_goal_vel {
        let k = vw.len() - 1;
        out.push((-vw[k].0 / b.dts[k], -vw[k].1 / b.dts[k]));
    }
    out
}

/// The limit figures of a band: largest |v| (m/s), |ω| (rad/s), |a| (m/s²), |α| (rad/s²) and the
/// largest relative excess over a limit.
pub(crate) struct Limits {
    max_speed: f64,
    max_w: f64,
    max_a: f64,
    max_al: f64,
    pub(crate) violation: f64,
}

pub(crate) fn limits(b: &Band, p: &TebParams, v0: (f64, f64)) -> Limits {
    limits_to(b, p, v0, p.goal_tolerance.free_goal_vel)
}

/// The largest relative excess over a limit of `b` (relative; 0 when none) starting at `v0`
/// (m/s, rad/s) and free to move on at its end: the figure of a band's head, which the robot
/// follows while the rest is re-planned.
pub fn open_end_limit_violation(b: &Band, p: &TebParams, v0: (f64, f64)) -> f64 {
    limits_to(b, p, v0, true).violation
}

fn limits_to(b: &Band, p: &TebParams, v0: (f64, f64), free_goal_vel: bool) -> Limits {
    let vw = speeds(b);
    let acc = accelerations(b, &vw, v0, free_goal_vel);
    let max_speed = vw.iter().map(|v| v.0.abs()).fold(0.0, f64::max);
    let max_fwd = vw.iter().map(|v| v.0).fold(0.0, f64::max);
    let max_back = vw.iter().map(|v| -v.0).fold(0.0, f64::max);
    let max_w = vw.iter().map(|v| v.1.abs()).fold(0.0, f64::max);
    let max_a = acc.iter().map(|a| a.0.abs()).fold(0.0, f64::max);
    let max_al = acc.iter().map(|a| a.1.abs()).fold(0.0, f64::max);
    let excess = |v: f64, lim: f64| if lim > 0.0 { (v / lim - 1.0).max(0.0) } else { 0.0 };
    let mut viol = excess(max_fwd, p.robot.max_vel_x)
        .max(if p.robot.max_vel_x_backwards > 0.0 {
            excess(max_back, p.robot.max_vel_x_backwards)
        } else {
            0.0
        })
        .max(excess(max_w, p.robot.max_vel_theta))
        .max(excess(max_a, p.robot.acc_lim_x))
        .max(excess(max_al, p.robot.acc_lim_theta));
    if p.robot.min_turning_radius > 0.0 {
        for k in 0..b.dts.len() {
            let (a, c) = (b.poses[k], b.poses[k + 1]);
            let dth = normalize_angle(c.theta - a.theta).abs();
            if dth > 1e-9 {
                viol = viol.max(excess(p.robot.min_turning_radius, a.pos().dist(c.pos()) / dth));
            }
        }
    }
    Limits {
        max_speed,
        max_w,
        max_a,
        max_al,
        violation: viol,
    }
}

/// The figures of `b`, clearance including the walls of `field`.
pub fn figures(
    b: &Band,
    p: &TebParams,
    v0: (f64, f64),
    obstacles: &[PredictedObstacle],
    field: Option<&crate::map::DistanceField>,
    footprint: &Footprint,
) -> Figures {
    let lim = limits(b, p, v0);
    // One pass over time gives both clearances; frozen moving obstacles need their own.
    let c = sample(b, obstacles, field, footprint, Sampling::Time { dt_s: 0.05 });
    let min_predicted_clearance_m = c.all;
    let min_clearance_m =
        if obstacles.iter().any(PredictedObstacle::is_dynamic) && !p.obstacles.include_dynamic_obstacles {
            sample(b, obstacles, field, footprint, Sampling::Path { step_m: 0.05 }).fixed
        } else {
            c.fixed
        };
    Figures {
        max_speed_mps: lim.max_speed,
        max_abs_omega: lim.max_w,
        max_abs_acc: lim.max_a,
        max_abs_alpha: lim.max_al,
        limit_violation: lim.violation,
        min_clearance_m,
        min_predicted_clearance_m,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Pose2;

    #[test]
    fn the_head_keeps_the_limits_that_the_band_exceeds_farther_along() {
        let p = TebParams::default();
        let v = p.robot.max_vel_x;
        // Straight along x at 0.9 max_vel_x for four intervals of 0.3 s, then one at twice it.
        let mut poses: Vec<Pose2> = (0..=4).map(|k| Pose2::new(0.27 * v * k as f64, 0.0, 0.0)).collect();
        let last = poses[4].x;
        poses.push(Pose2::new(last + 0.6 * v, 0.0, 0.0));
        let band = Band {
            poses,
            dts: vec![0.3; 5],
        };
        let start = (0.9 * v, 0.0);
        assert!(limits(&band, &p, start).violation > 0.5);
        let head = |k: usize| Band {
            poses: band.poses[..=k].to_vec(),
            dts: band.dts[..k].to_vec(),
        };
        // The first three intervals keep every limit, and their end is not asked to stop there.
        assert_eq!(open_end_limit_violation(&head(3), &p, start), 0.0);
        // Reaching the fast interval, the head exceeds them too.
        assert!(open_end_limit_violation(&head(5), &p, start) > 0.5);
    }
}
