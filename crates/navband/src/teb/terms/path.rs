//! Path-shape terms (teb's EdgeViaPoint and EdgeShortestPath): √w_via · (p_k − via) for each
//! via-point and its nearest pose k, and √w_sp · ‖p_{k+1} − p_k‖ for each interval.

use super::Sink;
use crate::geom::Vec2;

/// Adds the via-point residuals of pose `p` (variables x, y at `idx`) for via-point `via`.
pub fn add_via(sink: &mut Sink, p: Vec2, via: Vec2, idx: [usize; 2], w: f64) {
    let s = w.sqrt();
    sink.add(s * (p.x - via.x), [idx[0]], [s]);
    sink.add(s * (p.y - via.y), [idx[1]], [s]);
}

/// Adds the shortest-path residual of the interval from `a` to `b` (x0, y0, x1, y1 at `idx`).
pub fn add_length(sink: &mut Sink, a: Vec2, b: Vec2, idx: [usize; 4], w: f64) {
    let d = b - a;
    let n = d.norm();
    if n < 1e-12 {
        return;
    }
    let s = w.sqrt();
    let (ux, uy) = (d.x / n, d.y / n);
    sink.add(s * n, idx, [-s * ux, -s * uy, s * ux, s * uy]);
}
