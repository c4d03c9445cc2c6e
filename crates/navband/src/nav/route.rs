//! The route: the global path on the map to the goal, re-planned at global_rate, the rest of it
//! ahead of the robot (the seed of the local band), and what on it blocks a stuck robot.

use super::command::{xy, Blockage};
use crate::geom::{Pose2, Vec2};
use crate::global::GlobalPlanner;
use crate::map::{Costmap, DistanceField};
use crate::obstacle::PredictedObstacle;

/// The global path and when it was planned.
#[derive(Debug, Default)]
pub(crate) struct Route {
    /// The path's points (m), start to goal; None without a map or before the first plan.
    pub(crate) path: Option<Vec<Vec2>>,
    /// When it was last planned (s).
    pub(crate) planned_s: f64,
    /// The rest of the path ahead, refilled every cycle (kept to reuse its buffer).
    ahead: Vec<Vec2>,
}

impl Route {
    /// Plans the path from `from` to `goal` on `cm` at `now_s` (s); false when there is none (the
    /// previous path, if any, is kept).
    pub(crate) fn plan(&mut self, g: &mut GlobalPlanner, cm: &Costmap, from: Pose2, goal: Pose2, now_s: f64) -> bool {
        self.planned_s = now_s;
        match g.plan(cm, from, goal) {
            Ok(gp) => {
                self.path = Some(gp.poses.iter().map(|q| q.pos()).collect());
                true
            }
            Err(_) => false,
        }
    }

    /// The rest of the path from the point nearest to `at`, starting at `at` (m).
    pub(crate) fn rest(&self, at: Vec2) -> Option<Vec<Vec2>> {
        let mut v = Vec::new();
        self.rest_into(at, &mut v).then_some(v)
    }

    /// [`Self::rest`] into the route's own buffer, reused from cycle to cycle.
    pub(crate) fn ahead(&mut self, at: Vec2) -> Option<&[Vec2]> {
        let mut v = std::mem::take(&mut self.ahead);
        let some = self.rest_into(at, &mut v);
        self.ahead = v;
        some.then_some(&self.ahead[..])
    }

    /// Fills `v` with the rest of the path; false without a path.
    fn rest_into(&self, at: Vec2, v: &mut Vec<Vec2>) -> bool {
        let Some(pp) = self.path.as_ref() else {
            return false;
        };
        let k = (0..pp.len())
            .min_by(|&a, &b| pp[a].dist(at).total_cmp(&pp[b].dist(at)))
            .unwrap_or(0);
        v.clear();
        v.push(at);
        v.extend_from_slice(&pp[(k + 1).min(pp.len() - 1)..]);
        true
    }
}

/// Distance from `p` to the nearest wall of `field` or static obstacle (m), and the unit
/// direction away from it.
fn clearance_at(p: Vec2, field: Option<&DistanceField>, obstacles: &[PredictedObstacle]) -> (f64, Vec2) {
    let mut best = field.map_or((f64::INFINITY, Vec2::default()), |f| f.query(p));
    for o in obstacles.iter().filter(|o| !o.is_dynamic()) {
        let (d, g) = o.shape.distance(o.position, p);
        if d < best.0 {
            best = (d, g);
        }
    }
    let n = best.1.norm();
    (best.0, if n > 1e-12 { best.1 * (1.0 / n) } else { best.1 })
}

/// Width of the passage at `p` (m): from the nearest wall or obstacle through `p` to the next one
/// across, found by sphere tracing along the direction away from the nearest (at most 20 m).
fn passage_width(p: Vec2, field: Option<&DistanceField>, obstacles: &[PredictedObstacle]) -> f64 {
    const MIN_STEP: f64 = 0.02;
    const MAX_RAY: f64 = 20.0;
    let (d0, away) = clearance_at(p, field, obstacles);
    if !d0.is_finite() || away.norm() < 0.5 {
        return 2.0 * d0;
    }
    let mut travelled = 0.0;
    while travelled < MAX_RAY {
        let d = clearance_at(p + away * travelled, field, obstacles).0;
        if d <= 0.0 {
            break;
        }
        travelled += d.max(MIN_STEP);
    }
    d0.max(0.0) + travelled.min(MAX_RAY)
}

/// The narrowest place within `lookahead` (m) along `path` whose width — from the nearest wall
/// of `field` or static obstacle across to the next — is below `needed` (m), sampled every 5 cm.
pub(crate) fn narrow_passage(
    path: &[Vec2],
    field: Option<&DistanceField>,
    obstacles: &[PredictedObstacle],
    needed: f64,
    lookahead: f64,
) -> Option<Blockage> {
    const STEP: f64 = 0.05;
    let mut best: Option<(Vec2, f64)> = None;
    let mut travelled = 0.0;
    for w in path.windows(2) {
        let len = w[0].dist(w[1]);
        let n = (len / STEP).ceil().max(1.0) as usize;
        for i in 0..n {
            let p = w[0] + (w[1] - w[0]) * (i as f64 / n as f64);
            let width = passage_width(p, field, obstacles);
            if width < needed && best.is_none_or(|b| width < b.1) {
                best = Some((p, width));
            }
        }
        travelled += len;
        if travelled >= lookahead {
            break;
        }
    }
    best.map(|(p, width_m)| Blockage::NarrowPassage {
        at: xy(p),
        width_m,
        needed_m: needed,
    })
}

/// Fills `out` with points along `path` (m) every `sep` (m) of its length, the first `sep` from
/// its start, none within `sep` of its end (the goal holds the band there), at most `most` of
/// them (spaced wider on a long path): teb's via-points along the global plan
/// (global_plan_viapoint_sep). Nothing when `sep` <= 0.
pub(crate) fn via_points_along(path: &[Vec2], sep: f64, most: usize, out: &mut Vec<Vec2>) {
    out.clear();
    if !(sep > 0.0) || path.len() < 2 || most == 0 {
        return;
    }
    let total: f64 = path.windows(2).map(|w| w[0].dist(w[1])).sum();
    let sep = sep.max(total / most as f64);
    let mut next = sep;
    let mut walked = 0.0;
    for w in path.windows(2) {
        let len = w[0].dist(w[1]);
        while next <= walked + len && next <= total - sep {
            let t = if len > 0.0 { (next - walked) / len } else { 0.0 };
            out.push(w[0] + (w[1] - w[0]) * t);
            next += sep;
        }
        walked += len;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn via_points_are_spaced_along_the_path_and_capped_in_number() {
        let path = [Vec2::new(0.0, 0.0), Vec2::new(3.0, 0.0), Vec2::new(3.0, 2.0)];
        let mut out = Vec::new();
        via_points_along(&path, 1.0, 100, &mut out);
        // 5 m long: at 1, 2, 3 (the corner) and 4 m; none within 1 m of the end.
        let want = [(1.0, 0.0), (2.0, 0.0), (3.0, 0.0), (3.0, 1.0)];
        assert_eq!(out.len(), want.len(), "{out:?}");
        for (p, w) in out.iter().zip(want) {
            assert!(p.dist(Vec2::new(w.0, w.1)) < 1e-12, "{out:?}");
        }
        // At most 2: spaced 2.5 m apart, so only the one at 2.5 m is more than a spacing from the end.
        via_points_along(&path, 1.0, 2, &mut out);
        assert_eq!(out.len(), 1);
        assert!(out[0].dist(Vec2::new(2.5, 0.0)) < 1e-12, "{out:?}");
        // teb's default -0.1 (and 0) takes none; so does a path of one point.
        via_points_along(&path, -0.1, 100, &mut out);
        assert!(out.is_empty());
        via_points_along(&path, 0.0, 100, &mut out);
        assert!(out.is_empty());
        via_points_along(&path[..1], 1.0, 100, &mut out);
        assert!(out.is_empty());
    }
}
