//! What a returned band is checked against: velocities, accelerations and turning radius from
//! its poses and intervals, the dense clearance along the interpolated trajectory (samples at
//! most 5 cm apart, footprint included), and a time-scaling pass that makes the limits hold.

use super::band::Band;
use crate::obstacle::PredictedObstacle;
use super::params::TebParams;
use super::terms::velocity::{speed, turn_rate};
use crate::geom::{normalize_angle, Pose2};
use crate::vehicle::Footprint;
use serde::Serialize;

/// Figures of a band.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Figures {
    /// Largest |speed| [m/s].
    pub max_speed_mps: f64,
    /// Largest |turn rate| [rad/s].
    pub max_abs_omega: f64,
    /// Largest |translational acceleration| [m/s²], start and goal included.
    pub max_abs_acc: f64,
    /// Largest |angular acceleration| [rad/s²].
    pub max_abs_alpha: f64,
    /// Largest relative excess over any limit (0 when none).
    pub limit_violation: f64,
    /// Smallest footprint clearance along the interpolated trajectory [m] from the static
    /// obstacles and walls (moving obstacles count here only when frozen).
    pub min_clearance_m: f64,
    /// Smallest footprint clearance at every instant (samples at most 0.05 s and 5 cm apart) from
    /// every obstacle at its predicted position then, walls included [m].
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
fn accelerations(b: &Band, vw: &[(f64, f64)], v0: (f64, f64), free_goal_vel: bool) -> Vec<(f64, f64)> {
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

/// Dense clearance [m] of the band's footprint from the obstacles and the walls of `field`,
/// sampling each interval at most `step` [m] (and 0.05 rad) apart with interpolated poses.
pub fn dense_clearance_with(
    b: &Band,
    obstacles: &[PredictedObstacle],
    field: Option<&crate::map::DistanceField>,
    footprint: &Footprint,
    step: f64,
) -> f64 {
    let mut best = f64::INFINITY;
    let reach = footprint.bounding_radius();
    let mut skip: Vec<bool> = Vec::with_capacity(obstacles.len());
    for k in 0..b.dts.len() {
        let (a, c) = (b.poses[k], b.poses[k + 1]);
        let dth = normalize_angle(c.theta - a.theta);
        // A round footprint does not care about heading; others are sampled every 0.05 rad too.
        let turn = if footprint.is_round() { 0.0 } else { dth.abs() / 0.05 };
        let len = a.pos().dist(c.pos());
        let m = ((len / step).max(turn).ceil() as usize).max(1);
        // An obstacle farther from the interval's start than the best clearance so far plus the
        // interval's length cannot lower it.
        skip.clear();
        skip.extend(
            obstacles
                .iter()
                .map(|o| best.is_finite() && o.shape.distance(o.position, a.pos()).0 - reach - len > best),
        );
        for i in 0..=m {
            let f = i as f64 / m as f64;
            let q = a.pos() + (c.pos() - a.pos()) * f;
            let pose = Pose2::new(q.x, q.y, a.theta + dth * f);
            for (o, far) in obstacles.iter().zip(&skip) {
                if !far {
                    best = best.min(footprint.clearance(pose, &o.shape, o.position).0);
                }
            }
            if let Some(fl) = field {
                best = best.min(footprint.field_clearance(pose, fl).0);
            }
        }
    }
    best
}

/// Dense clearance over time [m]: the footprint along the interpolated trajectory, sampled at
/// most `dt` [s] and 5 cm apart (and 0.05 rad for a footprint that is not round), from every
/// obstacle at its predicted position at that instant and from the walls of `field`.
pub fn dense_predicted_clearance(
    b: &Band,
    obstacles: &[PredictedObstacle],
    field: Option<&crate::map::DistanceField>,
    footprint: &Footprint,
    dt: f64,
) -> f64 {
    dense_clearances(b, obstacles, field, footprint, dt).1
}

/// [`dense_predicted_clearance`] and, from the same samples, the clearance from the static
/// obstacles and walls alone [m]: (static, all).
pub fn dense_clearances(
    b: &Band,
    obstacles: &[PredictedObstacle],
    field: Option<&crate::map::DistanceField>,
    footprint: &Footprint,
    dt: f64,
) -> (f64, f64) {
    let (mut fixed, mut all) = (f64::INFINITY, f64::INFINITY);
    let mut t0 = 0.0;
    let reach = footprint.bounding_radius();
    let mut skip: Vec<bool> = Vec::with_capacity(obstacles.len());
    for k in 0..b.dts.len() {
        let (a, c) = (b.poses[k], b.poses[k + 1]);
        let dth = normalize_angle(c.theta - a.theta);
        let turn = if footprint.is_round() { 0.0 } else { dth.abs() / 0.05 };
        let m = ((b.dts[k] / dt).max(a.pos().dist(c.pos()) / 0.05).max(turn).ceil() as usize).max(1);
        // An obstacle whose distance at the interval's start exceeds the best clearance so far
        // (of the figures it counts in) by more than both can move during the interval cannot
        // lower it: skip its samples.
        let t1 = t0 + b.dts[k];
        skip.clear();
        skip.extend(obstacles.iter().map(|o| {
            let (p0, p1) = (o.at(t0), o.at(t1));
            let moves = p0
                .dist(p1)
                .max(o.velocity(t0).norm() * b.dts[k])
                .max(o.velocity(t1).norm() * b.dts[k]);
            let d = o.shape.distance(p0, a.pos()).0 - reach;
            let best = if o.is_dynamic() { all } else { fixed };
            best.is_finite() && d - 1.5 * moves - a.pos().dist(c.pos()) > best
        }));
        for i in 0..=m {
            let f = i as f64 / m as f64;
            let q = a.pos() + (c.pos() - a.pos()) * f;
            let pose = Pose2::new(q.x, q.y, a.theta + dth * f);
            let t = t0 + f * b.dts[k];
            for (o, far) in obstacles.iter().zip(&skip) {
                if !far {
                    let d = footprint.clearance(pose, &o.shape, o.at(t)).0;
                    all = all.min(d);
                    if !o.is_dynamic() {
                        fixed = fixed.min(d);
                    }
                }
            }
            if let Some(fl) = field {
                let d = footprint.field_clearance(pose, fl).0;
                fixed = fixed.min(d);
                all = all.min(d);
            }
        }
        t0 += b.dts[k];
    }
    (fixed, all)
}

/// Dense clearance [m] of a point (or circle of `radius`) moving along the band from the
/// obstacles, sampling each interval at most `step` [m] apart.
pub fn dense_clearance(b: &Band, obstacles: &[PredictedObstacle], radius: f64, step: f64) -> f64 {
    let fp = if radius > 0.0 {
        Footprint::Circular { radius }
    } else {
        Footprint::Point
    };
    dense_clearance_with(b, obstacles, None, &fp, step)
}

/// The limit figures of a band: largest |v| [m/s], |ω| [rad/s], |a| [m/s²], |α| [rad/s²] and the
/// largest relative excess over a limit.
struct Limits {
    max_speed: f64,
    max_w: f64,
    max_a: f64,
    max_al: f64,
    violation: f64,
}

fn limits(b: &Band, p: &TebParams, v0: (f64, f64)) -> Limits {
    let vw = speeds(b);
    let acc = accelerations(b, &vw, v0, p.free_goal_vel);
    let max_speed = vw.iter().map(|v| v.0.abs()).fold(0.0, f64::max);
    let max_fwd = vw.iter().map(|v| v.0).fold(0.0, f64::max);
    let max_back = vw.iter().map(|v| -v.0).fold(0.0, f64::max);
    let max_w = vw.iter().map(|v| v.1.abs()).fold(0.0, f64::max);
    let max_a = acc.iter().map(|a| a.0.abs()).fold(0.0, f64::max);
    let max_al = acc.iter().map(|a| a.1.abs()).fold(0.0, f64::max);
    let excess = |v: f64, lim: f64| if lim > 0.0 { (v / lim - 1.0).max(0.0) } else { 0.0 };
    let mut viol = excess(max_fwd, p.max_vel_x)
        .max(if p.max_vel_x_backwards > 0.0 {
            excess(max_back, p.max_vel_x_backwards)
        } else {
            0.0
        })
        .max(excess(max_w, p.max_vel_theta))
        .max(excess(max_a, p.acc_lim_x))
        .max(excess(max_al, p.acc_lim_theta));
    if p.min_turning_radius > 0.0 {
        for k in 0..b.dts.len() {
            let (a, c) = (b.poses[k], b.poses[k + 1]);
            let dth = normalize_angle(c.theta - a.theta).abs();
            if dth > 1e-9 {
                viol = viol.max(excess(p.min_turning_radius, a.pos().dist(c.pos()) / dth));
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
    let (fixed, min_predicted_clearance_m) = dense_clearances(b, obstacles, field, footprint, 0.05);
    let min_clearance_m = if obstacles.iter().any(PredictedObstacle::is_dynamic) && !p.include_dynamic_obstacles {
        dense_clearance_with(b, obstacles, field, footprint, 0.05)
    } else {
        fixed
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

/// Stretches intervals until the velocity and acceleration limits hold (to 0.5%), keeping the
/// path: only time changes. At most `rounds` passes; returns the remaining violation.
pub fn time_scale(b: &mut Band, p: &TebParams, v0: (f64, f64), rounds: usize) -> f64 {
    retime(b, p, v0, 0.995);
    stretch(b, p, v0, rounds)
}

/// Stretches intervals in place (no re-timing) until the limits hold; returns the remaining
/// violation. Keeps the optimiser's timing where it is feasible, which moving obstacles need.
pub fn stretch(b: &mut Band, p: &TebParams, v0: (f64, f64), rounds: usize) -> f64 {
    let tight = 0.995;
    // The path stays: each interval's signed length and turn are computed once, and every
    // round's speeds follow from the intervals alone.
    let geo: Vec<(f64, f64)> = (0..b.dts.len())
        .map(|k| {
            let (a, c) = (b.poses[k], b.poses[k + 1]);
            let (v, _) = speed(&[a.x, a.y, a.theta, c.x, c.y, c.theta, 1.0]);
            (v, normalize_angle(c.theta - a.theta))
        })
        .collect();
    let mut vw = Vec::with_capacity(geo.len());
    for _r in 0..rounds {
        let mut changed = false;
        for (k, &(len, dth)) in geo.iter().enumerate() {
            let vmax = if len < 0.0 { p.max_vel_x_backwards } else { p.max_vel_x };
            let need = (len.abs() / (tight * vmax)).max(dth.abs() / (tight * p.max_vel_theta));
            if b.dts[k] < need {
                b.dts[k] = need;
                changed = true;
            }
        }
        vw.clear();
        vw.extend(geo.iter().zip(&b.dts).map(|(&(len, dth), &dt)| (len / dt, dth / dt)));
        let acc = accelerations(b, &vw, v0, p.free_goal_vel);
        let n = b.dts.len();
        for (j, &(a, al)) in acc.iter().enumerate() {
            let r = (a.abs() / (tight * p.acc_lim_x)).max(al.abs() / (tight * p.acc_lim_theta));
            // Rounding leaves r a few ulps above 1 at a junction already at the tight bound.
            if r > 1.0 + 1e-9 {
                // Junction j joins intervals j-1 and j (start: 0; goal: n-1).
                // sqrt(r) fixes an isolated junction (a ∝ 1/ΔT²); a little more converges in
                // fewer passes where neighbouring junctions interact.
                let f = r.powf(0.7).min(1.5);
                let lo = j.saturating_sub(1);
                let hi = j.min(n - 1);
                for dt in &mut b.dts[lo..=hi] {
                    *dt *= f;
                }
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    limits(b, p, v0).violation
}

/// Re-times a forward-driving band along its fixed path: the fastest interval speeds that keep
/// the forward speed, turn rate and translational acceleration within `tight` × their limits
/// (a forward and a backward pass over the speed profile, closed-form per junction), starting at
/// `v0` and stopping at the goal unless free_goal_vel. Bands with a backward or a
/// turn-on-the-spot interval are left as they are.
pub fn retime(b: &mut Band, p: &TebParams, v0: (f64, f64), tight: f64) {
    let n = b.dts.len();
    let mut len = Vec::with_capacity(n);
    let mut s = Vec::with_capacity(n);
    for k in 0..n {
        let (a, c) = (b.poses[k], b.poses[k + 1]);
        let l = a.pos().dist(c.pos());
        let (v, _) = speed(&[a.x, a.y, a.theta, c.x, c.y, c.theta, b.dts[k]]);
        if l < 1e-6 || v < 0.0 {
            return;
        }
        let dth = normalize_angle(c.theta - a.theta).abs();
        let mut cap = tight * p.max_vel_x;
        if dth > 1e-12 {
            cap = cap.min(tight * p.max_vel_theta * l / dth);
        }
        len.push(l);
        s.push(cap);
    }
    let a = tight * p.acc_lim_x;
    // Forward: from v0, s_{k+1} - s_k <= a (L_k / s_k + L_{k+1} / s_{k+1}) / 2.
    let v0 = v0.0.max(0.0);
    s[0] = s[0].min(0.5 * (v0 + (v0 * v0 + 4.0 * a * len[0]).sqrt()));
    for k in 0..n - 1 {
        let c = s[k] + 0.5 * a * len[k] / s[k];
        s[k + 1] = s[k + 1].min(0.5 * (c + (c * c + 2.0 * a * len[k + 1]).sqrt()));
    }
    // Backward: to rest at the goal, then the same bound in reverse.
    if !p.free_goal_vel {
        s[n - 1] = s[n - 1].min((a * len[n - 1]).sqrt());
    }
    for k in (0..n - 1).rev() {
        let c = s[k + 1] + 0.5 * a * len[k + 1] / s[k + 1];
        s[k] = s[k].min(0.5 * (c + (c * c + 2.0 * a * len[k]).sqrt()));
    }
    for k in 0..n {
        b.dts[k] = len[k] / s[k];
    }
}

/// How a band's poses are distributed: the paper's trajectory density, measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DensityStats {
    /// Poses.
    pub poses: usize,
    /// Duration [s].
    pub duration_s: f64,
    /// Path length in bends (interval curvature above `BEND_CURVATURE`) [m].
    pub bend_length_m: f64,
    /// Path length on straights [m].
    pub straight_length_m: f64,
    /// Intervals per metre in bends [1/m].
    pub bend_poses_per_m: f64,
    /// Intervals per metre on straights [1/m].
    pub straight_poses_per_m: f64,
}

/// Curvature above which an interval counts as a bend [1/m] (radius below 4 m).
pub const BEND_CURVATURE: f64 = 0.25;

/// The density figures of `b`.
pub fn density_stats(b: &Band) -> DensityStats {
    let (mut bl, mut bn, mut sl, mut sn) = (0.0, 0usize, 0.0, 0usize);
    for k in 0..b.dts.len() {
        let len = b.poses[k].pos().dist(b.poses[k + 1].pos());
        if b.curvature(k) > BEND_CURVATURE {
            bl += len;
            bn += 1;
        } else {
            sl += len;
            sn += 1;
        }
    }
    let per = |n: usize, l: f64| if l > 0.0 { n as f64 / l } else { 0.0 };
    DensityStats {
        poses: b.len(),
        duration_s: b.duration(),
        bend_length_m: bl,
        straight_length_m: sl,
        bend_poses_per_m: per(bn, bl),
        straight_poses_per_m: per(sn, sl),
    }
}
