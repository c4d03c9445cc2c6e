//! A costmap with costmap_2d's cost values, built from an occupancy grid by the static layer's
//! rules and inflated by the inflation layer's exponential decay.
//!
//! Inflation: a cell at distance `d` (m) from the nearest lethal cell (centre to centre, exact
//! Euclidean) gets 254 at `d = 0`, 253 for `d <= inscribed_radius`, and
//! `floor(252 * exp(-cost_scaling_factor * (d - inscribed_radius)))` for
//! `d <= inflation_radius`; it keeps the larger of that and its own cost. An unknown cell (255)
//! takes an inflated cost only when it is at least inscribed, as costmap_2d does.

use super::{squared_edt, GridInfo, MapError, OccupancyGrid};
use serde::{Deserialize, Serialize};

/// costmap_2d cost values.
pub mod cost {
    /// Free space.
    pub const FREE: u8 = 0;
    /// Within the inscribed radius of a lethal cell: the robot's centre here means collision.
    pub const INSCRIBED: u8 = 253;
    /// An obstacle.
    pub const LETHAL: u8 = 254;
    /// Unknown space.
    pub const NO_INFORMATION: u8 = 255;
}

/// Static-layer and inflation-layer parameters, with costmap_2d's names and defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct CostmapParams {
    /// Occupancy value (0..100) at or above which a cell is lethal.
    pub lethal_cost_threshold: i8,
    /// Keep unknown cells unknown (255) rather than free.
    pub track_unknown_space: bool,
    /// Map every non-lethal known cell to free rather than scaling its occupancy.
    pub trinary_costmap: bool,
    /// Inscribed radius of the robot (m).
    pub robot_radius: f64,
    /// Distance to which obstacle costs are inflated (m).
    pub inflation_radius: f64,
    /// Exponential decay rate of the inflated cost (1/m).
    pub cost_scaling_factor: f64,
}

impl Default for CostmapParams {
    fn default() -> Self {
        Self {
            lethal_cost_threshold: 100,
            track_unknown_space: true,
            trinary_costmap: true,
            robot_radius: 0.46,
            inflation_radius: 0.55,
            cost_scaling_factor: 10.0,
        }
    }
}

impl CostmapParams {
    /// Checks that every value is in its domain; `source` names the parameters in the error.
    pub fn validate(&self, source: &std::path::Path) -> Result<(), MapError> {
        let bad = |field: &str, expected: &str, found: f64| MapError::Field {
            path: source.to_path_buf(),
            field: field.into(),
            expected: expected.into(),
            found: found.to_string(),
        };
        if !(self.robot_radius.is_finite() && self.robot_radius >= 0.0) {
            return Err(bad("robot_radius", "a finite number >= 0 [m]", self.robot_radius));
        }
        if !(self.inflation_radius.is_finite() && self.inflation_radius >= 0.0) {
            return Err(bad(
                "inflation_radius",
                "a finite number >= 0 [m]",
                self.inflation_radius,
            ));
        }
        if self.robot_radius > 1e3 || self.inflation_radius > 1e3 {
            return Err(bad(
                "inflation_radius",
                "at most 1000 [m] (and robot_radius too)",
                self.inflation_radius.max(self.robot_radius),
            ));
        }
        // Below the robot's radius the inflation layer would leave cells within the inscribed
        // radius uncosted, and a path through them would touch the walls.
        if self.inflation_radius < self.robot_radius {
            return Err(bad(
                "inflation_radius",
                "at least robot_radius [m] (cells within the robot's radius must be inscribed)",
                self.inflation_radius,
            ));
        }
        if !(self.cost_scaling_factor.is_finite() && self.cost_scaling_factor >= 0.0) {
            return Err(bad(
                "cost_scaling_factor",
                "a finite number >= 0 [1/m]",
                self.cost_scaling_factor,
            ));
        }
        if !(1..=100).contains(&self.lethal_cost_threshold) {
            return Err(bad(
                "lethal_cost_threshold",
                "1..=100",
                self.lethal_cost_threshold as f64,
            ));
        }
        Ok(())
    }
}

/// A grid of costmap_2d costs (0 free .. 252 inflated, 253 inscribed, 254 lethal, 255 unknown).
#[derive(Debug, Clone, PartialEq)]
pub struct Costmap {
    /// Grid geometry.
    pub info: GridInfo,
    /// Row-major costs, row 0 at the bottom.
    pub cost: Vec<u8>,
}

impl Costmap {
    /// An all-free costmap.
    pub fn free(info: GridInfo) -> Self {
        Self {
            cost: vec![cost::FREE; info.len()],
            info,
        }
    }

    /// The static layer's cost for each cell of `grid`, without inflation.
    pub fn from_occupancy_static(grid: &OccupancyGrid, p: &CostmapParams) -> Self {
        let cost = grid
            .data
            .iter()
            .map(|&v| {
                if v == -1 {
                    if p.track_unknown_space {
                        cost::NO_INFORMATION
                    } else {
                        cost::FREE
                    }
                } else if v >= p.lethal_cost_threshold {
                    cost::LETHAL
                } else if p.trinary_costmap || v <= 0 {
                    cost::FREE
                } else {
                    // costmap_2d scales 0..100 to 0..254 for a graded map.
                    let scale = v as f64 / p.lethal_cost_threshold as f64;
                    (scale * cost::LETHAL as f64) as u8
                }
            })
            .collect();
        Self { info: grid.info, cost }
    }

    /// Static layer plus inflation layer.
    pub fn from_occupancy(grid: &OccupancyGrid, p: &CostmapParams) -> Self {
        let mut cm = Self::from_occupancy_static(grid, p);
        cm.inflate(p);
        cm
    }

    /// Applies the inflation layer in place (see the module doc for the formula).
    pub fn inflate(&mut self, p: &CostmapParams) {
        let sources: Vec<bool> = self.cost.iter().map(|&c| c == cost::LETHAL).collect();
        let d2 = squared_edt(self.info.width, self.info.height, &sources);
        let res = self.info.resolution;
        for (c, &d2) in self.cost.iter_mut().zip(&d2) {
            let d = d2.sqrt() * res;
            if d2 == 0.0 || d > p.inflation_radius {
                continue;
            }
            let inflated = inflation_cost(d, p);
            *c = if *c == cost::NO_INFORMATION {
                if inflated >= cost::INSCRIBED {
                    inflated
                } else {
                    cost::NO_INFORMATION
                }
            } else {
                (*c).max(inflated)
            };
        }
    }

    /// Cost of cell (x, y).
    pub fn get(&self, x: usize, y: usize) -> u8 {
        self.cost[self.info.index(x, y)]
    }
}

/// The inflation layer's cost at distance `d` (m) from a lethal cell.
pub fn inflation_cost(d: f64, p: &CostmapParams) -> u8 {
    if d <= 0.0 {
        cost::LETHAL
    } else if d <= p.robot_radius {
        cost::INSCRIBED
    } else {
        let factor = (-p.cost_scaling_factor * (d - p.robot_radius)).exp();
        ((cost::INSCRIBED - 1) as f64 * factor) as u8
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Vec2;
    use rand::{Rng, SeedableRng};

    fn grid(w: usize, h: usize, data: Vec<i8>, res: f64) -> OccupancyGrid {
        OccupancyGrid {
            info: GridInfo {
                width: w,
                height: h,
                resolution: res,
                origin: Vec2::new(0.0, 0.0),
                origin_yaw: 0.0,
            },
            data,
        }
    }

    #[test]
    fn inflation_matches_brute_force() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let (w, h) = (40, 30);
        let data: Vec<i8> = (0..w * h)
            .map(|_| match rng.random_range(0..100) {
                0..=2 => 100,
                3 => -1,
                _ => 0,
            })
            .collect();
        let g = grid(w, h, data, 0.05);
        let p = CostmapParams::default();
        let cm = Costmap::from_occupancy(&g, &p);
        let stat = Costmap::from_occupancy_static(&g, &p);
        for y in 0..h {
            for x in 0..w {
                let mut best = f64::INFINITY;
                for sy in 0..h {
                    for sx in 0..w {
                        if g.get(sx, sy) == 100 {
                            let d = ((x as f64 - sx as f64).powi(2) + (y as f64 - sy as f64).powi(2)).sqrt();
                            best = best.min(d * 0.05);
                        }
                    }
                }
                let own = stat.get(x, y);
                let want = if best == 0.0 {
                    cost::LETHAL
                } else if best > p.inflation_radius {
                    own
                } else {
                    let c = inflation_cost(best, &p);
                    if own == cost::NO_INFORMATION {
                        if c >= cost::INSCRIBED {
                            c
                        } else {
                            own
                        }
                    } else {
                        own.max(c)
                    }
                };
                assert_eq!(cm.get(x, y), want, "cell ({x},{y}), distance {best}");
            }
        }
    }

    #[test]
    fn inflation_cost_follows_costmap_2d_formula() {
        let p = CostmapParams::default();
        assert_eq!(inflation_cost(0.0, &p), 254);
        assert_eq!(inflation_cost(0.46, &p), 253);
        assert_eq!(inflation_cost(0.5, &p), (252.0 * (-10.0f64 * 0.04).exp()) as u8);
    }

    #[test]
    fn unknown_cells_follow_track_unknown_space() {
        let g = grid(2, 1, vec![-1, 50], 1.0);
        let mut p = CostmapParams::default();
        assert_eq!(Costmap::from_occupancy_static(&g, &p).cost, vec![255, 0]);
        p.track_unknown_space = false;
        p.trinary_costmap = false;
        assert_eq!(Costmap::from_occupancy_static(&g, &p).cost, vec![0, 127]);
    }
}
