//! Footprint clearance from the map's walls (m), with its gradient over the pose (x, y, θ):
//! circles exactly; a line or polygon footprint's outline sampled every 5 cm (half a field cell
//! where the cells are coarser than 10 cm), with cheap lower bounds per piece of the outline that
//! spare the samples where they cannot hold the minimum.

use super::Footprint;
use crate::geom::{Pose2, Vec2};
use crate::map::DistanceField;

/// Longest outline piece of [`Footprint::field_clearance_lower_bound`] (m).
const LOWER_BOUND_PIECE_M: f64 = 0.5;

impl Footprint {
    /// Clearance (m) of the footprint at `pose` from the walls of `field`, and d/d(x, y, θ).
    pub fn field_clearance(&self, pose: Pose2, field: &DistanceField) -> (f64, [f64; 3]) {
        let p = pose.pos();
        let mut best = (f64::INFINITY, [0.0; 3]);
        // One sin/cos per pose, not per sample; the same values rot and drot compute.
        let (s, c) = pose.theta.sin_cos();
        let mut consider = |o: Vec2, r: f64| {
            let (d, g) = field.query(p + Vec2::new(c * o.x - s * o.y, s * o.x + c * o.y));
            if d - r < best.0 {
                best = (
                    d - r,
                    [g.x, g.y, g.dot(Vec2::new(-s * o.x - c * o.y, c * o.x - s * o.y))],
                );
            }
        };
        // Samples finer than half a cell add nothing to the bilinear field but work.
        let spacing = (0.5 * field.info.resolution).max(0.05);
        match self {
            Self::Line { line_start, line_end } => sample_edge(
                Vec2::new(line_start[0], line_start[1]),
                Vec2::new(line_end[0], line_end[1]),
                spacing,
                &mut consider,
            ),
            Self::Polygon { vertices } => {
                for i in 0..vertices.len() {
                    let (a, b) = (vertices[i], vertices[(i + 1) % vertices.len()]);
                    sample_edge(Vec2::new(a[0], a[1]), Vec2::new(b[0], b[1]), spacing, &mut consider);
                }
            }
            _ => {
                let (circles, n) = self.circles();
                for &(o, r) in &circles[..n] {
                    consider(o, r);
                }
            }
        }
        best
    }

    /// A lower bound (m) on [`Self::field_clearance`] at `pose` from a few field queries: the
    /// field at the midpoints of the outline's pieces of at most 0.5 m, less √2 × half a piece.
    /// Every outline point lies within half a piece of a midpoint, and the bilinear field is
    /// √2-Lipschitz (each axis's slope is at most 1, the distance's own), so no outline point is
    /// nearer a wall than the bound. For circle footprints, the exact clearance.
    pub fn field_clearance_lower_bound(&self, pose: Pose2, field: &DistanceField) -> f64 {
        // No piece is below a ceiling of −∞: every one is bounded, none sampled.
        self.field_distance_below(pose, field, f64::NEG_INFINITY)
    }

    /// [`Self::field_clearance`] where it is below `ceiling` (m) — the same value and gradient —
    /// else some lower bound on it at or above `ceiling` (with a zero gradient). The outline is
    /// cut into the pieces of [`Self::field_clearance_lower_bound`]; a piece whose bound is at or
    /// above `ceiling` cannot hold the minimum and is not sampled. Every sample that is taken is
    /// one `field_clearance` takes, in its order, so the first least one is the same.
    pub fn field_clearance_below(&self, pose: Pose2, field: &DistanceField, ceiling: f64) -> (f64, [f64; 3]) {
        let (s, c) = pose.theta.sin_cos();
        let mut best = (f64::INFINITY, [0.0; 3]);
        let bound = self.pruned_outline(pose, field, ceiling, |o, q| {
            let (d, g) = field.query(q);
            if d < best.0 {
                best = (d, [g.x, g.y, g.dot(Vec2::new(-s * o.x - c * o.y, c * o.x - s * o.y))]);
            }
        });
        match bound {
            Some(lb) if lb < best.0 => (lb, [0.0; 3]),
            Some(_) => best,
            None => self.field_clearance(pose, field),
        }
    }

    /// [`Self::field_clearance_below`]'s value alone (m): exact below `ceiling`, else a lower
    /// bound at or above it.
    pub fn field_distance_below(&self, pose: Pose2, field: &DistanceField, ceiling: f64) -> f64 {
        let mut best = f64::INFINITY;
        match self.pruned_outline(pose, field, ceiling, |_, q| best = best.min(field.distance(q))) {
            Some(lb) => best.min(lb),
            None => self.field_clearance(pose, field).0,
        }
    }

    /// Calls `f(offset, world point)` at each outline sample of [`Self::field_clearance`] that
    /// lies on a piece whose lower bound is below `ceiling`, and returns the least bound of the
    /// pieces skipped (∞ when none); None for a footprint of circles (no outline).
    fn pruned_outline(
        &self,
        pose: Pose2,
        field: &DistanceField,
        ceiling: f64,
        mut f: impl FnMut(Vec2, Vec2),
    ) -> Option<f64> {
        let pts: &[[f64; 2]] = match self {
            Self::Line { line_start, line_end } => &[*line_start, *line_end],
            Self::Polygon { vertices } => vertices,
            _ => return None,
        };
        let p = pose.pos();
        let (s, c) = pose.theta.sin_cos();
        let world = |o: Vec2| p + Vec2::new(c * o.x - s * o.y, s * o.x + c * o.y);
        let spacing = (0.5 * field.info.resolution).max(0.05);
        let n = if pts.len() == 2 { 1 } else { pts.len() };
        let mut skipped = f64::INFINITY;
        for i in 0..n {
            let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
            let (a, b) = (Vec2::new(a[0], a[1]), Vec2::new(b[0], b[1]));
            let len = a.dist(b);
            let pieces = ((len / LOWER_BOUND_PIECE_M).ceil() as usize).max(1);
            let half = 0.5 * len / pieces as f64;
            let samples = ((len / spacing).ceil() as usize).max(1);
            let mut piece = usize::MAX;
            let mut open = false;
            for j in 0..=samples {
                let k = (j * pieces / samples).min(pieces - 1);
                if k != piece {
                    piece = k;
                    let mid = a + (b - a) * ((k as f64 + 0.5) / pieces as f64);
                    let lb = field.distance(world(mid)) - std::f64::consts::SQRT_2 * half;
                    open = lb < ceiling;
                    if !open {
                        skipped = skipped.min(lb);
                    }
                }
                if open {
                    let o = a + (b - a) * (j as f64 / samples as f64);
                    f(o, world(o));
                }
            }
        }
        Some(skipped)
    }
}

/// Calls `f` at points along [a, b] at most `spacing` (m) apart, both ends included.
fn sample_edge(a: Vec2, b: Vec2, spacing: f64, f: &mut impl FnMut(Vec2, f64)) {
    let m = ((a.dist(b) / spacing).ceil() as usize).max(1);
    for i in 0..=m {
        f(a + (b - a) * (i as f64 / m as f64), 0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wall_lower_bound_never_exceeds_the_clearance_and_is_close_to_it() {
        use crate::map::GridInfo;
        // Walls: a point-like pillar and an edge, on a coarse (0.2 m) and a fine (0.05 m) grid.
        for res in [0.2, 0.05] {
            let n = (12.0 / res) as usize;
            let info = GridInfo {
                width: n,
                height: n,
                resolution: res,
                origin: Vec2::new(-6.0, -6.0),
                origin_yaw: 0.0,
            };
            let mask: Vec<bool> = (0..n * n)
                .map(|i| {
                    let p = info.cell_center(i % n, i / n);
                    p.y < -4.0 || p.dist(Vec2::new(1.0, 1.0)) < 0.3
                })
                .collect();
            let field = DistanceField::from_mask(info, &mask);
            let car = Footprint::Polygon {
                vertices: vec![[3.7, 0.8], [-0.8, 0.8], [-0.8, -0.8], [3.7, -0.8]],
            };
            let mut worst_gap: f64 = 0.0;
            for k in 0..400 {
                let f = k as f64;
                let pose = Pose2::new(-3.0 + (f * 0.37) % 5.0, -2.5 + (f * 0.23) % 5.0, f * 0.61);
                let lb = car.field_clearance_lower_bound(pose, &field);
                let c = car.field_clearance(pose, &field).0;
                assert!(lb <= c + 1e-9, "res {res} {pose:?}: bound {lb} above clearance {c}");
                worst_gap = worst_gap.max(c - lb);
            }
            // No looser than √2 × a quarter metre plus the sampling of the outline.
            assert!(worst_gap < 0.6, "res {res}: bound {worst_gap} m below");
            // Below a ceiling the pruned outline gives the exact value and gradient; at or
            // above it, a lower bound no lower than the ceiling.
            for k in 0..400 {
                let f = k as f64;
                let pose = Pose2::new(-3.0 + (f * 0.37) % 5.0, -2.5 + (f * 0.23) % 5.0, f * 0.61);
                let exact = car.field_clearance(pose, &field);
                for ceiling in [
                    f64::INFINITY,
                    exact.0 + 0.01,
                    exact.0 - 0.01,
                    0.3,
                    1.0,
                    f64::NEG_INFINITY,
                ] {
                    let below = car.field_clearance_below(pose, &field, ceiling);
                    let value = car.field_distance_below(pose, &field, ceiling);
                    if exact.0 < ceiling {
                        assert_eq!(below, exact, "res {res} {pose:?} ceiling {ceiling}");
                        assert_eq!(value, exact.0);
                    } else {
                        for r in [below.0, value] {
                            assert!(ceiling <= r && r <= exact.0, "{r} not in [{ceiling}, {}]", exact.0);
                        }
                    }
                }
            }
        }
    }
}
