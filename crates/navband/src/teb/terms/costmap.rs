//! Clearance of pose k from the map's walls through the signed distance field of the map layer:
//! with c the footprint's clearance from the walls (`vehicle::Footprint::field_clearance`), √w_o · max(0, min_obstacle_dist + ε − c) and
//! √w_inf · max(0, inflation_dist − c), the gradient of c being the field's bilinear gradient.

use super::obstacle::{add_clearance, ClearanceSpec};
use super::Sink;
use crate::geom::Pose2;
use crate::map::DistanceField;
use crate::vehicle::Footprint;

/// Adds the wall-clearance residuals of `footprint` at `pose` with indices `idx` (x, y, θ).
pub fn add(
    sink: &mut Sink,
    footprint: &Footprint,
    field: &DistanceField,
    pose: Pose2,
    idx: [usize; 3],
    spec: &ClearanceSpec,
) {
    // Far from every wall both residuals are zero: a cheap lower bound shows it without
    // sampling the outline, and the zeros added are the same.
    let need = (spec.min_dist + spec.eps).max(spec.inflation);
    if !footprint.is_round() {
        let lb = footprint.field_clearance_lower_bound(pose, field);
        if lb >= need {
            add_clearance(sink, lb, [0.0; 3], idx, spec);
            return;
        }
    }
    let (c, g) = footprint.field_clearance(pose, field);
    add_clearance(sink, c, g, idx, spec);
}
