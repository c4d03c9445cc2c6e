//! Messages to library types and back. Every incoming value is checked here: a malformed
//! message is an error naming the field, never a panic and never a NaN handed to the planner.

use crate::msg;
use navband::geom::{Pose2, Vec2};
use navband::map::{GridInfo, OccupancyGrid};
use navband::obstacle::{ObstacleMotion, PredictedObstacle, Shape};

/// Most obstacles an ObstacleArrayMsg may carry, and most vertices per obstacle.
pub const MAX_OBSTACLES: usize = 10_000;
/// Most rays a scan may have.
pub const MAX_RAYS: usize = 100_000;

/// A rigid 2-D transform: x (m), y (m), yaw (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Transform(pub Pose2);

impl Transform {
    /// From [x, y, yaw].
    pub fn from_array(t: [f64; 3]) -> Self {
        Self(Pose2::new(t[0], t[1], t[2]))
    }

    /// A point of the child frame in the parent frame (m).
    pub fn point(&self, p: Vec2) -> Vec2 {
        self.0.pos() + p.rotated(self.0.theta)
    }

    /// A direction (a velocity) of the child frame in the parent frame.
    pub fn vector(&self, v: Vec2) -> Vec2 {
        v.rotated(self.0.theta)
    }

    /// A pose of the child frame in the parent frame.
    pub fn pose(&self, q: Pose2) -> Pose2 {
        let p = self.point(q.pos());
        Pose2::new(p.x, p.y, navband::geom::normalize_angle(q.theta + self.0.theta))
    }
}

fn finite(name: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{name}: expected a finite number, found {v}"))
    }
}

/// A pose message as a planar pose (m, rad).
pub fn pose(p: &msg::Pose, field: &str) -> Result<Pose2, String> {
    let x = finite(&format!("{field}.position.x"), p.position.x)?;
    let y = finite(&format!("{field}.position.y"), p.position.y)?;
    let yaw = p
        .orientation
        .yaw()
        .ok_or_else(|| format!("{field}.orientation: expected a finite non-zero quaternion"))?;
    Ok(Pose2::new(x, y, yaw))
}

/// A planar pose as a pose message.
pub fn pose_msg(q: Pose2) -> msg::Pose {
    msg::Pose {
        position: msg::Point { x: q.x, y: q.y, z: 0.0 },
        orientation: msg::Quaternion::from_yaw(q.theta),
    }
}

/// An occupancy grid message as the library's grid (map_server's values: -1 unknown, 0..100).
pub fn grid(m: &msg::OccupancyGrid) -> Result<OccupancyGrid, String> {
    let (w, h) = (m.info.width as usize, m.info.height as usize);
    let cells = w
        .checked_mul(h)
        .filter(|&n| n > 0 && n <= navband::limits::Limit::MapCells.get_usize())
        .ok_or_else(|| {
            format!(
                "info.width x info.height: expected 1 to {} cells, found {w} x {h} ({})",
                navband::limits::Limit::MapCells.get(),
                navband::limits::Limit::MapCells.hint()
            )
        })?;
    if m.data.len() != cells {
        return Err(format!(
            "data: expected width x height = {cells} cells, found {}",
            m.data.len()
        ));
    }
    let res = f64::from(m.info.resolution);
    if !(res.is_finite() && res > 0.0) {
        return Err(format!("info.resolution: expected a cell side above 0 m, found {res}"));
    }
    if let Some(v) = m.data.iter().find(|&&v| !(-1..=100).contains(&v)) {
        return Err(format!("data: expected -1 (unknown) or 0..100, found {v}"));
    }
    let origin = pose(&m.info.origin, "info.origin")?;
    Ok(OccupancyGrid {
        info: GridInfo {
            width: w,
            height: h,
            resolution: res,
            origin: origin.pos(),
            origin_yaw: origin.theta,
        },
        data: m.data.clone(),
    })
}

/// The obstacles of an ObstacleArrayMsg in the map frame (`to_map` takes the message's frame
/// there): one point is a point (radius 0) or a circle, two a segment, more a polygon; the velocity is
/// `velocities.twist.linear` (m/s) in the message's frame.
pub fn obstacles(m: &msg::ObstacleArrayMsg, to_map: Transform) -> Result<Vec<PredictedObstacle>, String> {
    if m.obstacles.len() > MAX_OBSTACLES {
        return Err(format!(
            "obstacles: expected at most {MAX_OBSTACLES}, found {}",
            m.obstacles.len()
        ));
    }
    let mut out = Vec::with_capacity(m.obstacles.len());
    for (i, o) in m.obstacles.iter().enumerate() {
        let field = format!("obstacles[{i}]");
        if o.polygon.points.is_empty() || o.polygon.points.len() > MAX_OBSTACLES {
            return Err(format!(
                "{field}.polygon.points: expected 1 to {MAX_OBSTACLES} points, found {}",
                o.polygon.points.len()
            ));
        }
        let mut pts = Vec::with_capacity(o.polygon.points.len());
        for (j, p) in o.polygon.points.iter().enumerate() {
            let x = finite(&format!("{field}.polygon.points[{j}].x"), f64::from(p.x))?;
            let y = finite(&format!("{field}.polygon.points[{j}].y"), f64::from(p.y))?;
            pts.push(to_map.point(Vec2::new(x, y)));
        }
        let radius = finite(&format!("{field}.radius"), o.radius)?;
        if radius < 0.0 {
            return Err(format!("{field}.radius: expected at least 0 m, found {radius}"));
        }
        let lin = o.velocities.twist.linear;
        let v = Vec2::new(
            finite(&format!("{field}.velocities.twist.linear.x"), lin.x)?,
            finite(&format!("{field}.velocities.twist.linear.y"), lin.y)?,
        );
        let v = to_map.vector(v);
        let c = pts.iter().fold(Vec2::default(), |a, &p| a + p) * (1.0 / pts.len() as f64);
        let shape = match pts.len() {
            1 if radius > 0.0 => Shape::Circle { radius },
            1 => Shape::Point,
            2 => Shape::Segment {
                a: pts[0] - c,
                b: pts[1] - c,
            },
            _ => Shape::Polygon {
                vertices: pts.iter().map(|&p| p - c).collect(),
            },
        };
        out.push(if v.norm() > 0.0 {
            PredictedObstacle::moving(
                shape,
                ObstacleMotion::ConstantVelocity {
                    position: c,
                    velocity: v,
                },
            )
        } else {
            PredictedObstacle::fixed(shape, c)
        });
    }
    Ok(out)
}

/// The returns of a scan in the map frame: `laser` is the laser's pose there; ranges outside
/// [range_min, range_max] or not finite are no return.
pub fn scan_points(m: &msg::LaserScan, laser: Pose2) -> Result<Vec<Vec2>, String> {
    if m.ranges.len() > MAX_RAYS {
        return Err(format!(
            "ranges: expected at most {MAX_RAYS} rays, found {}",
            m.ranges.len()
        ));
    }
    let a0 = finite("angle_min", f64::from(m.angle_min))?;
    let da = finite("angle_increment", f64::from(m.angle_increment))?;
    let (lo, hi) = (f64::from(m.range_min), f64::from(m.range_max));
    if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > lo) {
        return Err(format!(
            "range_min, range_max: expected 0 <= range_min < range_max, found {lo} and {hi}"
        ));
    }
    let frame = Transform(laser);
    Ok(m.ranges
        .iter()
        .enumerate()
        .filter(|(_, r)| r.is_finite() && f64::from(**r) >= lo && f64::from(**r) <= hi)
        .map(|(i, &r)| {
            let a = a0 + da * i as f64;
            frame.point(Vec2::new(a.cos(), a.sin()) * f64::from(r))
        })
        .collect())
}

/// A path message of `points` (m) in `frame`, headings along the path.
pub fn path(points: &[Vec2], frame: &str, stamp: msg::Time) -> msg::Path {
    let header = msg::Header {
        stamp,
        frame_id: frame.into(),
    };
    let poses = points
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            let (a, b) = if i + 1 < points.len() {
                (p, points[i + 1])
            } else {
                (points[i.saturating_sub(1)], p)
            };
            let d = b - a;
            msg::PoseStamped {
                header: header.clone(),
                pose: pose_msg(Pose2::new(p.x, p.y, d.y.atan2(d.x))),
            }
        })
        .collect();
    msg::Path { header, poses }
}

/// A band as a path message: each pose stamped `now_s` plus its time along the band (s).
pub fn band_path(band: &navband::teb::Band, frame: &str, now_s: f64) -> msg::Path {
    let mut t = now_s;
    let poses = band
        .poses
        .iter()
        .enumerate()
        .map(|(i, &q)| {
            if i > 0 {
                t += band.dts.get(i - 1).copied().unwrap_or(0.0);
            }
            msg::PoseStamped {
                header: msg::Header {
                    stamp: msg::Time::from_secs(t),
                    frame_id: frame.into(),
                },
                pose: pose_msg(q),
            }
        })
        .collect();
    msg::Path {
        header: msg::Header {
            stamp: msg::Time::from_secs(now_s),
            frame_id: frame.into(),
        },
        poses,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn obstacle(points: &[(f32, f32)], radius: f64, v: (f64, f64)) -> msg::ObstacleMsg {
        let mut o = msg::ObstacleMsg {
            radius,
            ..Default::default()
        };
        o.polygon.points = points.iter().map(|&(x, y)| msg::Point32 { x, y, z: 0.0 }).collect();
        o.velocities.twist.linear = msg::Vector3 { x: v.0, y: v.1, z: 0.0 };
        o
    }

    #[test]
    fn obstacles_take_their_shapes_frames_and_age() {
        let m = msg::ObstacleArrayMsg {
            obstacles: vec![
                obstacle(&[(1.0, 0.0)], 0.3, (1.0, 0.0)),
                obstacle(&[(0.0, 0.0), (2.0, 0.0)], 0.0, (0.0, 0.0)),
                obstacle(&[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)], 0.0, (0.0, 0.0)),
            ],
            ..Default::default()
        };
        let to_map = Transform::from_array([10.0, 0.0, std::f64::consts::FRAC_PI_2]);
        let o = obstacles(&m, to_map).unwrap();
        assert_eq!(o[0].shape, Shape::Circle { radius: 0.3 });
        // (1, 0) in the odom frame is (10, 1) in the map; its velocity (1, 0) is (0, 1) there.
        let p = o[0].at(0.5);
        assert!((p.x - 10.0).abs() < 1e-9 && (p.y - 1.5).abs() < 1e-9, "{p:?}");
        assert!(matches!(o[1].shape, Shape::Segment { .. }) && o[1].motion.is_none());
        assert!(matches!(o[2].shape, Shape::Polygon { .. }));
    }

    #[test]
    fn malformed_messages_name_the_field() {
        let bad = msg::ObstacleArrayMsg {
            obstacles: vec![obstacle(&[(f32::NAN, 0.0)], 0.0, (0.0, 0.0))],
            ..Default::default()
        };
        let e = obstacles(&bad, Transform::default()).unwrap_err();
        assert!(e.contains("obstacles[0].polygon.points[0].x"), "{e}");
        let mut g = msg::OccupancyGrid::default();
        g.info.width = 3;
        g.info.height = 2;
        g.info.resolution = 0.05;
        g.data = vec![0; 5];
        assert!(grid(&g).unwrap_err().contains("data"));
        g.data = vec![0, 0, 0, 0, 0, 101];
        assert!(grid(&g).unwrap_err().contains("101"));
        g.data[5] = 100;
        g.info.origin.orientation = msg::Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 0.0,
        };
        assert!(grid(&g).unwrap_err().contains("info.origin.orientation"));
        g.info.origin.orientation = msg::Quaternion::from_yaw(0.0);
        g.info.width = u32::MAX;
        assert!(grid(&g).unwrap_err().contains("cells"));
    }

    #[test]
    fn scan_points_land_where_the_rays_end() {
        let m = msg::LaserScan {
            angle_min: 0.0,
            angle_max: 1.6,
            angle_increment: std::f32::consts::FRAC_PI_2,
            range_min: 0.1,
            range_max: 10.0,
            ranges: vec![2.0, f32::INFINITY, 0.05],
            ..Default::default()
        };
        let pts = scan_points(&m, Pose2::new(1.0, 1.0, std::f64::consts::FRAC_PI_2)).unwrap();
        assert_eq!(pts.len(), 1);
        assert!(
            (pts[0].x - 1.0).abs() < 1e-9 && (pts[0].y - 3.0).abs() < 1e-9,
            "{:?}",
            pts[0]
        );
    }
}
