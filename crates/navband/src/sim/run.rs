//! The plant loop: per control cycle, perception (ground truth, or noisy centroids or a noisy
//! costmap through the tracker) -> the [`Navigator`] -> its command -> the vehicle model with
//! the plant's limits; obstacles move by their true motion; every simulation step checks the
//! footprint against the true obstacles and the walls. Metrics and logs are kept here; every
//! decision is the navigator's.
//!
//! Defined outcomes: `reached` (the navigator reports the goal within xy_goal_tolerance and
//! yaw_goal_tolerance), `collision` (ground-truth clearance zero or below: touching counts), and a
//! safe stop — the navigator gave up (`blocked`, `no_progress`, ...) or the time limit
//! (sim.max_time_s) passed — after which the vehicle is brought to rest within its deceleration
//! limit, still checked for clearance.

use super::log::{CycleSnap, Metrics, RunLog, StepRow};
use super::outcome::{Outcome, RunStop, SimError};
use super::perceive::Perceiver;
use super::world::{self, TrueObstacle};
use crate::map::{Costmap, DistanceField};
use crate::nav::{Cycle, Mode, NavParams, NavStats, Navigator, Odometry, StopReason};
use crate::obstacle::PredictedObstacle;
use crate::scenario::file::Scenario;
use crate::stats::Summary;
use crate::teb::TebParams;
use crate::vehicle::model::{self as vehicle, Limits, VehicleState};
use crate::vehicle::{Footprint, Kinematics};

/// Ground-truth clearance of the footprint at `pose` from the obstacles and walls (m).
fn clearance(fp: &Footprint, pose: crate::geom::Pose2, obs: &[TrueObstacle], field: Option<&DistanceField>) -> f64 {
    let mut c = f64::INFINITY;
    for o in obs {
        c = c.min(fp.clearance(pose, &o.shape, o.position).0);
    }
    if let Some(f) = field {
        c = c.min(fp.field_clearance(pose, f).0);
    }
    c
}

/// The simulated world: the vehicle, the true obstacles, and what the run measures of them.
struct Plant<'a> {
    kinematics: Kinematics,
    footprint: &'a Footprint,
    /// The limits the vehicle model enforces (the plant's, which may differ from the planner's).
    limits: Limits,
    /// The planner's limits, against which the driven motion is measured.
    promised: &'a TebParams,
    field: Option<DistanceField>,
    state: VehicleState,
    truth: Vec<TrueObstacle>,
    dt: f64,
    i: usize,
    steps: Vec<StepRow>,
    min_clear: f64,
    path_len: f64,
    violation: f64,
}

impl<'a> Plant<'a> {
    /// The world of `sc` at its start, with the walls of `costmap`; refused when the footprint
    /// starts in contact.
    fn new(sc: &'a Scenario, costmap: Option<&Costmap>) -> Result<Self, SimError> {
        let kin = sc.vehicle.kinematics;
        let start = sc.start_pose();
        let mut plant = Plant {
            kinematics: kin,
            footprint: &sc.vehicle.footprint,
            limits: sc.vehicle.plant_limits.unwrap_or_else(|| sc.planner.limits(kin)),
            promised: &sc.planner,
            field: costmap.map(|cm| DistanceField::from_costmap(cm, true)),
            state: VehicleState {
                pose: start,
                v: sc.start_velocity[0],
                omega: sc.start_velocity[1],
                steer: 0.0,
            },
            truth: world::obstacles(sc),
            dt: sc.sim.step_s,
            i: 0,
            steps: Vec::new(),
            min_clear: f64::INFINITY,
            path_len: 0.0,
            violation: 0.0,
        };
        plant.min_clear = clearance(plant.footprint, start, &plant.truth, plant.field.as_ref());
        if plant.min_clear <= 0.0 {
            return Err(SimError::StartBlocked);
        }
        Ok(plant)
    }

    /// Steps the vehicle under `cmd` and the obstacles by dt; the clearance after the step (m).
    fn step(&mut self, cmd: (f64, f64), mode: Mode) -> f64 {
        let t = self.i as f64 * self.dt;
        let next = vehicle::step(&self.state, cmd, self.dt, self.kinematics, &self.limits);
        let p = self.promised;
        let acc = ((next.v - self.state.v) / self.dt).abs();
        let alpha = ((next.omega - self.state.omega) / self.dt).abs();
        let ex = |v: f64, l: f64| if l > 0.0 { (v / l - 1.0).max(0.0) } else { 0.0 };
        self.violation = self
            .violation
            .max(ex(next.v, p.robot.max_vel_x))
            .max(ex(-next.v, p.robot.max_vel_x_backwards))
            .max(ex(next.omega.abs(), p.robot.max_vel_theta))
            .max(ex(acc, p.robot.acc_lim_x))
            .max(ex(alpha, p.robot.acc_lim_theta));
        self.path_len += next.pose.pos().dist(self.state.pose.pos());
        self.state = next;
        world::step(&mut self.truth, t, self.dt);
        self.i += 1;
        let c = clearance(self.footprint, self.state.pose, &self.truth, self.field.as_ref());
        self.steps.push(StepRow {
            t: self.i as f64 * self.dt,
            state: self.state,
            cmd,
            obstacles: self.truth.iter().map(|o| o.position).collect(),
            mode,
            clearance: c,
        });
        self.min_clear = self.min_clear.min(c);
        c
    }

    fn odometry(&self) -> Odometry {
        Odometry {
            pose: self.state.pose,
            v: self.state.v,
            omega: self.state.omega,
        }
    }

    /// Brings the vehicle to rest within its limits; the time of a collision meanwhile (s).
    fn stop(&mut self, mode: Mode) -> Option<f64> {
        let mut n = 0;
        while (self.state.v.abs() > 1e-6 || self.state.omega.abs() > 1e-6) && n < 10_000 {
            n += 1;
            if self.step((0.0, 0.0), mode) <= 0.0 {
                return Some(self.i as f64 * self.dt);
            }
        }
        None
    }
}

/// The navigator's settings of a scenario: its compute deadline and global re-planning rate
/// (sim.deadline_ms, sim.global_rate); the rest at their defaults.
pub fn nav_params(sc: &Scenario) -> NavParams {
    NavParams {
        deadline_ms: sc.sim.deadline_ms,
        global_rate: sc.sim.global_rate,
        ..NavParams::default()
    }
}

/// What a planning cycle saw and chose.
fn snapshot(t: f64, cy: &Cycle, perceived: &[PredictedObstacle], safe_stop: bool) -> CycleSnap {
    let out = &cy.plan;
    let best = &out.candidates[cy.followed.unwrap_or(out.selected)].plan;
    CycleSnap {
        t,
        band: best.band.poses.iter().map(|q| [q.x, q.y, q.theta]).collect(),
        candidates: out
            .alternatives()
            .map(|c| c.plan.band.poses.iter().map(|q| [q.x, q.y]).collect())
            .collect(),
        predictions: perceived
            .iter()
            .map(|o| (0..=5).map(|s| o.at(s as f64)).map(|q| [q.x, q.y]).collect())
            .collect(),
        safe_stop,
    }
}

/// How the loop ended.
enum End {
    Reached(f64),
    Collision(f64, f64),
    Stop(RunStop),
}

/// Runs `sc` closed-loop; `costmap` is the scenario's map (walls), if any.
pub fn run(sc: &Scenario, costmap: Option<&Costmap>) -> Result<RunLog, SimError> {
    let p = &sc.planner;
    let sim = &sc.sim;
    let kin = sc.vehicle.kinematics;
    let goal = sc.goal_pose();
    let start = sc.start_pose();
    let mut plant = Plant::new(sc, costmap)?;
    let mut nav = Navigator::new(
        p.clone(),
        nav_params(sc),
        kin,
        sc.vehicle.footprint.clone(),
        costmap.cloned(),
    )?;
    nav.set_goal(goal)?;
    nav.plan_route(start, 0.0)?;
    let mut perception = Perceiver::new(sim, &[start.pos(), goal.pos()], &plant.truth);
    let per_cycle = ((1.0 / sim.control_rate) / plant.dt).round().max(1.0) as usize;
    let ctrl_dt = per_cycle as f64 * plant.dt;
    let max_steps = (sim.max_time_s / plant.dt).ceil() as usize;
    plant.steps.reserve(max_steps.min(100_000));
    let (mut snaps, mut ms) = (Vec::new(), Vec::new());
    let mut cmd = (0.0, 0.0);
    let mut mode = Mode::SafeStop(StopReason::NoGoal);
    let end = loop {
        let t = plant.i as f64 * plant.dt;
        if plant.i % per_cycle == 0 {
            let odom = plant.odometry();
            if nav.goal_reached(&odom) {
                break End::Reached(t);
            }
            if plant.i >= max_steps {
                nav.cancel();
                let from_goal_m = odom.pose.pos().dist(goal.pos());
                break End::Stop(RunStop::TimeLimit {
                    limit_s: sim.max_time_s,
                    from_goal_m,
                });
            }
            let perceived = perception.perceive(&plant.truth, ctrl_dt);
            let planned_before = nav.stats().cycles;
            let c = nav.update(t, &odom, &perceived);
            let cy = nav.last_cycle().filter(|_| nav.stats().cycles > planned_before);
            ms.extend(cy.map(|cy| cy.compute_ms));
            if let (Mode::SafeStop(reason), true) = (c.mode, c.is_final()) {
                mode = c.mode;
                break End::Stop(RunStop::Navigator { at_s: t, reason });
            }
            let stopping = matches!(c.mode, Mode::SafeStop(_) | Mode::Escape);
            snaps.extend(cy.map(|cy| snapshot(t, cy, &perceived, stopping)));
            (cmd, mode) = ((c.v, c.omega), c.mode);
        }
        let c = plant.step(cmd, mode);
        if c <= 0.0 {
            break End::Collision(plant.i as f64 * plant.dt, c);
        }
    };
    let shapes = plant.truth.iter().map(|o| o.shape.clone()).collect();
    let metrics = finish(sc, &mut plant, end, mode, *nav.stats(), &ms);
    Ok(RunLog {
        metrics,
        steps: plant.steps,
        cycles: snaps,
        shapes,
    })
}

/// Ends the run as `end` says (a stop brings the vehicle to rest first) and measures it.
fn finish(sc: &Scenario, plant: &mut Plant, end: End, mode: Mode, mut stats: NavStats, ms: &[f64]) -> Metrics {
    let (outcome, reason, stop) = match end {
        End::Reached(t) => (Outcome::Reached, format!("goal reached at {t:.2} s"), None),
        End::Collision(t, c) => (
            Outcome::Collision,
            format!("collision at {t:.2} s (clearance {c:.3} m)"),
            None,
        ),
        End::Stop(why) => {
            if !matches!(mode, Mode::SafeStop(_) | Mode::Escape) {
                stats.safe_stops += 1;
            }
            let resting = Mode::SafeStop(match why {
                RunStop::Navigator { reason, .. } => reason,
                RunStop::TimeLimit { .. } => StopReason::Cancelled,
            });
            match plant.stop(resting) {
                Some(t) => (
                    Outcome::Collision,
                    format!("collision while stopping at {t:.2} s"),
                    Some(why),
                ),
                None => (Outcome::SafeStop, why.to_string(), Some(why)),
            }
        }
    };
    let time_to_goal_s = match end {
        End::Reached(t) => Some(t),
        _ => None,
    };
    Metrics {
        scenario: sc.name.clone(),
        outcome,
        reason,
        stop,
        reached_goal: outcome == Outcome::Reached,
        collision: outcome == Outcome::Collision,
        min_clearance_m: plant.min_clear,
        time_to_goal_s,
        path_length_m: plant.path_len,
        cycles: ms.len(),
        cycle_ms: Summary::of(ms),
        deadline_misses: stats.deadline_misses,
        deadline_stops: stats.deadline_stops,
        limit_violation: plant.violation,
        safe_stops: stats.safe_stops,
        oscillation_recoveries: stats.oscillation_recoveries,
        shrink_horizon_backups: stats.shrink_horizon_backups,
    }
}
