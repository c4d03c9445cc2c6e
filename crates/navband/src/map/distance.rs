//! Signed Euclidean distance field with bilinear interpolation and its gradient.
//!
//! Each cell centre holds the distance (m) to the boundary of the obstacle region, approximated
//! as (centre-to-centre distance to the nearest cell of the other kind) - resolution/2: positive
//! in free space, negative inside obstacles, zero on the shared edge of a free and an obstacle
//! cell. Queries interpolate bilinearly between centres; outside the grid the border value holds.

use super::{cost, squared_edt, Costmap, GridInfo};
use crate::geom::Vec2;

/// How much [`DistanceField::query`]'s value can change per metre the point moves: √2 for the
/// bilinear interpolation of a 1-Lipschitz distance, 1% more for its f32 rounding.
pub const FIELD_LIPSCHITZ: f64 = std::f64::consts::SQRT_2 * 1.01;

/// A signed distance field over a grid (m).
#[derive(Debug, Clone)]
pub struct DistanceField {
    /// Grid geometry.
    pub info: GridInfo,
    /// Signed distance at each cell centre (m), row-major, row 0 at the bottom.
    pub dist: Vec<f32>,
}

impl DistanceField {
    /// Builds the field from an obstacle mask (true = obstacle).
    pub fn from_mask(info: GridInfo, obstacle: &[bool]) -> Self {
        let (w, h, res) = (info.width, info.height, info.resolution);
        let out = squared_edt(w, h, obstacle);
        let free: Vec<bool> = obstacle.iter().map(|o| !o).collect();
        let inside = squared_edt(w, h, &free);
        let half = 0.5 * res;
        let dist = obstacle
            .iter()
            .zip(out.iter().zip(&inside))
            .map(|(&o, (&d_out, &d_in))| {
                let v = if o {
                    -(d_in.sqrt() * res - half)
                } else {
                    d_out.sqrt() * res - half
                };
                // No obstacle anywhere: a large finite clearance keeps arithmetic finite.
                if v.is_finite() {
                    v as f32
                } else {
                    f32::MAX / 4.0
                }
            })
            .collect();
        Self { info, dist }
    }

    /// The field of a costmap's lethal cells (and unknown cells when `unknown_is_obstacle`).
    pub fn from_costmap(cm: &Costmap, unknown_is_obstacle: bool) -> Self {
        let mask: Vec<bool> = cm
            .cost
            .iter()
            .map(|&c| c == cost::LETHAL || (unknown_is_obstacle && c == cost::NO_INFORMATION))
            .collect();
        Self::from_mask(cm.info, &mask)
    }

    /// Signed distance (m) at a world point and its gradient (m/m) in world axes.
    pub fn query(&self, p: Vec2) -> (f64, Vec2) {
        let (w, h) = (self.info.width, self.info.height);
        let (mx, my) = self.info.world_to_map_f(p);
        let (u, v) = (mx - 0.5, my - 0.5);
        let (i0, fx) = split(u, w);
        let (j0, fy) = split(v, h);
        let i1 = (i0 + 1).min(w - 1);
        let j1 = (j0 + 1).min(h - 1);
        let at = |i: usize, j: usize| self.dist[j * w + i] as f64;
        let (d00, d10, d01, d11) = (at(i0, j0), at(i1, j0), at(i0, j1), at(i1, j1));
        let d = d00 * (1.0 - fx) * (1.0 - fy) + d10 * fx * (1.0 - fy) + d01 * (1.0 - fx) * fy + d11 * fx * fy;
        // Outside the grid the border value holds, so the gradient along a clamped axis is zero.
        let gu = if u <= 0.0 || u >= (w - 1) as f64 {
            0.0
        } else {
            ((d10 - d00) * (1.0 - fy) + (d11 - d01) * fy) / self.info.resolution
        };
        let gv = if v <= 0.0 || v >= (h - 1) as f64 {
            0.0
        } else {
            ((d01 - d00) * (1.0 - fx) + (d11 - d10) * fx) / self.info.resolution
        };
        if self.info.origin_yaw == 0.0 {
            return (d, Vec2::new(gu, gv));
        }
        let (s, c) = self.info.origin_yaw.sin_cos();
        (d, Vec2::new(c * gu - s * gv, s * gu + c * gv))
    }

    /// Signed distance (m) at a world point: [`Self::query`]'s value, without the gradient (the
    /// clearance samplers' many queries).
    #[inline]
    pub fn distance(&self, p: Vec2) -> f64 {
        let (w, h) = (self.info.width, self.info.height);
        let (mx, my) = self.info.world_to_map_f(p);
        let (i0, fx) = split(mx - 0.5, w);
        let (j0, fy) = split(my - 0.5, h);
        let i1 = (i0 + 1).min(w - 1);
        let j1 = (j0 + 1).min(h - 1);
        let at = |i: usize, j: usize| self.dist[j * w + i] as f64;
        let (d00, d10, d01, d11) = (at(i0, j0), at(i1, j0), at(i0, j1), at(i1, j1));
        d00 * (1.0 - fx) * (1.0 - fy) + d10 * fx * (1.0 - fy) + d01 * (1.0 - fx) * fy + d11 * fx * fy
    }
}

/// Lower sample index and fraction for a continuous coordinate over `n` samples, clamped.
fn split(u: f64, n: usize) -> (usize, f64) {
    if n < 2 || u.is_nan() || u <= 0.0 {
        return (0, 0.0);
    }
    let max = (n - 1) as f64;
    if u >= max {
        return (n - 2, 1.0);
    }
    // u is positive here, so truncation is the floor (and no libm call without SSE4.1).
    let i = u as usize;
    (i, u - i as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn info(w: usize, h: usize) -> GridInfo {
        GridInfo {
            width: w,
            height: h,
            resolution: 0.1,
            origin: Vec2::new(-1.0, -0.5),
            origin_yaw: 0.0,
        }
    }

    #[test]
    fn cell_values_match_brute_force() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let (w, h) = (23, 19);
        let mask: Vec<bool> = (0..w * h).map(|_| rng.random_bool(0.08)).collect();
        let f = DistanceField::from_mask(info(w, h), &mask);
        for y in 0..h {
            for x in 0..w {
                let mut best = f64::INFINITY;
                for sy in 0..h {
                    for sx in 0..w {
                        if mask[sy * w + sx] != mask[y * w + x] {
                            best = best.min(((x as f64 - sx as f64).powi(2) + (y as f64 - sy as f64).powi(2)).sqrt());
                        }
                    }
                }
                let want = (best * 0.1 - 0.05) * if mask[y * w + x] { -1.0 } else { 1.0 };
                let got = f.dist[y * w + x] as f64;
                assert!((got - want).abs() < 1e-5, "({x},{y}) {got} vs {want}");
                let c = f.info.cell_center(x, y);
                assert!((f.distance(c) - want).abs() < 1e-5);
            }
        }
    }

    #[test]
    fn the_value_alone_is_the_querys_value() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(23);
        let (w, h) = (30, 20);
        let mask: Vec<bool> = (0..w * h).map(|_| rng.random_bool(0.05)).collect();
        for yaw in [0.0, 0.7] {
            let f = DistanceField::from_mask(
                GridInfo {
                    origin_yaw: yaw,
                    ..info(w, h)
                },
                &mask,
            );
            // Inside and outside the grid, where the border value holds.
            for _ in 0..500 {
                let p = Vec2::new(rng.random_range(-2.0..4.0), rng.random_range(-2.0..4.0));
                assert_eq!(f.distance(p), f.query(p).0, "{p:?} yaw {yaw}");
            }
        }
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let (w, h) = (30, 30);
        let mask: Vec<bool> = (0..w * h).map(|_| rng.random_bool(0.03)).collect();
        let f = DistanceField::from_mask(info(w, h), &mask);
        let eps = 1e-6;
        for _ in 0..300 {
            let p = Vec2::new(rng.random_range(-0.9..1.9), rng.random_range(-0.4..2.4));
            let (_, g) = f.query(p);
            let gx = (f.distance(p + Vec2::new(eps, 0.0)) - f.distance(p - Vec2::new(eps, 0.0))) / (2.0 * eps);
            let gy = (f.distance(p + Vec2::new(0.0, eps)) - f.distance(p - Vec2::new(0.0, eps))) / (2.0 * eps);
            // A point on a cell-centre line has a one-sided kink; skip those rare samples.
            let (u, v) = f.info.world_to_map_f(p);
            let near_kink = |t: f64| ((t - 0.5) - (t - 0.5).round()).abs() < 1e-4;
            if near_kink(u) || near_kink(v) {
                continue;
            }
            assert!(
                (g.x - gx).abs() < 1e-4 && (g.y - gy).abs() < 1e-4,
                "{p:?}: {g:?} vs ({gx},{gy})"
            );
        }
    }
}
