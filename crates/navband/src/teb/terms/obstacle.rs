//! Clearance of pose k from an obstacle (teb's EdgeObstacle / EdgeInflatedObstacle): with
//! c = distance(shape, p_k) − footprint radius,
//! √w_o · max(0, min_obstacle_dist + ε − c) and √w_inf · max(0, inflation_dist − c).

use super::Sink;
use crate::geom::Vec2;
use crate::obstacle::Shape;
use crate::teb::penalty::below;

/// Clearance [m] of the footprint circle of `radius` at `p` from `shape` at `at`, and d/dp.
pub fn clearance(shape: &Shape, at: Vec2, p: Vec2, radius: f64) -> (f64, Vec2) {
    let (d, g) = shape.distance(at, p);
    (d - radius, g)
}

/// Adds the clearance residuals of a pose at (x, y) with indices `idx`.
#[allow(clippy::too_many_arguments)]
pub fn add(
    sink: &mut Sink,
    shape: &Shape,
    at: Vec2,
    p: Vec2,
    idx: [usize; 2],
    radius: f64,
    min_dist: f64,
    inflation: f64,
    eps: f64,
    w_o: f64,
    w_inf: f64,
) {
    let (c, g) = clearance(shape, at, p, radius);
    add_clearance(sink, c, g, idx, min_dist, inflation, eps, w_o, w_inf);
}

/// The two clearance residuals for a clearance `c` [m] with gradient `g` over (x, y) at `idx`;
/// shared with the wall term.
#[allow(clippy::too_many_arguments)]
pub fn add_clearance(
    sink: &mut Sink,
    c: f64,
    g: Vec2,
    idx: [usize; 2],
    min_dist: f64,
    inflation: f64,
    eps: f64,
    w_o: f64,
    w_inf: f64,
) {
    let (r, dr) = below(c, min_dist, eps);
    let s = w_o.sqrt();
    sink.add(s * r, idx, [s * dr * g.x, s * dr * g.y]);
    if inflation > min_dist {
        let (r, dr) = below(c, inflation, 0.0);
        let s = w_inf.sqrt();
        sink.add(s * r, idx, [s * dr * g.x, s * dr * g.y]);
    }
}
