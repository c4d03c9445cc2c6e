//! What the Navigator does when it cannot simply follow a band: the safe stop and its
//! shrink-horizon backup (the nearer goal and how long it holds), giving up after
//! blocked_after_s, the stall reset, the oscillation recovery and the no-progress stop with what
//! blocks the robot.

use super::{Navigator, AT_REST_MPS};
use crate::geom::{Pose2, Vec2};
use crate::nav::command::{xy, Blockage, Command, Mode, Odometry, StopReason};
use crate::nav::route::narrow_passage;
use crate::nav::select::Choice;
use crate::obstacle::PredictedObstacle;
use crate::teb::LocalPlan;

impl Navigator {
    /// The command of `choice`; a stop also starts the shrink-horizon backup and, after
    /// blocked_after_s at rest, gives up.
    pub(super) fn command_of(
        &mut self,
        now_s: f64,
        odom: &Odometry,
        out: &LocalPlan,
        choice: Choice,
        (goal, obstacles): (Pose2, &[PredictedObstacle]),
    ) -> Command {
        let follow = |k: usize, mode: Mode| {
            let (v, omega, steering) = out.candidates[k].plan.command(self.kinematics);
            Command {
                v,
                omega,
                steering,
                mode,
            }
        };
        match choice {
            Choice::Follow { k, feasible } => {
                self.in_stop = false;
                self.infeasible_since = None;
                return follow(
                    k,
                    Mode::Follow {
                        class: out.candidates[k].id,
                        feasible,
                    },
                );
            }
            Choice::Evade(k) => {
                self.in_stop = false;
                self.infeasible_since = None;
                return follow(
                    k,
                    Mode::Evade {
                        class: out.candidates[k].id,
                    },
                );
            }
            Choice::Escape(_) | Choice::Stop => {}
        }
        if !self.in_stop {
            self.stats.safe_stops += 1;
            self.in_stop = true;
        }
        let best = out.best();
        let p = self.local.params();
        // Shrink the horizon: plan for a while to the pose halfway along the band, where that is
        // progress (ETH pair 418 planned 8 s to a pose 1 m beyond its goal while 0.7 m from the
        // goal; pair 274 to poses behind it, and ended 10.6 m from its goal).
        if p.recovery.shrink_horizon_backup && self.local_goal.is_none() {
            if let Some(mid) = crate::nav::progress::shrink_goal(&best.band.poses, odom.pose, goal) {
                self.local_goal = Some((mid, now_s + p.recovery.shrink_horizon_min_duration));
                self.stats.shrink_horizon_backups += 1;
            }
        }
        let infeasibility = best.status.infeasibility();
        let since = *self.infeasible_since.get_or_insert(now_s);
        if now_s - since >= self.params.blocked_after_s && odom.v.abs() < AT_REST_MPS {
            let here = odom.pose.pos();
            let reason = self.blockage(here, goal, obstacles, infeasibility);
            return self.give_up(StopReason::NoProgress {
                at: xy(here),
                for_s: now_s - since,
                reason,
            });
        }
        match choice {
            Choice::Escape((v, omega)) => Command {
                v,
                omega,
                steering: None,
                mode: Mode::Escape,
            },
            _ => Command::stop(Mode::SafeStop(StopReason::NoFeasibleBand { infeasibility })),
        }
    }

    pub(super) fn give_up(&mut self, r: StopReason) -> Command {
        self.given_up = Some(r);
        Command::stop(Mode::SafeStop(r))
    }

    /// The stall reset: following feasible bands, with no moving obstacle near to wait for, the
    /// robot moved less than 5% of what max_vel_x covers in stall_reset_s and turned less than 5%
    /// of what max_vel_theta turns, over stall_reset_s (at rest, or dithering by a centimetre):
    /// a warm start stuck in a wait at its first interval. The local planner starts afresh.
    pub(super) fn watch_stall(&mut self, now_s: f64, odom: &Odometry, cmd: &Command, obstacles: &[PredictedObstacle]) {
        let window = self.params.stall_reset_s;
        let r = &self.local.params().robot;
        let still = (0.05 * r.max_vel_x * window, 0.05 * r.max_vel_theta * window);
        let following = matches!(cmd.mode, Mode::Follow { feasible: true, .. });
        let waiting = self.waiting(odom.pose.pos(), obstacles);
        if self
            .progress
            .stalled(&self.params, now_s, odom.pose, still, following, waiting)
        {
            self.local.reset();
            self.stats.stall_resets += 1;
        }
    }

    /// Whether a moving obstacle within no_progress_dynamic_range_m of `here` is near enough
    /// that the robot may be waiting for it.
    pub(super) fn waiting(&self, here: Vec2, obstacles: &[PredictedObstacle]) -> bool {
        obstacles
            .iter()
            .any(|o| o.is_dynamic() && o.position.dist(here) <= self.params.no_progress_dynamic_range_m)
    }

    /// The oscillation recovery, and the no-progress stop with what blocks the robot.
    pub(super) fn watch_progress(
        &mut self,
        now_s: f64,
        odom: &Odometry,
        goal: Pose2,
        obstacles: &[PredictedObstacle],
    ) -> Option<Command> {
        let p = &self.params;
        let here = odom.pose.pos();
        if self.progress.oscillating(p, now_s, here.dist(goal.pos()), self.in_stop) {
            self.stats.oscillation_recoveries += 1;
            self.local.reset();
        }
        let waiting = self.waiting(here, obstacles);
        if !self.progress.stuck(&self.params, now_s, odom.pose, waiting) {
            return None;
        }
        let infeasibility = self.last.as_ref().and_then(|c| c.plan.best().status.infeasibility());
        let reason = self.blockage(here, goal, obstacles, infeasibility);
        let for_s = self.params.no_progress_window_s;
        Some(self.give_up(StopReason::NoProgress {
            at: xy(here),
            for_s,
            reason,
        }))
    }

    /// What blocks the robot at `here`: a passage narrower than the band needs on the route (or
    /// the straight line to the goal) ahead, else the selected band's infeasibility.
    pub(super) fn blockage(
        &self,
        here: Vec2,
        goal: Pose2,
        obstacles: &[PredictedObstacle],
        infeasibility: Option<crate::teb::Infeasibility>,
    ) -> Blockage {
        let tp = self.local.params();
        let needed = 2.0 * (tp.obstacles.min_obstacle_dist + self.footprint.bounding_radius());
        let line = [here, goal.pos()];
        let rest = self.route.rest(here);
        let path = rest.as_deref().unwrap_or(&line);
        narrow_passage(
            path,
            self.field(),
            obstacles,
            needed,
            self.params.no_progress_lookahead_m,
        )
        .or(infeasibility.map(Blockage::Infeasible))
        .unwrap_or(Blockage::Unknown)
    }

    /// The shrink-horizon goal while it holds (it lapses at its time or when the robot is near it).
    pub(super) fn local_goal(&mut self, now_s: f64, at: Pose2) -> Option<Pose2> {
        let tol = self.local.params().goal_tolerance.xy_goal_tolerance;
        if let Some((g, until)) = self.local_goal {
            if now_s >= until || at.pos().dist(g.pos()) <= 2.0 * tol {
                self.local_goal = None;
            }
        }
        self.local_goal.map(|g| g.0)
    }
}
