//! Arriving: a robot that turns on the spot, within xy_goal_tolerance of its goal but not at its
//! heading, stops and turns to the heading (base_local_planner's stop-and-rotate, Nav2's rotate
//! to goal) rather than asking the band for a turn in place, which a non-holonomic band plans
//! as a crawl or a loop.

use crate::geom::{normalize_angle, Pose2};
use crate::map::DistanceField;
use crate::obstacle::PredictedObstacle;
use crate::vehicle::Footprint;

/// Largest heading step between the poses the turn's sweep is checked at (rad).
const SWEEP_STEP_RAD: f64 = 0.1;

/// The robot's turn to the goal's heading.
pub(crate) struct Turn<'a> {
    /// Its outline.
    pub footprint: &'a Footprint,
    /// Obstacles where they are now.
    pub obstacles: &'a [PredictedObstacle],
    /// The walls, if there is a map.
    pub field: Option<&'a DistanceField>,
    /// Clearance the turn must keep, unless the robot is closer already (m): min_obstacle_dist.
    pub min_clearance_m: f64,
    /// acc_lim_x (m/s²), max_vel_theta (rad/s), acc_lim_theta (rad/s²).
    pub limits: (f64, f64, f64),
}

impl Turn<'_> {
    /// The command (v (m/s), ω (rad/s)) over the next `period_s` (s) for the robot at `pose`
    /// moving at (`v`, `omega`) that turns it to `heading` (rad): the speed braked to 0 at
    /// acc_lim_x, the turn rate ramped at acc_lim_theta toward the fastest rate from which it can
    /// still stop at the heading (and that covers no more than the rest of the turn in one
    /// period), at most max_vel_theta. None when the turn would sweep the footprint closer to a
    /// wall or an obstacle than min_obstacle_dist (or than it is, if closer already).
    pub(crate) fn command(
        &self,
        pose: Pose2,
        (v, omega): (f64, f64),
        heading: f64,
        period_s: f64,
    ) -> Option<(f64, f64)> {
        let (acc_x, max_w, acc_w) = self.limits;
        let e = normalize_angle(heading - pose.theta);
        if !self.sweep_is_clear(pose, e) {
            return None;
        }
        let reach = (2.0 * acc_w * e.abs()).sqrt().min(max_w).min(e.abs() / period_s);
        let target = reach.copysign(e);
        let dw = acc_w * period_s;
        let dv = acc_x * period_s;
        Some((v - v.clamp(-dv, dv), omega + (target - omega).clamp(-dw, dw)))
    }

    /// Whether the footprint, turned from `pose` by `e` (rad), keeps its clearance.
    fn sweep_is_clear(&self, pose: Pose2, e: f64) -> bool {
        if matches!(self.footprint, Footprint::Point | Footprint::Circular { .. }) {
            return true; // the same outline at every heading
        }
        let clearance = |theta: f64| {
            let at = Pose2::new(pose.x, pose.y, theta);
            let walls = self
                .field
                .map_or(f64::INFINITY, |f| self.footprint.field_clearance(at, f).0);
            self.obstacles
                .iter()
                .map(|o| self.footprint.clearance(at, &o.shape, o.position).0)
                .fold(walls, f64::min)
        };
        let needed = clearance(pose.theta).min(self.min_clearance_m);
        let steps = (e.abs() / SWEEP_STEP_RAD).ceil().max(1.0) as usize;
        (1..=steps).all(|i| clearance(pose.theta + e * i as f64 / steps as f64) >= needed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Vec2;
    use crate::obstacle::Shape;

    fn turn<'a>(footprint: &'a Footprint, obstacles: &'a [PredictedObstacle]) -> Turn<'a> {
        Turn {
            footprint,
            obstacles,
            field: None,
            min_clearance_m: 0.2,
            limits: (1.0, 1.0, 2.0),
        }
    }

    #[test]
    fn the_turn_brakes_ramps_and_stops_at_the_heading_without_overshoot() {
        let fp = Footprint::Circular { radius: 0.3 };
        let t = turn(&fp, &[]);
        let mut pose = Pose2::new(0.0, 0.0, 0.0);
        let (mut v, mut w) = (0.3, 0.0);
        let goal = 1.5;
        let dt = 0.1;
        let mut worst_over = 0.0_f64;
        for _ in 0..60 {
            let (nv, nw) = t.command(pose, (v, w), goal, dt).unwrap();
            assert!(
                (nv - v).abs() <= 0.1 + 1e-12 && (nw - w).abs() <= 0.2 + 1e-12,
                "within the limits"
            );
            assert!(nw.abs() <= 1.0 + 1e-12);
            (v, w) = (nv, nw);
            pose.theta += w * dt;
            worst_over = worst_over.max(pose.theta - goal);
        }
        assert_eq!(v, 0.0, "braked to rest");
        assert!((pose.theta - goal).abs() < 0.02, "at the heading: {}", pose.theta);
        assert!(worst_over < 0.05, "overshoot {worst_over}");
        // The short way round: from 3.0 to -3.0 rad turns left through pi.
        let (_, w) = t.command(Pose2::new(0.0, 0.0, 3.0), (0.0, 0.0), -3.0, dt).unwrap();
        assert!(w > 0.0);
    }

    #[test]
    fn a_long_footprint_does_not_turn_into_an_obstacle_beside_it() {
        let fp = Footprint::Polygon {
            vertices: vec![[0.6, 0.2], [-0.6, 0.2], [-0.6, -0.2], [0.6, -0.2]],
        };
        // A post 0.45 m to the left of the centre: 0.25 m from the side, 0.15 m from the swept corner.
        let post = PredictedObstacle::fixed(Shape::Circle { radius: 0.05 }, Vec2::new(0.0, 0.5));
        let obstacles = [post];
        let t = turn(&fp, &obstacles);
        assert!(t.command(Pose2::new(0.0, 0.0, 0.0), (0.0, 0.0), 1.2, 0.1).is_none());
        // Far from it, the same turn is allowed.
        assert!(t.command(Pose2::new(0.0, -2.0, 0.0), (0.0, 0.0), 1.2, 0.1).is_some());
    }
}
