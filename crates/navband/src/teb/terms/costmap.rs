//! Clearance of pose k from the map's walls through the signed distance field of the map layer:
//! with c the footprint's clearance from the walls (`vehicle::Footprint::field_clearance`), √w_o · max(0, min_obstacle_dist + ε − c) and
//! √w_inf · max(0, inflation_dist − c), the gradient of c being the field's bilinear gradient.

use super::obstacle::{add_clearance, ClearanceSpec};
use super::Sink;
use crate::geom::{normalize_angle, Pose2};
use crate::map::{DistanceField, FIELD_LIPSCHITZ};
use crate::vehicle::Footprint;

/// Adds the wall-clearance residuals of `footprint` at `pose` with indices `idx` (x, y, θ),
/// remembering in `known` a lower bound on the clearance (m) and the pose it holds at: while that
/// bound, less how far the outline can have moved since (the field's Lipschitz constant times
/// the shift plus the footprint's reach times the turn), stays at or above where the residuals
/// start, they are zero without a query. Otherwise the outline's pieces whose cheap lower bound
/// shows the same are not sampled. The residuals are those of the exact clearance for any
/// earlier pose in `known` (of the same field), or None.
pub fn add(
    sink: &mut Sink,
    footprint: &Footprint,
    field: &DistanceField,
    pose: Pose2,
    idx: [usize; 3],
    spec: &ClearanceSpec,
    known: &mut Option<(f64, Pose2)>,
) {
    let need = (spec.min_dist + spec.eps).max(spec.inflation);
    if let Some((d, q)) = *known {
        let moved =
            q.pos().dist(pose.pos()) + footprint.bounding_radius() * normalize_angle(pose.theta - q.theta).abs();
        // 1 nm more: a bound a few ulps above `need` does not decide it.
        if d - FIELD_LIPSCHITZ * moved >= need + 1e-9 {
            add_clearance(sink, need, [0.0; 3], idx, spec);
            return;
        }
    }
    let (c, g) = footprint.field_clearance_below(pose, field, need);
    *known = Some((c, pose));
    add_clearance(sink, c, g, idx, spec);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::teb::solver::BandMatrix;

    /// Cost, gradient and normal matrix of the residuals at `pose`.
    fn residuals(
        fp: &Footprint,
        field: &DistanceField,
        pose: Pose2,
        spec: &ClearanceSpec,
        known: &mut Option<(f64, Pose2)>,
    ) -> (f64, Vec<f64>, Vec<f64>) {
        let mut h = BandMatrix::default();
        h.reset(3);
        let mut g = vec![0.0; 3];
        let mut sink = Sink {
            cost: 0.0,
            lin: Some((&mut h, &mut g)),
        };
        add(&mut sink, fp, field, pose, [0, 1, 2], spec, known);
        let cost = sink.cost;
        let hs = (0..3)
            .flat_map(|i| (0..=i).map(move |j| (i, j)))
            .map(|(i, j)| h.get(i, j))
            .collect();
        (cost, g, hs)
    }

    #[test]
    fn a_remembered_bound_gives_the_residuals_of_a_fresh_query() {
        // A car's rectangle wandering beside a wall.
        let (field, car) = crate::teb::clearance::tests::car_beside_a_wall();
        let spec = ClearanceSpec {
            min_dist: 0.3,
            inflation: 0.6,
            eps: 0.1,
            w_o: 50.0,
            w_inf: 0.1,
        };
        let mut known = None;
        let (mut skipped, mut active) = (0, 0);
        for k in 0..600 {
            let f = k as f64;
            let pose = Pose2::new(0.02 * f, 0.8 * (0.05 * f).sin(), 0.2 * (0.03 * f).cos());
            let before = known;
            let got = residuals(&car, &field, pose, &spec, &mut known);
            assert_eq!(got, residuals(&car, &field, pose, &spec, &mut None), "{pose:?}");
            skipped += usize::from(before.is_some() && known == before);
            active += usize::from(got.0 > 0.0);
        }
        // Both cases occur: near the wall the residuals, away from it the remembered bound.
        assert!(skipped > 50 && active > 50, "{skipped} skipped, {active} active");
    }
}
