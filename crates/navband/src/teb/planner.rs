//! The TEB planner: initialises (or warm-starts) the band, optimises it, makes the limits hold
//! by time scaling, checks the dense clearance, and reports a status — never a silent bad band.

use super::band::Band;
use super::clearance::{dense_clearance_with, dense_predicted_clearance};
use super::init::{detour, encounters, push_out};
use super::limits::{figures, Figures};
use super::optimizer::{optimize, Context, OptStats, Workspace};
use super::params::TebParams;
use super::problem::Budget;
use super::renew::{degenerate, rank};
use super::retime::{stretch, time_scale};
use crate::geom::{Pose2, Vec2};
use crate::obstacle::PredictedObstacle;
use crate::vehicle::{Footprint, Kinematics};

/// A planning request: build it with [`Request::new`] and the `with_` methods.
#[derive(Debug, Clone)]
pub struct Request<'a> {
    /// Start pose (m, rad).
    pub start: Pose2,
    /// Goal pose (m, rad).
    pub goal: Pose2,
    /// Velocity at the start: forward speed (m/s), turn rate (rad/s).
    pub start_vel: (f64, f64),
    /// Obstacles.
    pub obstacles: &'a [PredictedObstacle],
    /// The vehicle's kinematics.
    pub kinematics: Kinematics,
    /// The vehicle's footprint.
    pub footprint: Footprint,
    /// An initial path (e.g. the global plan) (m), or None for a straight line.
    pub initial_path: Option<&'a [Vec2]>,
    /// The walls of a map as a signed distance field, or None.
    pub field: Option<&'a crate::map::DistanceField>,
    /// Via-points the band should pass (m) (weight_viapoint).
    pub via_points: &'a [Vec2],
    /// Wall-clock time by which the optimisation stops with the best band so far (None: none).
    pub deadline: Option<std::time::Instant>,
}

impl<'a> Request<'a> {
    /// A request from `start` to `goal` (m, rad): at rest, no obstacles, differential drive with
    /// a point footprint, a straight initial line, no walls, no via-points, no deadline.
    pub fn new(start: Pose2, goal: Pose2) -> Self {
        Self {
            start,
            goal,
            start_vel: (0.0, 0.0),
            obstacles: &[],
            kinematics: Kinematics::DiffDrive,
            footprint: Footprint::Point,
            initial_path: None,
            field: None,
            via_points: &[],
            deadline: None,
        }
    }

    /// With the velocity at the start: forward speed v (m/s), turn rate ω (rad/s).
    pub fn with_start_vel(mut self, v: f64, omega: f64) -> Self {
        self.start_vel = (v, omega);
        self
    }

    /// With the obstacles and their predicted motion.
    pub fn with_obstacles(mut self, obstacles: &'a [PredictedObstacle]) -> Self {
        self.obstacles = obstacles;
        self
    }

    /// With the vehicle's kinematics and footprint.
    pub fn with_vehicle(mut self, kinematics: Kinematics, footprint: Footprint) -> Self {
        self.kinematics = kinematics;
        self.footprint = footprint;
        self
    }

    /// With an initial path (e.g. the rest of the global plan) (m); None: a straight line.
    pub fn with_initial_path(mut self, path: Option<&'a [Vec2]>) -> Self {
        self.initial_path = path;
        self
    }

    /// With the walls of a map as a signed distance field.
    pub fn with_field(mut self, field: Option<&'a crate::map::DistanceField>) -> Self {
        self.field = field;
        self
    }

    /// With via-points the band should pass (m).
    pub fn with_via_points(mut self, via_points: &'a [Vec2]) -> Self {
        self.via_points = via_points;
        self
    }

    /// With a wall-clock instant at which the optimisation stops with the best band so far.
    pub fn with_deadline(mut self, deadline: Option<std::time::Instant>) -> Self {
        self.deadline = deadline;
        self
    }
}

/// Sets `p`'s max_vel_x and max_vel_x_backwards to the `configured` ones (m/s) capped at
/// `limit` (m/s; a non-finite or non-positive limit counts as 0.001 m/s, the smallest valid
/// max_vel_x).
pub(crate) fn apply_speed_limit(p: &mut TebParams, configured: (f64, f64), limit: Option<f64>) {
    let cap = limit.map_or(
        f64::INFINITY,
        |l| if l.is_finite() && l > 0.0 { l.max(1e-3) } else { 1e-3 },
    );
    p.robot.max_vel_x = configured.0.min(cap);
    p.robot.max_vel_x_backwards = configured.1.min(cap);
}

/// Why a band is not feasible, with the figures.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Infeasibility {
    /// A velocity or acceleration limit is exceeded by more than 1%.
    Limits {
        /// Largest relative excess over a limit (0.05: 5% over).
        excess: f64,
    },
    /// The dense clearance (along the path, or over time from moving obstacles) is below
    /// min_obstacle_dist, less 1%.
    Clearance {
        /// Smallest clearance of the band (m).
        got_m: f64,
        /// min_obstacle_dist (m).
        needed_m: f64,
    },
}

impl std::fmt::Display for Infeasibility {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Limits { excess } => write!(f, "limits exceeded by {:.1}%", 100.0 * excess),
            Self::Clearance { got_m, needed_m } => {
                write!(f, "clearance {got_m:.3} m below min_obstacle_dist {needed_m:.3} m")
            }
        }
    }
}

/// Outcome of a plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Status {
    /// Limits hold within 1% and the clearance is at least min_obstacle_dist (less 1%).
    Ok,
    /// A band was found but it violates something, said here with the figures.
    Infeasible(Infeasibility),
}

impl Status {
    /// `ok` or `infeasible`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Ok => "ok",
            Self::Infeasible(_) => "infeasible",
        }
    }

    /// The reason, when infeasible.
    pub fn infeasibility(&self) -> Option<Infeasibility> {
        match self {
            Self::Ok => None,
            Self::Infeasible(i) => Some(*i),
        }
    }
}

/// A plan: the band, its figures and its status.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Outcome.
    pub status: Status,
    /// The optimised band.
    pub band: Band,
    /// Its figures.
    pub figures: Figures,
    /// Solver statistics.
    pub stats: OptStats,
}

impl Plan {
    /// The velocity command from the band's first interval: forward speed v (m/s) and turn rate
    /// ω (rad/s); for a car-like robot also the steering angle atan(wheelbase / R) (rad).
    pub fn command(&self, kinematics: Kinematics) -> (f64, f64, Option<f64>) {
        let b = &self.band;
        let (a, c) = (b.poses[0], b.poses[1]);
        let (v, _) = super::terms::velocity::speed(&[a.x, a.y, a.theta, c.x, c.y, c.theta, b.dts[0]]);
        let (w, _) = super::terms::velocity::turn_rate(a.theta, c.theta, b.dts[0]);
        let steer = match kinematics {
            Kinematics::CarLike { wheelbase, .. } => Some(if v.abs() < 1e-9 {
                0.0
            } else {
                (wheelbase * w / v).atan()
            }),
            Kinematics::DiffDrive => None,
        };
        (v, w, steer)
    }

    /// The trajectory as (t (s), x (m), y (m), θ (rad)) per pose.
    pub fn trajectory(&self) -> Vec<[f64; 4]> {
        let mut t = 0.0;
        let mut out = Vec::with_capacity(self.band.len());
        for (k, p) in self.band.poses.iter().enumerate() {
            out.push([t, p.x, p.y, p.theta]);
            if k < self.band.dts.len() {
                t += self.band.dts[k];
            }
        }
        out
    }
}

/// Clearance of a warm band's poses for `req` (m): each pose from every obstacle at the pose's
/// time (or frozen), and from the walls. Only decides whether the warm band is kept; the returned
/// band is checked densely.
fn warm_clearance(b: &Band, req: &Request, p: &TebParams) -> f64 {
    let predict = p.obstacles.include_dynamic_obstacles;
    let mut t = 0.0;
    let mut best = f64::INFINITY;
    for (k, q) in b.poses.iter().enumerate() {
        for o in req.obstacles {
            let at = if predict { o.at(t) } else { o.position };
            best = best.min(req.footprint.clearance(*q, &o.shape, at).0);
        }
        if let Some(f) = req.field {
            best = best.min(req.footprint.field_clearance(*q, f).0);
        }
        if k < b.dts.len() {
            t += b.dts[k];
        }
    }
    best
}

/// Dense clearance of a warm band for `req`: over time when obstacles move, else along the path (m).
fn dense_warm_clearance(b: &Band, req: &Request, p: &TebParams) -> f64 {
    if p.obstacles.include_dynamic_obstacles && req.obstacles.iter().any(PredictedObstacle::is_dynamic) {
        dense_predicted_clearance(b, req.obstacles, req.field, &req.footprint, 0.05)
    } else {
        dense_clearance_with(b, req.obstacles, req.field, &req.footprint, 0.05)
    }
}

/// The planner with its warm-start band and buffers.
#[derive(Debug, Default)]
pub struct TebPlanner {
    params: TebParams,
    /// The configured max_vel_x and max_vel_x_backwards (m/s), which a speed limit caps.
    configured_vel: (f64, f64),
    band: Option<Band>,
    /// Whether the last plan was ok (its warm band then gets only the cheap check by poses).
    last_ok: bool,
    /// Warm bands replaced by a fresh one.
    renewals: u64,
    ws: Workspace,
}

impl TebPlanner {
    /// A planner with validated parameters.
    pub fn new(params: TebParams) -> Result<Self, super::param_file::TebParamError> {
        params.validate("parameters")?;
        Ok(Self {
            configured_vel: (params.robot.max_vel_x, params.robot.max_vel_x_backwards),
            params,
            band: None,
            last_ok: false,
            renewals: 0,
            ws: Workspace::default(),
        })
    }

    /// The validated parameters in force.
    pub fn params(&self) -> &TebParams {
        &self.params
    }

    /// Caps max_vel_x and max_vel_x_backwards at `limit` (m/s; a non-finite or non-positive
    /// limit is taken as the smallest valid max_vel_x, 0.001 m/s), or lifts the cap (None). The
    /// warm band is kept: the next cycle re-times it under the new limit.
    pub fn set_speed_limit(&mut self, limit: Option<f64>) {
        apply_speed_limit(&mut self.params, self.configured_vel, limit);
    }

    /// Forgets the warm-start band.
    pub fn reset(&mut self) {
        self.band = None;
        self.last_ok = false;
    }

    /// The cold-start band for `req`: the initial path (or a polyline around blocking obstacles)
    /// resampled every dt_ref · max_vel_x, then pushed clear of the map's walls.
    pub fn initial_band(&self, req: &Request) -> Band {
        let p = &self.params;
        let step = p.trajectory.dt_ref * p.robot.max_vel_x;
        let radius = req.footprint.bounding_radius();
        // Static obstacles get the clearance the obstacle penalty aims at (the band then starts
        // next to the optimum of its own problem). Moving ones are only predicted: their
        // inflation distance and a fifth more, for the prediction's error.
        let clear = p.obstacles.min_obstacle_dist + p.optim.penalty_epsilon;
        let path: Vec<Vec2> = match req.initial_path {
            Some(path) if path.len() >= 2 => path.to_vec(),
            _ => {
                let moving_clear = 1.2
                    * (p.obstacles
                        .dynamic_obstacle_inflation_dist
                        .max(p.obstacles.min_obstacle_dist)
                        + p.optim.penalty_epsilon);
                let clears: Vec<f64> = req
                    .obstacles
                    .iter()
                    .map(|o| if o.is_dynamic() { moving_clear } else { clear })
                    .collect();
                let at = if p.obstacles.include_dynamic_obstacles {
                    encounters(req.start.pos(), req.goal.pos(), req.obstacles, 0.9 * p.robot.max_vel_x)
                } else {
                    req.obstacles.to_vec()
                };
                detour(req.start.pos(), req.goal.pos(), &at, radius, &clears)
            }
        };
        let mut b = Band::through_at_most(
            &path,
            req.start,
            req.goal,
            step,
            p.trajectory.dt_ref,
            (p.trajectory.min_samples, p.trajectory.max_samples),
        );
        if let Some(f) = req.field {
            push_out(&mut b, f, radius, clear);
        }
        b
    }

    /// Plans for `req`, warm-starting from the previous band when the goal is unchanged.
    pub fn plan(&mut self, req: &Request) -> Plan {
        let budget = Budget::of(&self.params);
        self.plan_with_budget(req, budget)
    }

    /// As [`Self::plan`], with `budget` iterations instead of the parameters' (the homotopy
    /// planner gives its alternatives fewer).
    pub fn plan_with_budget(&mut self, req: &Request, budget: Budget) -> Plan {
        let p = &self.params;
        let r_min = match req.kinematics {
            Kinematics::CarLike { min_turning_radius, .. } => min_turning_radius.max(p.robot.min_turning_radius),
            Kinematics::DiffDrive => p.robot.min_turning_radius,
        };
        let warm = self.band.take().filter(|b| {
            b.poses.last().is_some_and(|g| g.pos().dist(req.goal.pos()) < 1e-9)
                && if self.last_ok {
                    warm_clearance(b, req, p)
                } else {
                    dense_warm_clearance(b, req, p)
                } >= 0.99 * p.obstacles.min_obstacle_dist
        });
        let renewable = warm.is_some();
        let mut band = match warm {
            Some(mut b) => {
                b.prune_to(req.start, 10, p.trajectory.min_samples);
                let last = b.len() - 1;
                b.poses[last] = req.goal;
                b
            }
            None => {
                self.ws.forget();
                self.initial_band(req)
            }
        };
        let ctx = Context {
            params: p,
            obstacles: req.obstacles,
            footprint: &req.footprint,
            start_vel: req.start_vel,
            r_min,
            field: req.field,
            via_points: req.via_points,
            deadline: req.deadline,
            budget,
        };
        let stats = optimize(&mut band, &ctx, &mut self.ws);
        let mut plan = finish(&band, stats, req, p);
        // A warm band can knot itself into loops (a wait that outlived its obstacle: unwinding a
        // full turn of heading is no continuous deformation, so the optimiser never undoes it) or
        // wander far off: then a fresh band competes, and the better one is kept.
        if renewable && degenerate(&band, req) {
            let kept = self.ws.warm_state();
            self.ws.forget();
            let mut fresh = self.initial_band(req);
            let stats = optimize(&mut fresh, &ctx, &mut self.ws);
            let alt = finish(&fresh, stats, req, p);
            if rank(&alt) < rank(&plan) {
                plan = alt;
                band = fresh;
                self.renewals += 1;
            } else {
                self.ws.set_warm_state(kept);
            }
        }
        self.band = Some(band);
        self.last_ok = plan.status == Status::Ok;
        plan
    }

    /// Warm bands replaced by a fresh band since the planner was made: a warm band that winds a
    /// full turn more than its reference path, turns two more, or is twice as long plus 1 m
    /// competes with a fresh one each cycle, and the better is kept.
    pub fn renewals(&self) -> u64 {
        self.renewals
    }
}

/// The plan of the optimised `band`: time-scaled so the limits hold, its figures and status.
fn finish(band: &Band, stats: OptStats, req: &Request, p: &TebParams) -> Plan {
    let dynamic = p.obstacles.include_dynamic_obstacles && req.obstacles.iter().any(PredictedObstacle::is_dynamic);
    let mut out = band.clone();
    time_scale(&mut out, p, req.start_vel, 100);
    let mut figures = figures(&out, p, req.start_vel, req.obstacles, req.field, &req.footprint);
    if dynamic && figures.min_predicted_clearance_m < 0.99 * p.obstacles.min_obstacle_dist {
        // Re-timing moved the band into a moving obstacle's way: keep the optimiser's timing
        // and only stretch where a limit is exceeded.
        let mut kept = band.clone();
        stretch(&mut kept, p, req.start_vel, 100);
        let f = super::limits::figures(&kept, p, req.start_vel, req.obstacles, req.field, &req.footprint);
        if f.min_predicted_clearance_m > figures.min_predicted_clearance_m {
            out = kept;
            figures = f;
        }
    }
    let clearance = figures.min_clearance_m.min(figures.min_predicted_clearance_m);
    let status = if figures.limit_violation > 0.01 {
        Status::Infeasible(Infeasibility::Limits {
            excess: figures.limit_violation,
        })
    } else if clearance < 0.99 * p.obstacles.min_obstacle_dist {
        Status::Infeasible(Infeasibility::Clearance {
            got_m: clearance,
            needed_m: p.obstacles.min_obstacle_dist,
        })
    } else {
        Status::Ok
    };
    Plan {
        status,
        band: out,
        figures,
        stats,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::normalize_angle;

    /// A band from (0, 0) to (4, 0) along x with a full loop of radius 0.3 m at x = 2.
    fn knotted() -> Band {
        let mut poses: Vec<Pose2> = (0..=16).map(|k| Pose2::new(0.125 * k as f64, 0.0, 0.0)).collect();
        for k in 1..24 {
            let a = std::f64::consts::TAU * k as f64 / 24.0;
            poses.push(Pose2::new(2.0 + 0.3 * a.sin(), 0.3 - 0.3 * a.cos(), normalize_angle(a)));
        }
        poses.extend((16..=32).map(|k| Pose2::new(0.125 * k as f64, 0.0, 0.0)));
        let dts = vec![0.3; poses.len() - 1];
        Band { poses, dts }
    }

    #[test]
    fn a_knotted_warm_band_is_replaced_by_a_fresh_one_and_a_clean_one_is_kept() {
        let req = Request::new(Pose2::new(0.0, 0.0, 0.0), Pose2::new(4.0, 0.0, 0.0));
        let loop_band = knotted();
        assert!(degenerate(&loop_band, &req));
        let mut planner = TebPlanner::new(TebParams::default()).unwrap();
        planner.band = Some(loop_band);
        planner.last_ok = true;
        let plan = planner.plan(&req);
        assert_eq!(planner.renewals(), 1);
        assert_eq!(plan.status, Status::Ok);
        let (turn, _) = crate::teb::renew::turning(plan.band.poses.iter().map(|q| q.theta));
        assert!(turn < 1.0, "the fresh band is straight: it turns {turn} rad");
        assert!(plan.band.duration() < 12.0, "{}", plan.band.duration());
        // The next cycles warm-start the clean band and keep it.
        for _ in 0..3 {
            planner.plan(&req);
        }
        assert_eq!(planner.renewals(), 1);
        assert!(!degenerate(planner.band.as_ref().unwrap(), &req));
    }
}
