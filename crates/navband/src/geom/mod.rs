//! Geometry primitives: 2-D vectors, poses, angle arithmetic and the convex hull.

mod hull;

pub use hull::convex_hull;
use serde::{Deserialize, Serialize};

/// Largest coordinate navband accepts from a file or a caller (m): beyond it the planners' sums
/// lose their metres, and 1e300 overflows them.
pub const MAX_COORDINATE_M: f64 = 1e6;

/// A 2-D vector or point (m).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Vec2 {
    /// x coordinate (m).
    pub x: f64,
    /// y coordinate (m).
    pub y: f64,
}

impl Vec2 {
    /// Builds a vector from its coordinates (m).
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }
    /// Euclidean norm (m).
    pub fn norm(self) -> f64 {
        (self.x * self.x + self.y * self.y).sqrt()
    }
    /// Distance to another point (m).
    pub fn dist(self, o: Vec2) -> f64 {
        (self - o).norm()
    }
    /// Dot product.
    pub fn dot(self, o: Vec2) -> f64 {
        self.x * o.x + self.y * o.y
    }
    /// z component of the cross product.
    pub fn cross(self, o: Vec2) -> f64 {
        self.x * o.y - self.y * o.x
    }
    /// Direction angle atan2(y, x) (rad).
    pub fn angle(self) -> f64 {
        self.y.atan2(self.x)
    }
    /// The vector rotated by `theta` (rad), counter-clockwise.
    pub fn rotated(self, theta: f64) -> Vec2 {
        let (s, c) = theta.sin_cos();
        Vec2::new(c * self.x - s * self.y, s * self.x + c * self.y)
    }
}

impl std::ops::Add for Vec2 {
    type Output = Vec2;
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}
impl std::ops::Sub for Vec2 {
    type Output = Vec2;
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}
impl std::ops::Mul<f64> for Vec2 {
    type Output = Vec2;
    fn mul(self, s: f64) -> Vec2 {
        Vec2::new(self.x * s, self.y * s)
    }
}

/// A planar pose: position (m) and heading `theta` (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose2 {
    /// x position (m).
    pub x: f64,
    /// y position (m).
    pub y: f64,
    /// Heading (rad), in (-pi, pi].
    pub theta: f64,
}

impl Pose2 {
    /// Builds a pose from position (m) and heading (rad).
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Self { x, y, theta }
    }
    /// The position part (m).
    pub fn pos(self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }
}

/// Wraps an angle into (-pi, pi] (rad).
pub fn normalize_angle(a: f64) -> f64 {
    use std::f64::consts::PI;
    // Angles the planner produces are almost always within one turn: skip the division then.
    if a > -PI && a <= PI {
        return a;
    }
    let mut r = a.rem_euclid(std::f64::consts::TAU);
    if r > std::f64::consts::PI {
        r -= std::f64::consts::TAU;
    }
    r
}

/// Whether `p` lies inside the polygon of `n` vertices `v(i)` (even-odd rule); no allocation.
pub fn point_in_polygon(p: Vec2, n: usize, v: &impl Fn(usize) -> Vec2) -> bool {
    if n == 0 {
        return false;
    }
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (v(i), v(j));
        if (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x {
            inside = !inside;
        }
        j = i;
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn normalize_wraps_into_half_open_interval() {
        assert!((normalize_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((normalize_angle(-PI) - PI).abs() < 1e-12);
        assert!((normalize_angle(0.5 - 4.0 * PI) - 0.5).abs() < 1e-12);
    }
}
