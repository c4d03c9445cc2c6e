//! Footprint clearance: the distance (m) from a footprint at a pose to an obstacle or to the map's
//! walls, with its gradient over the pose (x, y, θ).
//!
//! Circles (point, circular, two circles) are exact for every obstacle shape. A line or polygon
//! footprint is exact against point and circle obstacles (the obstacle centre is taken into the
//! robot frame and measured against the outline). A polygon footprint against a polygon obstacle
//! is exact and signed: the distance apart, minus the penetration depth where both are convex
//! and overlap. Otherwise, against a segment or polygon obstacle the obstacle is replaced by its
//! point nearest to the pose. The walls: `vehicle::walls`.

use super::Footprint;
use crate::geom::{Pose2, Vec2};
use crate::obstacle::shape::{polygon_distance, segment};
use crate::obstacle::Shape;

fn rot(t: f64, v: Vec2) -> Vec2 {
    let (s, c) = t.sin_cos();
    Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// d/dθ of rot(θ, v).
fn drot(t: f64, v: Vec2) -> Vec2 {
    let (s, c) = t.sin_cos();
    Vec2::new(-s * v.x - c * v.y, c * v.x - s * v.y)
}

/// Whether the polygon with `n` vertices `v(i)` (in order, either orientation) is convex.
fn convex(n: usize, v: impl Fn(usize) -> Vec2) -> bool {
    let mut sign = 0.0;
    for i in 0..n {
        let (a, b, c) = (v(i), v((i + 1) % n), v((i + 2) % n));
        let z = (b - a).cross(c - b);
        if z.abs() > 1e-12 {
            if sign == 0.0 {
                sign = z.signum();
            } else if z.signum() != sign {
                return false;
            }
        }
    }
    true
}

/// Whether two polygons overlap: a vertex of one inside the other, or two edges crossing.
fn polygons_overlap(nf: usize, w: impl Fn(usize) -> Vec2, no: usize, o: impl Fn(usize) -> Vec2) -> bool {
    use crate::geom::point_in_polygon;
    if (0..nf).any(|i| point_in_polygon(w(i), no, &o)) || (0..no).any(|j| point_in_polygon(o(j), nf, &w)) {
        return true;
    }
    let crosses = |a: Vec2, b: Vec2, c: Vec2, d: Vec2| {
        let side = |p: Vec2, q: Vec2, r: Vec2| (q - p).cross(r - p);
        side(a, b, c) * side(a, b, d) < 0.0 && side(c, d, a) * side(c, d, b) < 0.0
    };
    (0..nf).any(|i| (0..no).any(|j| crosses(w(i), w((i + 1) % nf), o(j), o((j + 1) % no))))
}

/// Signed distance (m) between the polygon footprint `foot` (robot frame) at `pose` and the
/// polygon obstacle `obst` (vertices relative to `at`), with its gradient over (x, y, θ): the
/// exact distance while they are apart; where they overlap and both are convex, minus the
/// penetration depth (the least shift along an edge normal of either that separates them), so
/// an optimiser is pushed out of an obstacle it has entered. None where they overlap and one is
/// not convex. No allocation (it runs per pose per obstacle).
fn polygon_pair(pose: Pose2, foot: &[[f64; 2]], obst: &[Vec2], at: Vec2) -> Option<(f64, [f64; 3])> {
    let (nf, no) = (foot.len(), obst.len());
    if nf < 3 || no < 3 {
        return None;
    }
    let p = pose.pos();
    let (s, c) = pose.theta.sin_cos();
    let w = |i: usize| {
        let v = foot[i % nf];
        p + Vec2::new(c * v[0] - s * v[1], s * v[0] + c * v[1])
    };
    let o = |j: usize| at + obst[j % no];
    let perp = |v: Vec2| Vec2::new(-v.y, v.x);
    if convex(nf, w) && convex(no, o) {
        // Separating axes: the edge normals of both. `best`: the least overlap and d(-overlap).
        let mut best: Option<(f64, [f64; 3])> = None;
        let mut apart = false;
        'axes: for (own, n) in [(true, nf), (false, no)] {
            for i in 0..n {
                let e = if own { w(i + 1) - w(i) } else { o(i + 1) - o(i) };
                let len = e.norm();
                if len < 1e-12 {
                    continue;
                }
                let a = Vec2::new(e.y / len, -e.x / len);
                let span = |m: usize, v: &dyn Fn(usize) -> Vec2| {
                    (0..m).fold((f64::INFINITY, 0, f64::NEG_INFINITY, 0), |acc, k| {
                        let x = v(k).dot(a);
                        let lo = if x < acc.0 { (x, k) } else { (acc.0, acc.1) };
                        let hi = if x > acc.2 { (x, k) } else { (acc.2, acc.3) };
                        (lo.0, lo.1, hi.0, hi.1)
                    })
                };
                let (fmin, imin, fmax, imax) = span(nf, &w);
                let (omin, jmin, omax, jmax) = span(no, &o);
                let (o1, o2) = (fmax - omin, omax - fmin);
                if o1 <= 0.0 || o2 <= 0.0 {
                    apart = true;
                    break 'axes;
                }
                // The footprint's own axes turn with it (its projections on them do not).
                let cand = if o1 < o2 {
                    let dth = if own {
                        -(p - o(jmin)).dot(perp(a))
                    } else {
                        -a.dot(perp(w(imax) - p))
                    };
                    (o1, [-a.x, -a.y, dth])
                } else {
                    let dth = if own {
                        -(o(jmax) - p).dot(perp(a))
                    } else {
                        a.dot(perp(w(imin) - p))
                    };
                    (o2, [a.x, a.y, dth])
                };
                if best.is_none_or(|b| cand.0 < b.0) {
                    best = Some(cand);
                }
            }
        }
        if !apart {
            let (depth, g) = best?;
            return Some((-depth, g));
        }
    } else if polygons_overlap(nf, w, no, o) {
        return None;
    }
    // Apart: the nearest vertex–edge pair.
    let mut best = (f64::INFINITY, [0.0; 3]);
    for i in 0..nf {
        let (wa, wb) = (w(i), w(i + 1));
        for j in 0..no {
            // An obstacle vertex against a footprint edge (the edge moves with the pose).
            let q = o(j);
            let (d, n) = segment(q, wa, wb);
            if d < best.0 {
                let cp = q - n * d;
                best = (d, [-n.x, -n.y, -n.dot(perp(cp - p))]);
            }
            // A footprint vertex against an obstacle edge.
            let (d, n) = segment(wa, o(j), o(j + 1));
            if d < best.0 {
                best = (d, [n.x, n.y, n.dot(perp(wa - p))]);
            }
        }
    }
    Some(best)
}

impl Footprint {
    /// The footprint's circles in the robot frame, (offset (m), radius (m)), and how many of the
    /// two slots are used (0 for outlines); no allocation, it runs per pose per obstacle.
    pub(super) fn circles(&self) -> ([(Vec2, f64); 2], usize) {
        let z = (Vec2::default(), 0.0);
        match *self {
            Self::Point => ([z, z], 1),
            Self::Circular { radius } => ([(Vec2::default(), radius), z], 1),
            Self::TwoCircles {
                front_offset,
                front_radius,
                rear_offset,
                rear_radius,
            } => (
                [
                    (Vec2::new(front_offset, 0.0), front_radius),
                    (Vec2::new(-rear_offset, 0.0), rear_radius),
                ],
                2,
            ),
            Self::Line { .. } | Self::Polygon { .. } => ([z, z], 0),
        }
    }

    /// Distance (m) from the outline (line and polygon footprints, robot frame) to the point
    /// `rel` in the robot frame, with its gradient over `rel`; None for circle footprints.
    fn outline_distance(&self, rel: Vec2) -> Option<(f64, Vec2)> {
        match self {
            Self::Line { line_start, line_end } => Some(segment(
                rel,
                Vec2::new(line_start[0], line_start[1]),
                Vec2::new(line_end[0], line_end[1]),
            )),
            Self::Polygon { vertices } => Some(polygon_distance(rel, vertices.len(), |i| {
                Vec2::new(vertices[i][0], vertices[i][1])
            })),
            _ => None,
        }
    }

    /// Clearance (m) of the footprint at `pose` from `shape` placed at `at`, and d/d(x, y, θ).
    pub fn clearance(&self, pose: Pose2, shape: &Shape, at: Vec2) -> (f64, [f64; 3]) {
        let p = pose.pos();
        if let (Self::Polygon { vertices }, Shape::Polygon { vertices: obstacle }) = (self, shape) {
            if let Some(exact) = polygon_pair(pose, vertices, obstacle, at) {
                return exact;
            }
        }
        if matches!(self, Self::Line { .. } | Self::Polygon { .. }) {
            // The obstacle as a point (and radius) measured in the robot frame.
            let (q, r) = match shape {
                Shape::Point => (at, 0.0),
                Shape::Circle { radius } => (at, *radius),
                other => {
                    let (d, g) = other.distance(at, p);
                    (p - g * d, 0.0)
                }
            };
            let rel = rot(-pose.theta, q - p);
            let (d, g) = self.outline_distance(rel).unwrap_or((f64::INFINITY, Vec2::default()));
            // d(rel)/dp = -R(-θ); d(rel)/dθ = drot(-θ, q - p) · (-1).
            let gw = rot(pose.theta, g);
            let dth = -g.dot(drot(-pose.theta, q - p));
            return (d - r, [-gw.x, -gw.y, dth]);
        }
        let (circles, n) = self.circles();
        if n == 1 && circles[0].0 == Vec2::default() {
            // A circle about the pose: no rotation, no dependence on θ.
            let (d, g) = shape.distance(at, p);
            return (d - circles[0].1, [g.x, g.y, 0.0]);
        }
        let (s, c) = pose.theta.sin_cos();
        let mut best = (f64::INFINITY, [0.0; 3]);
        for &(o, r) in &circles[..n] {
            let ro = Vec2::new(c * o.x - s * o.y, s * o.x + c * o.y);
            let dro = Vec2::new(-s * o.x - c * o.y, c * o.x - s * o.y);
            let (d, g) = shape.distance(at, p + ro);
            if d - r < best.0 {
                best = (d - r, [g.x, g.y, g.dot(dro)]);
            }
        }
        best
    }

    /// Whether the clearance is independent of the heading (a point or a circle about the pose).
    pub fn is_round(&self) -> bool {
        matches!(self, Self::Point | Self::Circular { .. })
    }

    /// Radius of the smallest circle about the pose that holds the footprint (m).
    pub fn bounding_radius(&self) -> f64 {
        match self {
            Self::Point => 0.0,
            Self::Circular { radius } => *radius,
            Self::TwoCircles {
                front_offset,
                front_radius,
                rear_offset,
                rear_radius,
            } => (front_offset + front_radius).max(rear_offset + rear_radius),
            Self::Line { line_start, line_end } => {
                line_start[0].hypot(line_start[1]).max(line_end[0].hypot(line_end[1]))
            }
            Self::Polygon { vertices } => vertices.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gradients_match_finite_differences() {
        let feet = [
            Footprint::Circular { radius: 0.3 },
            Footprint::TwoCircles {
                front_offset: 0.4,
                front_radius: 0.25,
                rear_offset: 0.3,
                rear_radius: 0.2,
            },
            Footprint::Line {
                line_start: [-0.4, 0.0],
                line_end: [0.5, 0.0],
            },
            Footprint::Polygon {
                vertices: vec![[0.5, 0.3], [-0.4, 0.3], [-0.4, -0.3], [0.5, -0.3]],
            },
        ];
        let shapes = [Shape::Point, Shape::Circle { radius: 0.2 }];
        let at = Vec2::new(1.5, 0.9);
        let h = 1e-6;
        for f in &feet {
            for s in &shapes {
                for pose in [Pose2::new(0.1, -0.2, 0.4), Pose2::new(-0.5, 0.6, -1.2)] {
                    let (c, g) = f.clearance(pose, s, at);
                    assert!(c > 0.0);
                    let fd = |dx: f64, dy: f64, dt: f64| {
                        let q = |k: f64| {
                            f.clearance(Pose2::new(pose.x + k * dx, pose.y + k * dy, pose.theta + k * dt), s, at)
                                .0
                        };
                        (q(h) - q(-h)) / (2.0 * h)
                    };
                    let num = [fd(1.0, 0.0, 0.0), fd(0.0, 1.0, 0.0), fd(0.0, 0.0, 1.0)];
                    for i in 0..3 {
                        assert!(
                            (num[i] - g[i]).abs() < 1e-5,
                            "{f:?} {s:?} {pose:?} d{i}: {} vs {}",
                            g[i],
                            num[i]
                        );
                    }
                }
            }
        }
        // A polygon footprint rotated: the obstacle ahead is 0.5 m from the front edge.
        let box_ = &feet[3];
        let (c, _) = box_.clearance(Pose2::new(0.0, 0.0, 0.0), &Shape::Point, Vec2::new(1.0, 0.0));
        assert!((c - 0.5).abs() < 1e-12);
    }

    #[test]
    fn a_polygon_footprint_against_a_polygon_obstacle_is_exact_and_signed() {
        // A 4.5 x 1.8 m car about its rear axle, and a 6 x 3.5 m block at (10, 0.5) turned 0.1 rad.
        let car = Footprint::Polygon {
            vertices: vec![[3.6, 0.9], [-0.9, 0.9], [-0.9, -0.9], [3.6, -0.9]],
        };
        let (hl, hw, th) = (3.0, 1.75, 0.1f64);
        let block: Vec<Vec2> = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]
            .iter()
            .map(|&(a, b)| rot(th, Vec2::new(a * hl, b * hw)))
            .collect();
        let shape = Shape::Polygon {
            vertices: block.clone(),
        };
        let at = Vec2::new(10.0, 0.5);
        // Apart, the nose 1 m short of the block's near face (exact: the nearest corner pair).
        let face = at + rot(th, Vec2::new(-hl, 0.0));
        let behind = Pose2::new(face.x - 4.6 * th.cos(), face.y - 4.6 * th.sin(), th);
        let (d, _) = car.clearance(behind, &shape, at);
        assert!((d - 1.0).abs() < 1e-9, "{d}");
        // Alongside, 0.4 m off the block's side.
        let side = at + rot(th, Vec2::new(-2.0, hw + 0.9 + 0.4));
        let beside = Pose2::new(side.x, side.y, th);
        let (d, _) = car.clearance(beside, &shape, at);
        assert!((d - 0.4).abs() < 1e-9, "{d}");
        // Overlapping: minus the least separating shift; the gradient points the way out.
        let inside = Pose2::new(9.0, 1.8, 0.05);
        let (d, g) = car.clearance(inside, &shape, at);
        assert!(d < -0.5, "{d}");
        let out = car
            .clearance(
                Pose2::new(9.0 + 1e-3 * g[0], 1.8 + 1e-3 * g[1], 0.05 + 1e-3 * g[2]),
                &shape,
                at,
            )
            .0;
        assert!(out > d, "{out} vs {d}");
        // Gradients against finite differences, apart and overlapping, over x, y and θ (off the
        // kinks of parallel edges, where the nearest pair changes).
        let h = 1e-6;
        for pose in [
            Pose2::new(behind.x, behind.y, th + 0.05),
            Pose2::new(beside.x, beside.y, th - 0.03),
            inside,
            Pose2::new(4.0, -3.0, 0.7),
            Pose2::new(11.0, 0.0, 1.3),
            Pose2::new(14.0, 3.5, -2.4),
        ] {
            let (_, g) = car.clearance(pose, &shape, at);
            let q = |k: f64, i: usize| {
                let mut v = [pose.x, pose.y, pose.theta];
                v[i] += k;
                car.clearance(Pose2::new(v[0], v[1], v[2]), &shape, at).0
            };
            for (i, gi) in g.iter().enumerate() {
                let num = (q(h, i) - q(-h, i)) / (2.0 * h);
                assert!((num - gi).abs() < 1e-5, "{pose:?} d{i}: {gi} vs {num}");
            }
        }
    }
}
