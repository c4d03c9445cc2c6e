//! Obstacle shapes and their distance kernels: the distance (m) from a point to the shape and
//! its gradient with respect to the point (a pure function of shape and point).

use crate::geom::Vec2;
use serde::{Deserialize, Serialize};

/// An obstacle's shape, in world coordinates at the obstacle's reference position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Shape {
    /// A point.
    Point,
    /// A circle of `radius` (m).
    Circle {
        /// Radius (m).
        radius: f64,
    },
    /// A segment from `a` to `b`, relative to the reference position (m).
    Segment {
        /// First end (m).
        a: Vec2,
        /// Second end (m).
        b: Vec2,
    },
    /// A convex or simple polygon, vertices relative to the reference position (m).
    Polygon {
        /// Vertices (m).
        vertices: Vec<Vec2>,
    },
}

/// Distance from `p` to segment [a, b] (m) and its gradient with respect to `p`.
pub fn segment(p: Vec2, a: Vec2, b: Vec2) -> (f64, Vec2) {
    let ab = b - a;
    let l2 = ab.dot(ab);
    let t = if l2 > 0.0 {
        ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = a + ab * t;
    let d = p - q;
    let n = d.norm();
    if n > 1e-12 {
        (n, d * (1.0 / n))
    } else {
        (0.0, Vec2::default())
    }
}

/// Distance (m) from `p` to the polygon with `n` vertices `v(i)` (0 inside) and its gradient
/// over p; no allocation (it runs per pose per obstacle).
pub fn polygon_distance(p: Vec2, n: usize, v: impl Fn(usize) -> Vec2) -> (f64, Vec2) {
    if n == 0 {
        return segment(p, Vec2::default(), Vec2::default());
    }
    if n >= 3 && crate::geom::point_in_polygon(p, n, &v) {
        return (0.0, Vec2::default());
    }
    let mut best = (f64::INFINITY, Vec2::default());
    for i in 0..n {
        let s = segment(p, v(i), v((i + 1) % n));
        if s.0 < best.0 {
            best = s;
        }
    }
    best
}

impl Shape {
    /// Largest distance of the shape's boundary from its reference position (m).
    pub fn extent(&self) -> f64 {
        match self {
            Self::Point => 0.0,
            Self::Circle { radius } => *radius,
            Self::Segment { a, b } => a.norm().max(b.norm()),
            Self::Polygon { vertices } => vertices.iter().map(|v| v.norm()).fold(0.0, f64::max),
        }
    }

    /// Distance (m) from `p` to the shape placed at `at` (0 inside), and d(distance)/dp.
    pub fn distance(&self, at: Vec2, p: Vec2) -> (f64, Vec2) {
        match self {
            Self::Point => segment(p, at, at),
            Self::Circle { radius } => {
                let (d, g) = segment(p, at, at);
                if d > *radius {
                    (d - radius, g)
                } else {
                    (0.0, Vec2::default())
                }
            }
            Self::Segment { a, b } => segment(p, at + *a, at + *b),
            Self::Polygon { vertices } => polygon_distance(p - at, vertices.len(), |i| vertices[i]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_and_gradients() {
        let at = Vec2::new(1.0, 1.0);
        let shapes = [
            Shape::Point,
            Shape::Circle { radius: 0.3 },
            Shape::Segment {
                a: Vec2::new(-1.0, 0.0),
                b: Vec2::new(1.0, 0.5),
            },
            Shape::Polygon {
                vertices: vec![Vec2::new(-0.5, -0.5), Vec2::new(0.5, -0.5), Vec2::new(0.0, 0.6)],
            },
        ];
        let eps = 1e-7;
        for s in &shapes {
            for p in [Vec2::new(3.0, 2.0), Vec2::new(-1.0, 0.3), Vec2::new(1.2, -2.0)] {
                let (d, g) = s.distance(at, p);
                let dx = (s.distance(at, p + Vec2::new(eps, 0.0)).0 - s.distance(at, p - Vec2::new(eps, 0.0)).0)
                    / (2.0 * eps);
                let dy = (s.distance(at, p + Vec2::new(0.0, eps)).0 - s.distance(at, p - Vec2::new(0.0, eps)).0)
                    / (2.0 * eps);
                assert!(d > 0.0);
                assert!((g.x - dx).abs() < 1e-6 && (g.y - dy).abs() < 1e-6, "{s:?} {p:?}");
            }
        }
        assert_eq!(shapes[3].distance(at, at).0, 0.0);
        assert!((shapes[1].distance(at, Vec2::new(2.0, 1.0)).0 - 0.7).abs() < 1e-12);
    }
}
