//! The navigator's cycle: goal check, route, local goal, local plan under the compute deadline,
//! the choice of command and the braking guard; the arrival turn on the spot is in `arrive`, and
//! the safe stop, the shrink-horizon backup, the oscillation recovery and the detection of a
//! robot that makes no progress in `recover`.

use super::command::{Command, Mode, Odometry, StopReason};
use super::params::{LocalPlannerKind, NavParams};
use super::progress::Progress;
use super::report::{Cycle, NavError, NavStats};
use super::route::Route;
use super::select::{choose, Choice, Situation};
use crate::geom::{normalize_angle, Pose2, Vec2};
use crate::global::GlobalPlanner;
use crate::homotopy::HomotopyPlanner;
use crate::map::{Costmap, DistanceField};
use crate::obstacle::PredictedObstacle;
use crate::teb::{run_cycles, LocalPlanner, Request, TebParams, TebPlanner};
use crate::vehicle::{Footprint, Kinematics, Limits, VehicleState};
use std::time::{Duration, Instant};

mod arrive;
mod recover;

/// Share of the cycle's deadline the optimisation may use; the band checks take the rest.
const OPTIMISATION_SHARE: f64 = 0.8;
/// The robot counts as at rest below this speed (m/s).
const AT_REST_MPS: f64 = 1e-3;
/// Control period the braking guard assumes before the second update (s).
const DEFAULT_GUARD_PERIOD_S: f64 = 0.1;
/// Longest control period the braking guard allows for (s).
const MAX_GUARD_PERIOD_S: f64 = 1.0;

/// The navigation controller (module docs: [`crate::nav`]).
pub struct Navigator {
    params: NavParams,
    kinematics: Kinematics,
    footprint: Footprint,
    limits: Limits,
    map: Option<(Costmap, DistanceField, GlobalPlanner)>,
    local: Box<dyn LocalPlanner>,
    goal: Option<Pose2>,
    route: Route,
    /// Shrink-horizon backup: a nearer goal on the last band, and until when it holds (s).
    local_goal: Option<(Pose2, f64)>,
    in_stop: bool,
    /// The escape command held, and until when (s).
    escape_hold: Option<((f64, f64), f64)>,
    /// The previous cycle's escape command, if it escaped.
    last_escape: Option<(f64, f64)>,
    infeasible_since: Option<f64>,
    given_up: Option<StopReason>,
    progress: Progress,
    stats: NavStats,
    last: Option<Cycle>,
    /// Time of the previous update (s): the control period the braking guard allows for.
    last_update_s: Option<f64>,
    /// The speed limit set (m/s).
    speed_limit: Option<f64>,
    /// Via-points along the route this cycle (global_plan_viapoint_sep), reused.
    via: Vec<Vec2>,
    /// The goal's position counts as reached (latch_xy_goal_tolerance).
    xy_latched: bool,
}

impl std::fmt::Debug for Navigator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Navigator")
            .field("goal", &self.goal)
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

impl Navigator {
    /// A navigator for a vehicle of `kinematics` and `footprint` driven by `planner` (teb's
    /// parameters) and `params`, on `map` (walls and the global planner), if any.
    pub fn new(
        planner: TebParams,
        params: NavParams,
        kinematics: Kinematics,
        footprint: Footprint,
        map: Option<Costmap>,
    ) -> Result<Self, NavError> {
        params.validate().map_err(NavError::Params)?;
        let limits = planner.limits(kinematics);
        let local: Box<dyn LocalPlanner> = match params.local_planner {
            LocalPlannerKind::Teb => Box::new(TebPlanner::new(planner)?),
            LocalPlannerKind::Homotopy => Box::new(HomotopyPlanner::new(planner)?),
        };
        let map = match map {
            Some(cm) => {
                let g = GlobalPlanner::new(params.global.clone()).map_err(|e| NavError::Params(e.to_string()))?;
                let field = DistanceField::from_costmap(&cm, true);
                Some((cm, field, g))
            }
            None => None,
        };
        Ok(Self {
            params,
            kinematics,
            footprint,
            limits,
            map,
            local,
            goal: None,
            route: Route::default(),
            local_goal: None,
            in_stop: false,
            escape_hold: None,
            last_escape: None,
            infeasible_since: None,
            given_up: None,
            progress: Progress::default(),
            stats: NavStats::default(),
            last: None,
            last_update_s: None,
            speed_limit: None,
            via: Vec::new(),
            xy_latched: false,
        })
    }

    /// Sets (or replaces) the goal (m, rad); fails when it lies outside the map, in its unknown
    /// space or inside a wall.
    pub fn set_goal(&mut self, goal: Pose2) -> Result<(), NavError> {
        if let Some((costmap, field, _)) = &self.map {
            match costmap.info.world_to_cell(goal.pos()) {
                None => return Err(NavError::GoalOffMap { x: goal.x, y: goal.y }),
                Some((cx, cy)) if costmap.get(cx, cy) == crate::map::cost::NO_INFORMATION => {
                    return Err(NavError::GoalInUnknown { x: goal.x, y: goal.y })
                }
                Some(_) => {}
            }
            if self.footprint.field_clearance(goal, field).0 <= 0.0 {
                return Err(NavError::GoalInWall { x: goal.x, y: goal.y });
            }
        }
        self.goal = Some(goal);
        self.route = Route::default();
        self.local_goal = None;
        self.escape_hold = None;
        self.last_escape = None;
        self.given_up = None;
        self.infeasible_since = None;
        self.xy_latched = false;
        self.progress.clear();
        Ok(())
    }

    /// Cancels the goal: every later cycle commands a stop (`Cancelled`) until a new goal is set.
    pub fn cancel(&mut self) {
        self.given_up = Some(StopReason::Cancelled);
    }

    /// The goal in force.
    pub fn goal(&self) -> Option<Pose2> {
        self.goal
    }

    /// Plans the global route from `from` now (s) — a robot that wants to know before it
    /// drives off; [`Self::update`] plans it otherwise. Without a map there is no route (Ok).
    pub fn plan_route(&mut self, from: Pose2, now_s: f64) -> Result<(), NavError> {
        let goal = self.goal.ok_or(NavError::NoGoal)?;
        if let Some((cm, _, g)) = &mut self.map {
            if !self.route.plan(g, cm, from, goal, now_s) {
                return Err(NavError::NoGlobalPath { x: from.x, y: from.y });
            }
        }
        Ok(())
    }

    /// Replaces the global route by `path` (m, start to goal), e.g. a lane's centre line: it
    /// seeds the local band from now on; with global_rate 0 it holds until the next goal, else
    /// the map's planner replaces it when the next re-plan is due (at `now_s` + 1 / global_rate).
    pub fn set_route(&mut self, path: Vec<Vec2>, now_s: f64) {
        self.route.path = Some(path);
        self.route.planned_s = now_s;
    }

    /// The global route's points (m), when planned.
    pub fn route(&self) -> Option<&[Vec2]> {
        self.route.path.as_deref()
    }

    /// The walls of the map as a signed distance field, if there is a map.
    pub fn field(&self) -> Option<&DistanceField> {
        self.map.as_ref().map(|m| &m.1)
    }

    /// Whether `odom` is within xy_goal_tolerance (or, latched there by latch_xy_goal_tolerance,
    /// within twice it) and yaw_goal_tolerance of the goal.
    pub fn goal_reached(&self, odom: &Odometry) -> bool {
        let p = self.local.params();
        self.goal.is_some_and(|g| {
            let (d, tol) = (odom.pose.pos().dist(g.pos()), p.goal_tolerance.xy_goal_tolerance);
            (d <= tol || (self.xy_latched && d <= 2.0 * tol))
                && normalize_angle(odom.pose.theta - g.theta).abs() <= p.goal_tolerance.yaw_goal_tolerance
        })
    }

    /// Caps the band's speed at `limit` (m/s) from the next cycle on, as Nav2's speed limit
    /// does (a slow zone, an arrival time to keep), or lifts the cap (None): the local planner
    /// then plans with max_vel_x and max_vel_x_backwards at most `limit`, so the band's timing is
    /// the one the robot will drive. A robot faster than the limit is slowed to it at acc_lim_x:
    /// each cycle's cap is at least its speed less acc_lim_x · dt_ref, a band it can follow.
    /// Fails unless `limit` is finite and at least 0.001 m/s.
    pub fn set_speed_limit(&mut self, limit: Option<f64>) -> Result<(), NavError> {
        if let Some(l) = limit {
            if !(l.is_finite() && l >= 1e-3) {
                return Err(NavError::Params(format!(
                    "speed limit: expected a finite speed of at least 0.001 m/s, got {l}"
                )));
            }
        }
        self.speed_limit = limit;
        Ok(())
    }

    /// The planner parameters in force (max_vel_x capped by a speed limit).
    pub fn planner_params(&self) -> &TebParams {
        self.local.params()
    }

    /// Counters so far.
    pub fn stats(&self) -> &NavStats {
        &self.stats
    }

    /// What the last planning cycle planned and chose.
    pub fn last_cycle(&self) -> Option<&Cycle> {
        self.last.as_ref()
    }

    /// One control cycle at `now_s` (s): the command for the robot at `odom` among `obstacles`
    /// (their motion predicted from now).
    pub fn update(&mut self, now_s: f64, odom: &Odometry, obstacles: &[PredictedObstacle]) -> Command {
        let Some(goal) = self.goal else {
            return Command::stop(Mode::SafeStop(StopReason::NoGoal));
        };
        if self.goal_reached(odom) {
            return Command::stop(Mode::Reached);
        }
        if let Some(r) = self.given_up {
            return Command::stop(Mode::SafeStop(r));
        }
        if !self.refresh_route(now_s, odom.pose, goal) {
            return self.give_up(StopReason::NoGlobalPath);
        }
        let plan_goal = self.local_goal(now_s, odom.pose).unwrap_or(goal);
        if let Some(l) = self.speed_limit {
            let r = &self.local.params().robot;
            let reachable = odom.v.abs() - r.acc_lim_x * self.local.params().trajectory.dt_ref;
            self.local.set_speed_limit(Some(l.max(reachable)));
        } else {
            self.local.set_speed_limit(None);
        }
        let out = self.plan_local(now_s, odom, plan_goal, obstacles);
        let state = self.state_of(odom);
        if self.escape_hold.is_some_and(|(_, until)| now_s >= until) {
            self.escape_hold = None;
        }
        let choice = {
            let s = Situation {
                params: self.local.params(),
                state,
                kinematics: self.kinematics,
                footprint: &self.footprint,
                limits: &self.limits,
                obstacles,
                field: self.field(),
                held: self.escape_hold.map(|h| h.0),
                last_escape: self.last_escape,
                goal: plan_goal.pos(),
            };
            choose(&out.plan, &s)
        };
        self.escape_hold = match choice {
            // The hold runs from the escape that started it: going on past it takes a threat
            // again (and the gain over standing still a new escape needs).
            Choice::Escape(command) if self.params.escape_hold_s > 0.0 => Some((
                command,
                self.escape_hold.map_or(now_s + self.params.escape_hold_s, |h| h.1),
            )),
            Choice::Follow { feasible: true, .. } => None,
            _ => self.escape_hold,
        };
        self.last_escape = match choice {
            Choice::Escape(command) => Some(command),
            _ => None,
        };
        let turn = match choice {
            Choice::Follow { .. } if self.arriving(odom, goal) => self.turn_to(now_s, odom, goal, obstacles),
            Choice::Evade(_) | Choice::Escape(_) => {
                self.xy_latched = false;
                None
            }
            _ => None,
        };
        let cmd = match turn {
            Some(cmd) => {
                self.in_stop = false;
                self.infeasible_since = None;
                cmd
            }
            None => self.command_of(now_s, odom, &out.plan, choice, (goal, obstacles)),
        };
        let followed = match choice {
            Choice::Follow { k, .. } | Choice::Evade(k) if turn.is_none() => Some(k),
            _ => None,
        };
        self.watch_stall(now_s, odom, &cmd, obstacles);
        self.last = Some(Cycle { followed, ..out });
        if cmd.is_final() {
            return cmd;
        }
        let cmd = self.guarded(now_s, odom, cmd, obstacles);
        self.watch_progress(now_s, odom, goal, obstacles).unwrap_or(cmd)
    }

    /// The control period: the time since the previous update, at most MAX_GUARD_PERIOD_S (s).
    fn period(&self, now_s: f64) -> f64 {
        match self.last_update_s {
            Some(t) if now_s > t => (now_s - t).min(MAX_GUARD_PERIOD_S),
            _ => DEFAULT_GUARD_PERIOD_S,
        }
    }

    /// `cmd` through the braking guard (slowed, speed and turn rate together, until the robot
    /// can stop short of every perceived obstacle where it is now).
    fn guarded(&mut self, now_s: f64, odom: &Odometry, cmd: Command, obstacles: &[PredictedObstacle]) -> Command {
        let period = self.period(now_s);
        self.last_update_s = Some(now_s);
        if !self.params.braking_guard {
            return cmd;
        }
        let guard = super::guard::Guard {
            footprint: &self.footprint,
            obstacles,
            margin_m: self.params.braking_guard_margin_m,
            decel: self.limits.acc_lim_x,
            period_s: period,
        };
        let ((v, omega), scale) = guard.limit(odom.pose, odom.v, (cmd.v, cmd.omega));
        if scale >= 1.0 {
            return cmd;
        }
        self.stats.braking_guard_cycles += 1;
        Command { v, omega, ..cmd }
    }

    fn state_of(&self, odom: &Odometry) -> VehicleState {
        let steer = match self.kinematics {
            Kinematics::CarLike { wheelbase, .. } if odom.v.abs() > 1e-6 => (wheelbase * odom.omega / odom.v).atan(),
            _ => 0.0,
        };
        VehicleState {
            pose: odom.pose,
            v: odom.v,
            omega: odom.omega,
            steer,
        }
    }

    /// Plans or re-plans the route when due; false when there is a map but no path.
    fn refresh_route(&mut self, now_s: f64, at: Pose2, goal: Pose2) -> bool {
        let Some((cm, _, g)) = &mut self.map else {
            return true;
        };
        let rate = self.params.global_rate;
        let due = self.route.path.is_none() || (rate > 0.0 && now_s - self.route.planned_s >= 1.0 / rate);
        if due {
            // A failed re-plan keeps the previous path.
            self.route.plan(g, cm, at, goal, now_s);
        }
        self.route.path.is_some()
    }

    /// The local planner's cycle under the deadline, seeded with the rest of the route.
    fn plan_local(&mut self, now_s: f64, odom: &Odometry, goal: Pose2, obstacles: &[PredictedObstacle]) -> Cycle {
        let rest = if self.local_goal.is_some() {
            None
        } else {
            self.route.ahead(odom.pose.pos())
        };
        let t0 = Instant::now();
        // A deadline too far to represent (deadline_ms 1e300) is no deadline.
        let deadline = Duration::try_from_secs_f64(OPTIMISATION_SHARE * self.params.deadline_ms * 1e-3)
            .ok()
            .and_then(|budget| t0.checked_add(budget));
        let field = self.map.as_ref().map(|m| &m.1);
        let t = &self.local.params().trajectory;
        // No closer than the band's poses at the robot's speed (about dt_ref apart in time): each
        // via-point then has a pose of its own, instead of several pulling one pose along the
        // route against the time-optimal spacing (a car at 20 m/s slowed to miss its goal window).
        let sep = match t.global_plan_viapoint_sep {
            s if s > 0.0 => s.max(odom.v.abs() * t.dt_ref),
            off => off,
        };
        super::route::via_points_along(rest.unwrap_or(&[]), sep, t.max_samples, &mut self.via);
        let req = Request::new(odom.pose, goal)
            .with_start_vel(odom.v, odom.omega)
            .with_obstacles(obstacles)
            .with_vehicle(self.kinematics, self.footprint.clone())
            .with_initial_path(rest)
            .with_field(field)
            .with_via_points(&self.via)
            .with_deadline(deadline);
        let timed = run_cycles(self.local.as_mut(), &req, now_s, 1);
        let compute_ms = timed.ms[0];
        self.stats.cycles += 1;
        if compute_ms > self.params.deadline_ms {
            self.stats.deadline_misses += 1;
        }
        if timed.last.deadline_hit() {
            self.stats.deadline_stops += 1;
        }
        Cycle {
            plan: timed.last,
            followed: None,
            compute_ms,
        }
    }
}
