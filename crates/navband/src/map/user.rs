//! A map file as its user addresses it: the occupancy grid, and for a MovingAI map the
//! benchmark's own coordinates (cells, x right, y down) instead of world metres (y up).

use super::{movingai, CostmapParams, MapError, OccupancyGrid};
use crate::geom::Pose2;
use std::path::Path;

/// A loaded map and the coordinates its user speaks in.
#[derive(Debug, Clone, PartialEq)]
pub struct MapFile {
    /// The occupancy grid.
    pub grid: OccupancyGrid,
    /// For a MovingAI map, its height in cells: user coordinates are benchmark cells (y down).
    pub movingai_height: Option<usize>,
}

impl MapFile {
    /// Loads any supported map (see [`super::load_map`]); a `.map` file is read as MovingAI.
    pub fn load(path: &Path) -> Result<Self, MapError> {
        if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("map")) {
            let m = movingai::load_map(path)?;
            return Ok(Self {
                movingai_height: Some(m.height),
                grid: m.to_occupancy(),
            });
        }
        Ok(Self::from_grid(super::load_map(path)?))
    }

    /// A grid addressed in world metres.
    pub fn from_grid(grid: OccupancyGrid) -> Self {
        Self {
            grid,
            movingai_height: None,
        }
    }

    /// The costmap defaults for this map: costmap_2d's, or no inflation for a MovingAI map
    /// (its benchmark optima are for a point agent).
    pub fn default_costmap_params(&self) -> CostmapParams {
        if self.movingai_height.is_some() {
            CostmapParams {
                robot_radius: 0.0,
                inflation_radius: 0.0,
                ..CostmapParams::default()
            }
        } else {
            CostmapParams::default()
        }
    }

    /// A user coordinate (metres, or benchmark cells for MovingAI) as a world pose.
    pub fn to_world(&self, p: Pose2) -> Pose2 {
        match self.movingai_height {
            Some(h) => Pose2::new(p.x + 0.5, h as f64 - p.y - 0.5, -p.theta),
            None => p,
        }
    }

    /// A world pose in user coordinates.
    pub fn to_user(&self, p: Pose2) -> Pose2 {
        match self.movingai_height {
            Some(h) => Pose2::new(p.x - 0.5, h as f64 - p.y - 0.5, -p.theta),
            None => p,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::GridInfo;

    #[test]
    fn movingai_cells_round_trip_and_flip_y() {
        let info = GridInfo {
            width: 4,
            height: 3,
            resolution: 1.0,
            origin: Default::default(),
            origin_yaw: 0.0,
        };
        let mut m = MapFile::from_grid(OccupancyGrid {
            info,
            data: vec![0; 12],
        });
        assert_eq!(m.to_world(Pose2::new(1.0, 2.0, 0.3)), Pose2::new(1.0, 2.0, 0.3));
        m.movingai_height = Some(3);
        let w = m.to_world(Pose2::new(1.0, 0.0, 0.3));
        assert_eq!(w, Pose2::new(1.5, 2.5, -0.3));
        assert_eq!(m.to_user(w), Pose2::new(1.0, 0.0, 0.3));
        assert_eq!(m.default_costmap_params().robot_radius, 0.0);
    }
}
