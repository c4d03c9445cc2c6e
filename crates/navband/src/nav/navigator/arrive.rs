//! Arriving: whether the robot is at its goal's position and may turn on the spot there, and
//! the turn to the goal's heading.

use super::Navigator;
use crate::geom::Pose2;
use crate::nav::command::{Command, Mode, Odometry};
use crate::obstacle::PredictedObstacle;
use crate::vehicle::Kinematics;

impl Navigator {
    /// Whether the robot is arriving: within xy_goal_tolerance of the goal (or latched there)
    /// and able to turn on the spot, with rotate_to_goal on. Latches the position when asked.
    pub(super) fn arriving(&mut self, odom: &Odometry, goal: Pose2) -> bool {
        let tol = self.local.params().goal_tolerance.xy_goal_tolerance;
        let d = odom.pose.pos().dist(goal.pos());
        if d > 2.0 * tol {
            self.xy_latched = false;
        } else if d <= tol && self.params.latch_xy_goal_tolerance {
            self.xy_latched = true;
        }
        self.params.rotate_to_goal && self.kinematics == Kinematics::DiffDrive && (d <= tol || self.xy_latched)
    }

    /// The turn on the spot to the goal's heading, unless it would sweep the footprint into
    /// something (module `align`).
    pub(super) fn turn_to(
        &self,
        now_s: f64,
        odom: &Odometry,
        goal: Pose2,
        obstacles: &[PredictedObstacle],
    ) -> Option<Command> {
        let r = &self.local.params().robot;
        let turn = crate::nav::align::Turn {
            footprint: &self.footprint,
            obstacles,
            field: self.field(),
            min_clearance_m: self.local.params().obstacles.min_obstacle_dist,
            limits: (r.acc_lim_x, r.max_vel_theta, r.acc_lim_theta),
        };
        let (v, omega) = turn.command(odom.pose, (odom.v, odom.omega), goal.theta, self.period(now_s))?;
        Some(Command {
            v,
            omega,
            steering: None,
            mode: Mode::Align,
        })
    }
}
