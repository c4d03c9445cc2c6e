//! Our own per-step check of a CommonRoad drive: the ego's rectangle against the others' outlines
//! and inside the road raster (the official checker judges the written solution).

use super::CrStatus;
use crate::geom::Vec2;
use crate::map::Costmap;
use crate::obstacle::shape::polygon_distance;
use crate::scenario::commonroad::solution::KsSolutionState;
use crate::scenario::commonroad::vehicle::CrVehicle;
use crate::scenario::commonroad::CrScenario;

/// Distance between two convex polygons (m), 0 when they overlap.
pub(super) fn polygon_gap(a: &[Vec2], b: &[Vec2]) -> f64 {
    // Crossing edges with no vertex inside the other polygon: touching all the same.
    let crosses = (0..a.len())
        .any(|i| (0..b.len()).any(|j| segments_cross(a[i], a[(i + 1) % a.len()], b[j], b[(j + 1) % b.len()])));
    if crosses {
        return 0.0;
    }
    // Each vertex's distance to the other polygon (0 inside it).
    let to = |p: &[Vec2], q: &[Vec2]| {
        p.iter()
            .map(|&v| polygon_distance(v, q.len(), |i| q[i]).0)
            .fold(f64::INFINITY, f64::min)
    };
    to(a, b).min(to(b, a))
}

fn segments_cross(p: Vec2, q: Vec2, r: Vec2, s: Vec2) -> bool {
    let d = |a: Vec2, b: Vec2, c: Vec2| (b - a).cross(c - a);
    let (d1, d2, d3, d4) = (d(r, s, p), d(r, s, q), d(p, q, r), d(p, q, s));
    (d1 > 0.0) != (d2 > 0.0) && (d3 > 0.0) != (d4 > 0.0)
}

/// Whether the rectangle's outline, sampled every 10 cm, lies in free road cells.
pub(super) fn on_road(cm: &Costmap, corners: &[Vec2]) -> bool {
    (0..corners.len()).all(|i| {
        let (a, b) = (corners[i], corners[(i + 1) % corners.len()]);
        let n = (a.dist(b) / 0.1).ceil().max(1.0) as usize;
        (0..=n).all(|k| {
            let p = a + (b - a) * (k as f64 / n as f64);
            cm.info
                .world_to_cell(p)
                .is_some_and(|(x, y)| cm.get(x, y) != crate::map::cost::LETHAL)
        })
    })
}

/// Our check of the state `s`: the rectangle against every other road user's occupancy at its
/// step (as the checker encloses an uncertain state; lowering `min_clearance`) and inside the
/// road; the failure, if any.
pub(super) fn collided(
    sc: &CrScenario,
    cm: &Costmap,
    v: &CrVehicle,
    s: &KsSolutionState,
    min_clearance: &mut Option<f64>,
) -> Option<CrStatus> {
    let step = s.time_step;
    let ego = v.outline(Vec2::new(s.x, s.y), s.orientation);
    for ob in sc.obstacles.iter().filter(|x| x.kind != "roadBoundary") {
        let Some(st) = ob.state_at(step) else { continue };
        let d = polygon_gap(&ego, &ob.occupancy(st));
        *min_clearance = Some(min_clearance.map_or(d, |m: f64| m.min(d)));
        if d <= 0.0 {
            return Some(CrStatus::Collision { step, obstacle: ob.id });
        }
    }
    if !on_road(cm, &ego) {
        return Some(CrStatus::OffRoad { step });
    }
    None
}
