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
    let (c, g) = footprint.field_clearance(pose, field);
    add_clearance(sink, c, g, idx, spec);
}
