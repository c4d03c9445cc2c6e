//! Time scaling of a returned band: re-timing along its fixed path (the fastest speed profile
//! within the limits) and stretching intervals until every velocity and acceleration limit holds.

use super::band::Band;
use super::limits::{accelerations, limits};
use super::params::TebParams;
use super::terms::velocity::speed;
use crate::geom::normalize_angle;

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
            let vmax = if len < 0.0 {
                p.robot.max_vel_x_backwards
            } else {
                p.robot.max_vel_x
            };
            let need = (len.abs() / (tight * vmax)).max(dth.abs() / (tight * p.robot.max_vel_theta));
            if b.dts[k] < need {
                b.dts[k] = need;
                changed = true;
            }
        }
        vw.clear();
        vw.extend(geo.iter().zip(&b.dts).map(|(&(len, dth), &dt)| (len / dt, dth / dt)));
        let acc = accelerations(b, &vw, v0, p.goal_tolerance.free_goal_vel);
        let n = b.dts.len();
        for (j, &(a, al)) in acc.iter().enumerate() {
            let r = (a.abs() / (tight * p.robot.acc_lim_x)).max(al.abs() / (tight * p.robot.acc_lim_theta));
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
        let mut cap = tight * p.robot.max_vel_x;
        if dth > 1e-12 {
            cap = cap.min(tight * p.robot.max_vel_theta * l / dth);
        }
        len.push(l);
        s.push(cap);
    }
    let a = tight * p.robot.acc_lim_x;
    // Forward: from v0, s_{k+1} - s_k <= a (L_k / s_k + L_{k+1} / s_{k+1}) / 2.
    let v0 = v0.0.max(0.0);
    s[0] = s[0].min(0.5 * (v0 + (v0 * v0 + 4.0 * a * len[0]).sqrt()));
    for k in 0..n - 1 {
        let c = s[k] + 0.5 * a * len[k] / s[k];
        s[k + 1] = s[k + 1].min(0.5 * (c + (c * c + 2.0 * a * len[k + 1]).sqrt()));
    }
    // Backward: to rest at the goal, then the same bound in reverse.
    if !p.goal_tolerance.free_goal_vel {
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
