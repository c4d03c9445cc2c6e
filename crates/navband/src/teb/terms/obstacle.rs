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

/// Footprint radius, clearance limits and weights of the clearance penalties.
#[derive(Debug, Clone, Copy)]
pub struct ClearanceSpec {
    /// Footprint radius [m].
    pub radius: f64,
    /// min_obstacle_dist [m].
    pub min_dist: f64,
    /// inflation_dist [m].
    pub inflation: f64,
    /// penalty_epsilon [m].
    pub eps: f64,
    /// Weight of the minimum clearance.
    pub w_o: f64,
    /// Weight of the inflation penalty.
    pub w_inf: f64,
}

/// Adds the clearance residuals of a pose at `p` [m] (variables `idx` = its x, y) from `shape`
/// placed at `at`.
pub fn add(sink: &mut Sink, shape: &Shape, at: Vec2, p: Vec2, idx: [usize; 2], spec: &ClearanceSpec) {
    let (c, g) = clearance(shape, at, p, spec.radius);
    add_clearance(sink, c, g, idx, spec);
}

/// The two clearance residuals for a clearance `c` [m] (footprint included) with gradient `g`
/// over (x, y) at `idx`; shared with the wall term.
pub fn add_clearance(sink: &mut Sink, c: f64, g: Vec2, idx: [usize; 2], spec: &ClearanceSpec) {
    let (r, dr) = below(c, spec.min_dist, spec.eps);
    let s = spec.w_o.sqrt();
    sink.add(s * r, idx, [s * dr * g.x, s * dr * g.y]);
    if spec.inflation > spec.min_dist {
        let (r, dr) = below(c, spec.inflation, 0.0);
        let s = spec.w_inf.sqrt();
        sink.add(s * r, idx, [s * dr * g.x, s * dr * g.y]);
    }
}
