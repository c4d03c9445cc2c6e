//! Clearance of pose k from an obstacle (teb's EdgeObstacle / EdgeInflatedObstacle): with
//! c the footprint's clearance at pose k (see `vehicle::Footprint::clearance`, over x, y and θ),
//! √w_o · max(0, min_obstacle_dist + ε − c) and √w_inf · max(0, inflation_dist − c).

use super::Sink;
use crate::geom::{Pose2, Vec2};
use crate::obstacle::Shape;
use crate::teb::penalty::below;
use crate::vehicle::Footprint;

/// Clearance (m) of a footprint circle of `radius` at `p` from `shape` at `at`, and d/dp.
pub fn clearance(shape: &Shape, at: Vec2, p: Vec2, radius: f64) -> (f64, Vec2) {
    let (d, g) = shape.distance(at, p);
    (d - radius, g)
}

/// Clearance limits and weights of the clearance penalties.
#[derive(Debug, Clone, Copy)]
pub struct ClearanceSpec {
    /// min_obstacle_dist (m).
    pub min_dist: f64,
    /// inflation_dist (m).
    pub inflation: f64,
    /// penalty_epsilon (m).
    pub eps: f64,
    /// Weight of the minimum clearance.
    pub w_o: f64,
    /// Weight of the inflation penalty.
    pub w_inf: f64,
}

/// Adds the clearance residuals of `footprint` at `pose` (variables `idx` = its x, y, θ) from
/// `shape` placed at `at`.
pub fn add(
    sink: &mut Sink,
    footprint: &Footprint,
    pose: Pose2,
    shape: &Shape,
    at: Vec2,
    idx: [usize; 3],
    spec: &ClearanceSpec,
) {
    let (c, g) = footprint.clearance(pose, shape, at);
    add_clearance(sink, c, g, idx, spec);
}

/// The two clearance residuals for a clearance `c` (m) with gradient `g` over (x, y, θ) at
/// `idx`; shared with the wall term.
pub fn add_clearance(sink: &mut Sink, c: f64, g: [f64; 3], idx: [usize; 3], spec: &ClearanceSpec) {
    let (r, dr) = below(c, spec.min_dist, spec.eps);
    let s = spec.w_o.sqrt();
    sink.add(s * r, idx, g.map(|v| s * dr * v));
    if spec.inflation > spec.min_dist {
        let (r, dr) = below(c, spec.inflation, 0.0);
        let s = spec.w_inf.sqrt();
        sink.add(s * r, idx, g.map(|v| s * dr * v));
    }
}
