//! Grid geometry (size, resolution, origin) and the occupancy grid of map_server.

use crate::geom::Vec2;

/// Geometry of a grid: `width` x `height` cells of `resolution` (m), cell (0, 0) at the lower
/// left, its lower-left corner at `origin` (m) rotated by `origin_yaw` (rad) (map_server's
/// `origin: [x, y, yaw]`). Cell index is `y * width + x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridInfo {
    /// Cells along x.
    pub width: usize,
    /// Cells along y.
    pub height: usize,
    /// Cell side (m).
    pub resolution: f64,
    /// World position of the lower-left corner of cell (0, 0) (m).
    pub origin: Vec2,
    /// Rotation of the grid in the world (rad).
    pub origin_yaw: f64,
}

impl GridInfo {
    /// Number of cells.
    pub fn len(&self) -> usize {
        self.width * self.height
    }
    /// True when the grid has no cells.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Index of cell (x, y); the caller guarantees it is inside.
    #[inline]
    pub fn index(&self, x: usize, y: usize) -> usize {
        debug_assert!(x < self.width && y < self.height);
        y * self.width + x
    }
    /// Cell coordinates of an index.
    #[inline]
    pub fn coords(&self, i: usize) -> (usize, usize) {
        (i % self.width, i / self.width)
    }
    /// World point (m) to continuous map coordinates in cells (cell (i, j) spans [i, i+1) x [j, j+1)).
    #[inline]
    pub fn world_to_map_f(&self, p: Vec2) -> (f64, f64) {
        let d = p - self.origin;
        if self.origin_yaw == 0.0 {
            return (d.x / self.resolution, d.y / self.resolution);
        }
        let (s, c) = (-self.origin_yaw).sin_cos();
        let (lx, ly) = (c * d.x - s * d.y, s * d.x + c * d.y);
        (lx / self.resolution, ly / self.resolution)
    }
    /// World point (m) to the cell that contains it, or None outside the grid.
    pub fn world_to_cell(&self, p: Vec2) -> Option<(usize, usize)> {
        let (mx, my) = self.world_to_map_f(p);
        if !(mx >= 0.0 && my >= 0.0) {
            return None;
        }
        let (x, y) = (mx.floor() as usize, my.floor() as usize);
        (x < self.width && y < self.height).then_some((x, y))
    }
    /// Continuous map coordinates (cells) to a world point (m).
    pub fn map_f_to_world(&self, mx: f64, my: f64) -> Vec2 {
        let (lx, ly) = (mx * self.resolution, my * self.resolution);
        let (s, c) = self.origin_yaw.sin_cos();
        self.origin + Vec2::new(c * lx - s * ly, s * lx + c * ly)
    }
    /// Centre of cell (x, y) in the world (m).
    pub fn cell_center(&self, x: usize, y: usize) -> Vec2 {
        self.map_f_to_world(x as f64 + 0.5, y as f64 + 0.5)
    }
}

/// An occupancy grid as map_server publishes it: -1 unknown, 0 free .. 100 occupied.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    /// Grid geometry.
    pub info: GridInfo,
    /// Row-major values, row 0 at the bottom (smallest y).
    pub data: Vec<i8>,
}

impl OccupancyGrid {
    /// Value of cell (x, y).
    pub fn get(&self, x: usize, y: usize) -> i8 {
        self.data[self.info.index(x, y)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn world_cell_round_trip_with_rotated_origin() {
        let g = GridInfo {
            width: 10,
            height: 5,
            resolution: 0.5,
            origin: Vec2::new(-1.0, 2.0),
            origin_yaw: 0.3,
        };
        for (x, y) in [(0, 0), (9, 4), (3, 2)] {
            let c = g.cell_center(x, y);
            assert_eq!(g.world_to_cell(c), Some((x, y)));
        }
        assert_eq!(g.world_to_cell(Vec2::new(-5.0, -5.0)), None);
        assert_eq!(g.world_to_cell(Vec2::new(f64::NAN, 0.0)), None);
    }
}
