//! A CommonRoad planning problem driven closed-loop: every scenario step (dt) the other road
//! users where they are recorded now -> their predicted motion (the recorded future, or constant
//! velocity or acceleration from the present state) -> the [`Navigator`] on the road raster, with
//! the car-like kinematics and the vehicle's rectangle -> its command as KS inputs (steering rate,
//! acceleration within the bounds and the friction circle, and while a band is followed within
//! its acceleration limit and rising at most that limit per band interval) -> the KS model. Each
//! step is checked (our own check; the official checker judges the written solution): the
//! rectangle against every other road user's occupancy (an uncertain state enclosed as the
//! checker encloses it), and inside the road raster.
//!
//! The route is the lane route over the lanelet graph; where every lane route passes a static
//! obstacle, it moves aside onto the neighbouring lane past it
//! ([`pass_static_obstacles`]), with the band sampled finer along the move.
//!
//! The goal's time window: the TEB is time-optimal and would arrive early, so the speed is
//! capped at the speed that arrives at the window's middle along the remaining route (the arrival
//! governor). A goal without a position (survive until a time step) is driven along the lane to
//! the end of its window.

use crate::geom::{Pose2, Vec2};
use crate::map::{Costmap, CostmapParams};
use crate::nav::{LocalPlannerKind, Mode, NavParams, Navigator, Odometry};
use crate::scenario::commonroad::road::{block_static_obstacles, centre_line, lane_ahead, lane_route, road_costmap};
use crate::scenario::commonroad::solution::KsSolutionState;
use crate::scenario::commonroad::vehicle::{CrVehicle, KsState};
use crate::scenario::commonroad::{CrScenario, EgoState, GoalPosition, PlanningProblem};
use crate::teb::TebParams;
use crate::vehicle::{Footprint, Kinematics};
use serde::Serialize;
use std::time::Instant;

mod check;
mod control;
pub mod passing;
mod perceive;

use check::collided;
use control::ks_inputs;
use passing::{pass_static_obstacles, Passing};
use perceive::perceive;

/// How the other road users' motion is predicted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum CrPrediction {
    /// Their recorded future (what the benchmark's recorded traffic will do).
    #[default]
    Recorded,
    /// Constant velocity from their present position, heading and speed only.
    ConstantVelocity,
    /// Constant acceleration (the paper's model) from their present state and the previous
    /// step's velocity, until they stand.
    ConstantAcceleration,
}

impl CrPrediction {
    /// Every prediction with its name (`recorded`, `cv`, `ca`).
    pub const ALL: [(&'static str, CrPrediction); 3] = [
        ("recorded", CrPrediction::Recorded),
        ("cv", CrPrediction::ConstantVelocity),
        ("ca", CrPrediction::ConstantAcceleration),
    ];

    /// The prediction named `s` (`recorded`, `cv`, `ca`).
    pub fn named(s: &str) -> Result<Self, String> {
        crate::fsio::parse_named(&Self::ALL, s)
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        Self::ALL.iter().find(|(_, p)| *p == self).map_or("", |(n, _)| n)
    }
}

/// Settings of a CommonRoad run.
#[derive(Debug, Clone)]
pub struct CrOptions {
    /// The vehicle.
    pub vehicle: CrVehicle,
    /// How the others are predicted.
    pub prediction: CrPrediction,
    /// Road raster cell (m).
    pub resolution: f64,
    /// The navigator's compute deadline per cycle (ms).
    pub deadline_ms: f64,
    /// The local planner: the single band or the homotopy classes.
    pub planner: LocalPlannerKind,
    /// teb's global_plan_viapoint_sep along the lane route (m; <= 0: no via-points, the
    /// default). docs/commonroad.md has what 1 m does.
    pub viapoint_sep: f64,
}

impl CrOptions {
    /// `vehicle` under `prediction` on a 0.2 m road raster, with a deadline that cannot bind (the
    /// same run on any machine) and the homotopy planner.
    pub fn new(vehicle: CrVehicle, prediction: CrPrediction) -> Self {
        Self {
            vehicle,
            prediction,
            resolution: 0.2,
            deadline_ms: 1e5,
            planner: LocalPlannerKind::Homotopy,
            viapoint_sep: -0.1,
        }
    }
}

/// How a planning problem ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum CrStatus {
    /// A state met the goal.
    Reached {
        /// The time step.
        step: i64,
    },
    /// The rectangle touched another road user (our check).
    Collision {
        /// The time step.
        step: i64,
        /// The other's id.
        obstacle: i64,
    },
    /// The rectangle left the road raster (our check).
    OffRoad {
        /// The time step.
        step: i64,
    },
    /// The goal's time window passed.
    GoalMissed {
        /// The last step driven.
        step: i64,
    },
    /// No lane holds the start or the goal, or none leads from one to the other.
    NoRoute,
    /// No road around the start, or the navigator refused the goal (off the road raster or in
    /// a wall).
    InfeasibleStart,
}

impl CrStatus {
    /// The outcome's name, as its JSON `kind`.
    pub fn kind(&self) -> &'static str {
        match self {
            CrStatus::Reached { .. } => "reached",
            CrStatus::Collision { .. } => "collision",
            CrStatus::OffRoad { .. } => "off_road",
            CrStatus::GoalMissed { .. } => "goal_missed",
            CrStatus::NoRoute => "no_route",
            CrStatus::InfeasibleStart => "infeasible_start",
        }
    }
}

impl std::fmt::Display for CrStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CrStatus::Reached { step } => write!(f, "reached the goal at step {step}"),
            CrStatus::Collision { step, obstacle } => write!(f, "collision with obstacle {obstacle} at step {step}"),
            CrStatus::OffRoad { step } => write!(f, "off the road at step {step}"),
            CrStatus::GoalMissed { step } => write!(f, "missed the goal's time window (last step {step})"),
            CrStatus::NoRoute => write!(f, "no lane leads from the start to the goal"),
            CrStatus::InfeasibleStart => write!(f, "no road around the start, or the goal is off the road"),
        }
    }
}

/// The drive of one planning problem.
#[derive(Debug, Clone, Serialize)]
pub struct ProblemRun {
    /// The planning problem's id.
    pub problem_id: i64,
    /// How it ended.
    pub status: CrStatus,
    /// Smallest distance between the ego's rectangle and another road user's (m); None when
    /// there was none.
    pub min_clearance_m: Option<f64>,
    /// Compute time of each cycle (ms).
    pub plan_ms: Vec<f64>,
    /// The trajectory, from the initial state.
    #[serde(skip)]
    pub states: Vec<KsSolutionState>,
    /// What the Navigator planned each step (the replay page's frames), one per state but the last.
    #[serde(skip)]
    pub cycles: Vec<CrCycle>,
}

/// One planning cycle of a drive, for the replay page.
#[derive(Debug, Clone, PartialEq)]
pub struct CrCycle {
    /// The followed band's path, as centre-of-gravity positions (m); empty without one.
    pub band: Vec<[f64; 2]>,
    /// The Navigator's mode in words.
    pub mode: String,
    /// Whether it commanded a safe stop.
    pub stop: bool,
}

impl CrCycle {
    /// The cycle `nav` has just planned, ending in `cmd`, for vehicle `v`.
    fn of(nav: &Navigator, cmd: &crate::nav::Command, v: &CrVehicle) -> Self {
        // The band's poses are the rear axle's; the centre of gravity is b ahead.
        let band = nav
            .last_cycle()
            .and_then(|c| c.followed.map(|i| &c.plan.candidates[i].plan.band))
            .map(|b| {
                b.poses
                    .iter()
                    .map(|q| [q.x + v.b * q.theta.cos(), q.y + v.b * q.theta.sin()])
                    .collect()
            })
            .unwrap_or_default();
        Self {
            band,
            mode: cmd.mode.to_string(),
            stop: matches!(cmd.mode, Mode::SafeStop(_)),
        }
    }
}

/// Rear-axle frame rectangle of the vehicle (the navigator's footprint).
fn footprint(v: &CrVehicle) -> Footprint {
    let (f, r, h) = (v.b + 0.5 * v.length, v.b - 0.5 * v.length, 0.5 * v.width);
    Footprint::Polygon {
        vertices: vec![[f, h], [r, h], [r, -h], [f, -h]],
    }
}

/// What the navigator is told to drive: the route, its goal, and what the goal asks.
struct Drive {
    /// Lane centre lines from the start's rear axle (m).
    route: Vec<Vec2>,
    /// Every lane route passes a static obstacle: the road surface is planned around it instead.
    blocked: bool,
    /// The goal pose of the rear axle (m, rad).
    goal: Pose2,
    /// The goal's last time step.
    last_step: Option<i64>,
    /// Whether the goal has a position.
    positional: bool,
    /// The band's dt_ref (s) where the route moves aside past a static obstacle.
    dt_ref: Option<f64>,
}

/// The drive of `pp`: the lane route to its goal (or along the lane for a goal without a
/// position); None when no lane leads there.
fn drive_of(sc: &CrScenario, pp: &PlanningProblem, v: &CrVehicle) -> Option<Drive> {
    let g = pp.goals.first()?;
    let init = pp.initial;
    let last_step = pp.goals.iter().filter_map(|g| g.time_step.map(|t| t.end)).max();
    let rear = init.position - Vec2::new(init.orientation.cos(), init.orientation.sin()) * v.b;
    let change_m = (1.5 * init.velocity).max(20.0);
    let blocks: Vec<Vec2> = sc
        .obstacles
        .iter()
        .filter(|o| o.role == crate::scenario::commonroad::Role::Static && o.kind != "roadBoundary")
        .filter_map(|o| o.states.first().map(|s| s.position))
        .collect();
    let (route, blocked) = match &g.position {
        Some(GoalPosition::Shapes(s)) => {
            let c = s.iter().fold(Vec2::default(), |a, x| a + x.center()) * (1.0 / s.len().max(1) as f64);
            lane_route(sc, rear, init.orientation, c, change_m, &blocks)?
        }
        Some(GoalPosition::Lanelets(ids)) => {
            let line = centre_line(sc.lanelet(*ids.first()?)?);
            lane_route(sc, rear, init.orientation, line[line.len() / 2], change_m, &blocks)?
        }
        None => {
            // Survive until the window ends: the lane beyond what the car can reach by then.
            let steps = (last_step.unwrap_or(0) - init.time_step).max(1) as f64;
            let ahead = init.velocity.max(5.0) * steps * sc.dt + 40.0;
            (lane_ahead(sc, rear, init.orientation, ahead)?, false)
        }
    };
    // A lane blocked by a parked car or a road works is passed on the neighbouring lane (the
    // oncoming one where there is no other), moving over within 1.5 s of the start speed: an
    // obstacle within half the car's width, the band's clearance and 0.2 m of the route blocks
    // it; the move aside ends with the car's front 1 m short of the block and the way back
    // begins with its back 1 m past it; a block less than half a second ahead is not passed.
    let pass = Passing {
        half_width: 0.5 * v.width + CLEARANCE_M + 0.2,
        front_m: v.b + 0.5 * v.length + 1.0,
        back_m: 0.5 * v.length - v.b + 1.0,
        ramp_m: (1.5 * init.velocity).max(15.0),
        min_ramp_m: 0.5 * init.velocity,
    };
    let (mut route, blocked, dt_ref) = match blocked.then(|| pass_static_obstacles(sc, &route, &pass)).flatten() {
        // The band gets at least PASS_INTERVALS intervals along the move aside.
        Some((passing, ramp_m)) => {
            let dt = ramp_m / init.velocity.max(1.0) / PASS_INTERVALS;
            (
                passing,
                false,
                Some(dt.clamp(0.1, car_params(v, 1.0).trajectory.dt_ref)),
            )
        }
        None => (route, blocked, None),
    };
    let n = route.len();
    let (a, b) = (route[n - 2], route[n - 1]);
    let heading = g.orientation.map_or((b - a).angle(), |o| o.mid());
    // The band ends where the centre of gravity meets the goal: b short of the route's end.
    let end = b - Vec2::new(heading.cos(), heading.sin()) * v.b;
    route[n - 1] = end;
    Some(Drive {
        route,
        blocked,
        goal: Pose2::new(end.x, end.y, heading),
        last_step,
        positional: g.position.is_some(),
        dt_ref,
    })
}

/// The clearance (m) the car's band keeps from other road users and the road's edge.
const CLEARANCE_M: f64 = 0.3;

/// The fewest band intervals along a move aside past a static obstacle: with the 0.5 s
/// intervals of a free road, a car at 20 m/s would have two poses on it and cut the corner.
const PASS_INTERVALS: f64 = 6.0;

/// The teb parameters for a car of `v` on a road: speed and acceleration within the vehicle's
/// limits, a band sampled every 0.5 s, 0.3 m clearance from other road users and the road edge.
pub fn car_params(v: &CrVehicle, max_speed: f64) -> TebParams {
    let mut p = TebParams::default();
    p.robot.max_vel_x = max_speed.clamp(1.0, v.v_max);
    p.robot.max_vel_x_backwards = 0.5;
    p.robot.max_vel_theta = 1.0;
    p.robot.acc_lim_x = 4.0;
    p.robot.acc_lim_theta = 2.0;
    p.robot.wheelbase = v.wheelbase();
    p.robot.min_turning_radius = v.wheelbase() / v.steer_max.tan();
    p.trajectory.dt_ref = 0.5;
    p.trajectory.max_samples = 200;
    p.obstacles.min_obstacle_dist = CLEARANCE_M;
    p.obstacles.inflation_dist = 0.6;
    p.obstacles.dynamic_obstacle_inflation_dist = 0.6;
    p.goal_tolerance.xy_goal_tolerance = 0.3;
    p.goal_tolerance.yaw_goal_tolerance = 0.2;
    p.goal_tolerance.free_goal_vel = true;
    p
}

/// The navigator for `pp` on the road raster around its start (wide enough for the route), and
/// the raster; None when there is no road there.
fn navigator_for(sc: &CrScenario, pp: &PlanningProblem, o: &CrOptions, d: &Drive) -> Option<(Navigator, Costmap)> {
    let (v, init) = (o.vehicle, pp.initial);
    let start_c = init.position;
    let reach = d.route.iter().map(|p| p.dist(start_c)).fold(0.0, f64::max) + 40.0;
    let mut cm = road_costmap(sc, start_c, reach.min(1500.0), o.resolution).ok()?;
    if d.blocked {
        // The map's planner finds the way around (through the oncoming lane if need be): the
        // static obstacles are walls for it, and the inflation keeps it off the road's edges.
        block_static_obstacles(&mut cm, sc);
        cm.inflate(&CostmapParams {
            robot_radius: 0.5 * v.width,
            inflation_radius: 3.0,
            cost_scaling_factor: 1.0,
            ..CostmapParams::default()
        });
    }
    let kin = Kinematics::CarLike {
        min_turning_radius: v.wheelbase() / v.steer_max.tan(),
        wheelbase: v.wheelbase(),
    };
    let top = init.velocity.max(v.v_max.min(40.0));
    let params = NavParams {
        deadline_ms: o.deadline_ms,
        global_rate: 0.0,
        no_progress_window_s: 0.0,
        local_planner: o.planner,
        braking_guard: false,
        ..NavParams::default()
    };
    let mut tp = car_params(&v, top);
    tp.trajectory.global_plan_viapoint_sep = o.viapoint_sep;
    // A car's turn rate ω = v tan(δ) / l can change as fast as its steering allows: at the start
    // speed, v δ̇_max / l (rad/s²), above the 2 rad/s² of a slow car (passing a block at 20 m/s
    // needs 2.1).
    tp.robot.acc_lim_theta = tp
        .robot
        .acc_lim_theta
        .max(init.velocity * v.steer_rate_max / v.wheelbase());
    if let Some(dt) = d.dt_ref {
        tp.trajectory.dt_ref = dt;
        tp.trajectory.dt_hysteresis = 0.2 * dt;
    }
    let nav = Navigator::new(tp, params, kin, footprint(&v), Some(cm.clone())).ok()?;
    Some((nav, cm))
}

/// Drives planning problem `pp` of `sc` (module docs).
pub fn drive(sc: &CrScenario, pp: &PlanningProblem, o: &CrOptions) -> ProblemRun {
    let v = o.vehicle;
    let init = pp.initial;
    let mut run = ProblemRun {
        problem_id: pp.id,
        status: CrStatus::InfeasibleStart,
        min_clearance_m: None,
        plan_ms: vec![],
        states: vec![],
        cycles: vec![],
    };
    let Some(d) = drive_of(sc, pp, &v) else {
        run.status = CrStatus::NoRoute;
        return run;
    };
    let Some((mut nav, cm)) = navigator_for(sc, pp, o, &d) else {
        return run;
    };
    if nav.set_goal(d.goal).is_err() {
        return run;
    }
    let Drive {
        route,
        blocked,
        goal,
        last_step,
        positional,
        ..
    } = d;
    if !blocked {
        nav.set_route(route, init.time_step as f64 * sc.dt);
    }
    let steer0 = if init.velocity.abs() > 0.1 {
        (v.wheelbase() * init.yaw_rate / init.velocity)
            .atan()
            .clamp(-v.steer_max, v.steer_max)
    } else {
        0.0
    };
    let mut ks = v.from_center(init.position, init.orientation, init.velocity, steer0);
    let record = |ks: &KsState, step: i64| {
        let c = v.center(ks);
        KsSolutionState {
            time_step: step,
            x: c.x,
            y: c.y,
            steering_angle: ks.steer,
            velocity: ks.v,
            orientation: ks.psi,
        }
    };
    run.states.push(record(&ks, init.time_step));
    let end_step = last_step.unwrap_or(init.time_step + (60.0 / sc.dt) as i64);
    let mut step = init.time_step;
    let mut applied_acc: f64 = 0.0;
    loop {
        let obstacles = perceive(sc, step, o.prediction);
        let omega = ks.v * ks.steer.tan() / v.wheelbase();
        let odom = Odometry {
            pose: Pose2::new(ks.x, ks.y, ks.psi),
            v: ks.v,
            omega,
        };
        let t = step as f64 * sc.dt;
        let t0 = Instant::now();
        let cmd = nav.update(t, &odom, &obstacles);
        run.plan_ms.push(t0.elapsed().as_secs_f64() * 1e3);
        let v_cmd = match time_to_arrival(sc, pp, step, positional) {
            Some(left_s) => cmd.v.min(route_left(nav.route(), odom.pose.pos(), goal.pos()) / left_s),
            None => cmd.v,
        };
        run.cycles.push(CrCycle::of(&nav, &cmd, &v));
        let u = ks_inputs(&v, &ks, (&cmd, v_cmd), applied_acc, nav.planner_params(), sc.dt);
        applied_acc = u.1;
        ks = v.step(&ks, u, sc.dt);
        step += 1;
        let s = record(&ks, step);
        run.states.push(s);
        if let Some(status) = collided(sc, &cm, &v, &s, &mut run.min_clearance_m) {
            run.status = status;
            return run;
        }
        let e = EgoState {
            time_step: step,
            position: Vec2::new(s.x, s.y),
            orientation: s.orientation,
            velocity: s.velocity,
        };
        let reached = pp.reached(&e, sc);
        if reached && (positional || step >= end_step) {
            run.status = CrStatus::Reached { step };
            return run;
        }
        if step >= end_step {
            run.status = CrStatus::GoalMissed { step };
            return run;
        }
    }
}

/// The arrival governor's time (s) left at `step` until the middle of the goal's time window,
/// when the goal has a position and a window more than a step away.
fn time_to_arrival(sc: &CrScenario, pp: &PlanningProblem, step: i64, positional: bool) -> Option<f64> {
    let w = pp.goals.first().and_then(|g| g.time_step).filter(|_| positional)?;
    let left_s = ((w.start + w.end) as f64 * 0.5 - step as f64) * sc.dt;
    (left_s > sc.dt).then_some(left_s)
}

/// Length (m) of the route from `at` to `goal` (the straight line without a route).
fn route_left(route: Option<&[Vec2]>, at: Vec2, goal: Vec2) -> f64 {
    let Some(r) = route.filter(|r| r.len() >= 2) else {
        return at.dist(goal);
    };
    let k = (0..r.len())
        .min_by(|&a, &b| r[a].dist(at).total_cmp(&r[b].dist(at)))
        .unwrap_or(0);
    at.dist(r[k]) + r[k..].windows(2).map(|w| w[0].dist(w[1])).sum::<f64>()
}

/// The result of a whole scenario: every planning problem driven, and the solution when all
/// reached their goals.
#[derive(Debug, Clone, Serialize)]
pub struct CrSummary {
    /// Whether every problem reached its goal (and the solution was made).
    pub solved: bool,
    /// `solved`, else the first failure's kind ([`CrStatus::kind`]).
    pub status: String,
    /// The solution's benchmark id (`KS2:WX1:<scenario>:2020a`).
    pub benchmark_id: String,
    /// The step each problem reached its goal at (None where it did not).
    pub goal_reached_step: Vec<Option<i64>>,
    /// Smallest clearance to another road user over all problems (m).
    pub min_clearance_m: Option<f64>,
    /// Cycle compute times over all problems (ms).
    pub plan_ms: crate::stats::Summary,
    /// Compute time of every cycle of every problem, summed (s).
    pub plan_s: f64,
    /// The scenario time driven: the longest problem's steps times the scenario's dt (s).
    pub driven_s: f64,
    /// How many times faster than real time the planning ran: `driven_s` / `plan_s` (None when
    /// nothing was planned).
    pub realtime_factor: Option<f64>,
    /// Elements of the file the planner did not use, with their counts.
    pub ignored: Vec<(String, usize)>,
    /// Each problem's run.
    pub problems: Vec<ProblemRun>,
}

/// Drives every planning problem of `sc` (in parallel) and writes the solution XML when all
/// reached their goals. The egos do not see each other (several problems share a road).
pub fn solve(sc: &CrScenario, o: &CrOptions) -> (CrSummary, Option<String>) {
    use rayon::prelude::*;
    let runs: Vec<ProblemRun> = sc.problems.par_iter().map(|pp| drive(sc, pp, o)).collect();
    let steps: Vec<Option<i64>> = runs
        .iter()
        .map(|r| match r.status {
            CrStatus::Reached { step } => Some(step),
            _ => None,
        })
        .collect();
    let failed = runs.iter().find(|r| !matches!(r.status, CrStatus::Reached { .. }));
    let solved = failed.is_none();
    let status = failed.map_or("solved", |r| r.status.kind()).to_string();
    let id = crate::scenario::commonroad::solution::benchmark_id(&sc.benchmark_id, o.vehicle.id, "WX1", runs.len());
    let xml = solved.then(|| {
        let sols: Vec<_> = runs
            .iter()
            .map(|r| crate::scenario::commonroad::solution::ProblemSolution {
                problem_id: r.problem_id,
                states: r.states.clone(),
            })
            .collect();
        crate::scenario::commonroad::solution::to_xml(&id, &sols)
    });
    let mut ms: Vec<f64> = runs.iter().flat_map(|r| r.plan_ms.iter().copied()).collect();
    ms.sort_by(f64::total_cmp);
    let plan_s = ms.iter().sum::<f64>() / 1e3;
    let driven_s = runs.iter().map(|r| r.states.len().saturating_sub(1)).max().unwrap_or(0) as f64 * sc.dt;
    let summary = CrSummary {
        solved,
        status,
        benchmark_id: id,
        goal_reached_step: steps,
        min_clearance_m: runs.iter().filter_map(|r| r.min_clearance_m).reduce(f64::min),
        plan_ms: crate::stats::Summary::of(&ms),
        plan_s,
        driven_s,
        realtime_factor: (plan_s > 0.0).then(|| driven_s / plan_s),
        ignored: sc.ignored.clone(),
        problems: runs,
    };
    (summary, xml)
}
