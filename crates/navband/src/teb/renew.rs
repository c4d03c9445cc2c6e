//! Band renewal: when a warm band has knotted itself into loops or wandered far off its
//! reference path, the planner lets a fresh band compete with it (see `TebPlanner::renewals`).

use super::band::Band;
use super::planner::{Plan, Request, Status};
use crate::geom::normalize_angle;

/// Orders plans: feasible first, then shorter in time.
pub(crate) fn rank(plan: &Plan) -> (bool, f64) {
    (plan.status != Status::Ok, plan.band.duration())
}

/// Total |Δθ| along the headings `th` (rad), and how many full turns they wind beyond the net
/// change from the first to the last (Σ wrapped Δθ minus the wrapped net change is a whole
/// multiple of 2π: a loop makes it non-zero, a detour or a reversing manoeuvre does not).
pub(crate) fn turning(th: impl Iterator<Item = f64>) -> (f64, i64) {
    let (mut first, mut last) = (None, None);
    let (mut abs, mut signed) = (0.0, 0.0);
    for t in th {
        if let Some(prev) = last {
            let d = normalize_angle(t - prev);
            abs += d.abs();
            signed += d;
        }
        first.get_or_insert(t);
        last = Some(t);
    }
    let net = match (first, last) {
        (Some(a), Some(b)) => normalize_angle(b - a),
        _ => 0.0,
    };
    (abs, ((signed - net) / std::f64::consts::TAU).round() as i64)
}

/// Whether the optimised band `b` winds a full turn more (or less) than the reference path (the
/// request's initial path, else the straight line, between the start and goal headings), turns
/// more than two full turns beyond it, or is longer than twice the reference plus 1 m.
pub(crate) fn degenerate(b: &Band, req: &Request) -> bool {
    let line = [req.start.pos(), req.goal.pos()];
    let path = match req.initial_path {
        Some(path) if path.len() >= 2 => path,
        _ => &line[..],
    };
    let dirs = path.windows(2).filter_map(|w| {
        let d = w[1] - w[0];
        (d.norm() > 1e-6).then(|| d.y.atan2(d.x))
    });
    let (ref_turn, ref_winding) = turning(
        std::iter::once(req.start.theta)
            .chain(dirs)
            .chain(std::iter::once(req.goal.theta)),
    );
    let ref_len: f64 = path.windows(2).map(|w| w[0].dist(w[1])).sum();
    let (turn, winding) = turning(b.poses.iter().map(|q| q.theta));
    let len: f64 = b.poses.windows(2).map(|w| w[0].pos().dist(w[1].pos())).sum();
    winding != ref_winding || turn > ref_turn + 2.0 * std::f64::consts::TAU || len > 2.0 * ref_len + 1.0
}
