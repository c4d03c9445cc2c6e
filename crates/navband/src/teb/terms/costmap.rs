//! Clearance of pose k from the map's walls through the signed distance field of the map layer:
//! with c = field(p_k) − footprint radius, √w_o · max(0, min_obstacle_dist + ε − c) and
//! √w_inf · max(0, inflation_dist − c), the gradient of c being the field's bilinear gradient.

use super::Sink;
use crate::geom::Vec2;
use crate::map::DistanceField;

/// Adds the wall-clearance residuals of a pose at `p` with indices `idx`.
#[allow(clippy::too_many_arguments)]
pub fn add(
    sink: &mut Sink,
    field: &DistanceField,
    p: Vec2,
    idx: [usize; 2],
    radius: f64,
    min_dist: f64,
    inflation: f64,
    eps: f64,
    w_o: f64,
    w_inf: f64,
) {
    let (d, g) = field.query(p);
    super::obstacle::add_clearance(sink, d - radius, g, idx, min_dist, inflation, eps, w_o, w_inf);
}
