//! Clearance of pose k from the map's walls through the signed distance field of the map layer:
//! with c = field(p_k) − footprint radius, √w_o · max(0, min_obstacle_dist + ε − c) and
//! √w_inf · max(0, inflation_dist − c), the gradient of c being the field's bilinear gradient.

use super::obstacle::{add_clearance, ClearanceSpec};
use super::Sink;
use crate::geom::Vec2;
use crate::map::DistanceField;

/// Adds the wall-clearance residuals of a pose at `p` [m] with indices `idx`.
pub fn add(sink: &mut Sink, field: &DistanceField, p: Vec2, idx: [usize; 2], spec: &ClearanceSpec) {
    let (d, g) = field.query(p);
    add_clearance(sink, d - spec.radius, g, idx, spec);
}
