//! Perception from range scans: the points a laser returns, in the map frame, marked in a rolling
//! window about the robot (as costmap_2d's obstacle layer marks them), points on the known map's
//! walls left out, then clustered and tracked as [`CostmapPerception`] does.

use super::perception::{CostmapPerception, PerceivedObstacle};
use super::TrackerParams;
use crate::geom::Vec2;
use crate::map::{cost, Costmap, DistanceField, GridInfo};
use crate::obstacle::extract::ExtractParams;
use serde::{Deserialize, Serialize};

/// Scan perception settings; units m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScanParams {
    /// Side of the square rolling window about the robot (m) (costmap_2d's local costmap width).
    pub window_m: f64,
    /// Cell side of the window (m).
    pub resolution: f64,
    /// Returns farther than this from the robot are not marked (m) (costmap_2d's
    /// obstacle_max_range).
    pub obstacle_max_range: f64,
    /// A return within this distance of a wall of the known map is that wall, not an obstacle (m).
    pub map_wall_tolerance_m: f64,
}

impl Default for ScanParams {
    fn default() -> Self {
        Self {
            window_m: 8.0,
            resolution: 0.1,
            obstacle_max_range: 2.5,
            map_wall_tolerance_m: 0.15,
        }
    }
}

impl ScanParams {
    /// The first value outside its domain: (name, expected).
    pub fn invalid(&self) -> Option<(&'static str, &'static str)> {
        let window = self.window_m.is_finite() && self.window_m > 0.0 && self.window_m <= 100.0;
        let res = self.resolution.is_finite() && self.resolution >= 0.01 && self.resolution <= self.window_m;
        if !window {
            Some(("window_m", "above 0 and at most 100 m"))
        } else if !res {
            Some(("resolution", "at least 0.01 m and at most window_m"))
        } else if !(self.obstacle_max_range > 0.0 && self.obstacle_max_range.is_finite()) {
            Some(("obstacle_max_range", "a finite distance above 0 m"))
        } else if !(self.map_wall_tolerance_m >= 0.0 && self.map_wall_tolerance_m.is_finite()) {
            Some(("map_wall_tolerance_m", "a finite distance of at least 0 m"))
        } else {
            None
        }
    }
}

/// Scan perception and its tracker.
#[derive(Debug)]
pub struct ScanPerception {
    params: ScanParams,
    window: Costmap,
    inner: CostmapPerception,
}

impl ScanPerception {
    /// A scan perception with `params` (checked by the caller: [`ScanParams::invalid`]) and the
    /// tracker's `tracking` parameters; detections are as uncertain as a window cell.
    pub fn new(params: ScanParams, tracking: TrackerParams) -> Self {
        let n = (params.window_m / params.resolution).ceil().max(1.0) as usize;
        let info = GridInfo {
            width: n,
            height: n,
            resolution: params.resolution,
            origin: Vec2::default(),
            origin_yaw: 0.0,
        };
        let tracking = TrackerParams {
            measurement_std: tracking.measurement_std.max(params.resolution),
            ..tracking
        };
        Self {
            window: Costmap::free(info),
            inner: CostmapPerception::new(ExtractParams::default(), tracking),
            params,
        }
    }

    /// The rolling window as last marked.
    pub fn window(&self) -> &Costmap {
        &self.window
    }

    /// Marks the returns `points` (map frame, m) seen from `robot` (m), `dt` (s) after the
    /// previous scan, and returns the obstacles perceived; returns on the walls of `walls` (the
    /// known map) are left out.
    pub fn update(
        &mut self,
        dt: f64,
        robot: Vec2,
        points: &[Vec2],
        walls: Option<&DistanceField>,
    ) -> Vec<PerceivedObstacle> {
        let info = &mut self.window.info;
        let half = info.width as f64 * info.resolution * 0.5;
        // The window snaps to whole cells so a still obstacle falls in the same cells each scan.
        let snap = |v: f64| ((v - half) / info.resolution).floor() * info.resolution;
        info.origin = Vec2::new(snap(robot.x), snap(robot.y));
        self.window.cost.fill(cost::FREE);
        let max_range = self.params.obstacle_max_range;
        let tolerance = self.params.map_wall_tolerance_m;
        for &p in points {
            if !(p.x.is_finite() && p.y.is_finite()) || p.dist(robot) > max_range {
                continue;
            }
            if walls.is_some_and(|f| f.distance(p) <= tolerance) {
                continue;
            }
            if let Some((x, y)) = self.window.info.world_to_cell(p) {
                let i = self.window.info.index(x, y);
                self.window.cost[i] = cost::LETHAL;
            }
        }
        self.inner.update(dt, &self.window)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Returns of a circle of `radius` at `c` seen from `robot` (the near half), one every 0.5°.
    fn arc(robot: Vec2, c: Vec2, radius: f64) -> Vec<Vec2> {
        let d = c - robot;
        let facing = d.y.atan2(d.x) + std::f64::consts::PI;
        (-90..=90)
            .map(|k| facing + (k as f64).to_radians())
            .map(|a| c + Vec2::new(a.cos(), a.sin()) * radius)
            .collect()
    }

    #[test]
    fn a_walking_circle_becomes_a_moving_track_and_map_walls_are_left_out() {
        let mut sp = ScanPerception::new(ScanParams::default(), TrackerParams::default());
        let wall_info = GridInfo {
            width: 100,
            height: 100,
            resolution: 0.1,
            origin: Vec2::new(-5.0, -5.0),
            origin_yaw: 0.0,
        };
        // A wall along y = 1.0 from x = -5 to 5 in the known map.
        let mask: Vec<bool> = (0..wall_info.len()).map(|i| wall_info.coords(i).1 == 60).collect();
        let field = DistanceField::from_mask(wall_info, &mask);
        let robot = Vec2::default();
        let mut last = Vec::new();
        for k in 0..30 {
            let person = Vec2::new(1.5 - 0.04 * k as f64, -1.0);
            let mut pts = arc(robot, person, 0.25);
            pts.extend((-20..=20).map(|i| Vec2::new(i as f64 * 0.1, 1.05)));
            last = sp.update(0.1, robot, &pts, Some(&field));
        }
        assert_eq!(last.len(), 1, "{last:?}");
        let o = last[0].predicted();
        let v = o
            .motion
            .as_ref()
            .map(|m| m.position_at(1.0) - m.position_at(0.0))
            .unwrap_or_default();
        assert!((v.x + 0.4).abs() < 0.1 && v.y.abs() < 0.1, "velocity {v:?}");
        // Without the map the wall returns are an obstacle of their own.
        let mut bare = ScanPerception::new(ScanParams::default(), TrackerParams::default());
        let pts: Vec<Vec2> = (-20..=20).map(|i| Vec2::new(i as f64 * 0.1, 1.05)).collect();
        assert!(!bare.update(0.1, robot, &pts, None).is_empty());
    }

    #[test]
    fn far_and_invalid_returns_are_ignored() {
        let mut sp = ScanPerception::new(ScanParams::default(), TrackerParams::default());
        let pts = [
            Vec2::new(f64::NAN, 0.0),
            Vec2::new(3.0, 0.0),
            Vec2::new(0.0, f64::INFINITY),
        ];
        assert!(sp.update(0.1, Vec2::default(), &pts, None).is_empty());
        assert!(ScanParams {
            resolution: 0.0,
            ..ScanParams::default()
        }
        .invalid()
        .is_some());
    }
}
