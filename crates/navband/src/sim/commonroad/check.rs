//! Our own per-step check of a CommonRoad drive: the ego's rectangle against the others' outlines
//! and inside the road raster (the official checker judges the written solution).

use crate::geom::Vec2;
use crate::map::Costmap;

/// The rectangle of length `l`, width `w` at `c` heading `psi` (m, rad).
pub(super) fn rect(c: Vec2, psi: f64, l: f64, w: f64) -> [Vec2; 4] {
    let (s, co) = psi.sin_cos();
    let corner = |a: f64, b: f64| c + Vec2::new(co * a - s * b, s * a + co * b);
    [
        corner(0.5 * l, 0.5 * w),
        corner(-0.5 * l, 0.5 * w),
        corner(-0.5 * l, -0.5 * w),
        corner(0.5 * l, -0.5 * w),
    ]
}

/// Distance between two convex polygons (m), 0 when they overlap.
pub(super) fn polygon_gap(a: &[Vec2], b: &[Vec2]) -> f64 {
    let inside = |p: Vec2, q: &[Vec2]| crate::geom::point_in_polygon(p, q.len(), &|i| q[i]);
    if a.iter().any(|&p| inside(p, b)) || b.iter().any(|&p| inside(p, a)) {
        return 0.0;
    }
    let edge = |p: Vec2, q: &[Vec2]| {
        (0..q.len())
            .map(|i| crate::obstacle::shape::segment(p, q[i], q[(i + 1) % q.len()]).0)
            .fold(f64::INFINITY, f64::min)
    };
    let ab = a.iter().map(|&p| edge(p, b)).fold(f64::INFINITY, f64::min);
    let ba = b.iter().map(|&p| edge(p, a)).fold(f64::INFINITY, f64::min);
    // Crossing edges without a vertex inside: treat as touching.
    let crosses = (0..a.len())
        .any(|i| (0..b.len()).any(|j| segments_cross(a[i], a[(i + 1) % a.len()], b[j], b[(j + 1) % b.len()])));
    if crosses {
        0.0
    } else {
        ab.min(ba)
    }
}

fn segments_cross(p: Vec2, q: Vec2, r: Vec2, s: Vec2) -> bool {
    let d = |a: Vec2, b: Vec2, c: Vec2| (b - a).cross(c - a);
    let (d1, d2, d3, d4) = (d(r, s, p), d(r, s, q), d(p, q, r), d(p, q, s));
    (d1 > 0.0) != (d2 > 0.0) && (d3 > 0.0) != (d4 > 0.0)
}

/// Whether the rectangle's outline, sampled every 10 cm, lies in free road cells.
pub(super) fn on_road(cm: &Costmap, corners: &[Vec2; 4]) -> bool {
    (0..4).all(|i| {
        let (a, b) = (corners[i], corners[(i + 1) % 4]);
        let n = (a.dist(b) / 0.1).ceil().max(1.0) as usize;
        (0..=n).all(|k| {
            let p = a + (b - a) * (k as f64 / n as f64);
            cm.info
                .world_to_cell(p)
                .is_some_and(|(x, y)| cm.get(x, y) != crate::map::cost::LETHAL)
        })
    })
}
