//! The closed loop: per control cycle, perception (ground truth or noisy centroids through the
//! Kalman tracker) -> predicted obstacles -> global plan on the scenario's map (once, or at
//! sim.global_rate) -> homotopy TEB from the current state and measured velocity, under the
//! cycle's compute deadline -> command -> vehicle model; obstacles move by their true motion;
//! every simulation step checks the footprint against the true obstacles and the walls.
//!
//! Defined outcomes: `reached` (within xy_goal_tolerance and yaw_goal_tolerance), `collision`
//! (ground-truth clearance zero or below: touching counts), and a safe stop with its reason — no feasible band for
//! 5 s with the vehicle at rest, or the time limit (sim.max_time_s), after which the vehicle is
//! brought to rest within its deceleration limit. A band infeasible only beyond its first
//! feasibility_check_no_poses poses is still followed (re-planned next cycle); when no candidate
//! passes even that, the vehicle decelerates within acc_lim_x / acc_lim_theta (counted in
//! `safe_stops`) — unless standing still would itself lose the clearance to an obstacle coming
//! at it, when it follows the candidate that stays farthest away or, if it keeps more, a constant
//! escape command rolled out through the vehicle model (evasion).

use super::perceive::Perceiver;
use super::vehicle::{self, Limits, VehicleState};
use super::world::{self, TrueObstacle};
use crate::geom::{normalize_angle, Pose2, Vec2};
use crate::global::{GlobalPlanner, GlobalPlannerParams};
use crate::homotopy::HomotopyPlanner;
use crate::map::{Costmap, DistanceField};
use crate::obstacle::Shape;
use crate::scenario::file::Scenario;
use crate::teb::check::dense_predicted_clearance;
use crate::teb::{Request, Status};
use serde::Serialize;
use std::time::{Duration, Instant};

/// Cycle times [ms].
#[derive(Debug, Clone, Copy, Serialize, PartialEq, Default)]
pub struct CycleMs {
    /// Median.
    pub median: f64,
    /// 90th percentile.
    pub p90: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest.
    pub max: f64,
}

/// The figures of a run (`metrics.json`). Every field but `cycle_ms` is a function of the
/// scenario alone — the same scenario gives the same values — as long as `deadline_stops` is 0
/// (cycle_ms is measured wall time; a deadline cuts work at a wall-clock instant).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Metrics {
    /// Scenario name.
    pub scenario: String,
    /// `reached`, `collision`, or `safe_stop`.
    pub outcome: String,
    /// Why the run ended as it did.
    pub reason: String,
    /// Whether the goal was reached within tolerance.
    pub reached_goal: bool,
    /// Whether the footprint touched an obstacle or a wall.
    pub collision: bool,
    /// Smallest ground-truth clearance over the run [m].
    pub min_clearance_m: f64,
    /// Time to the goal [s], when reached.
    pub time_to_goal_s: Option<f64>,
    /// Driven path length [m].
    pub path_length_m: f64,
    /// Planning cycles.
    pub cycles: usize,
    /// Planning time per cycle [ms] (wall clock, not reproducible).
    pub cycle_ms: CycleMs,
    /// Cycles whose planning ran past sim.deadline_ms.
    pub deadline_misses: usize,
    /// Cycles in which the compute deadline cut an optimisation short (such a run depends on the
    /// machine's speed and is not reproducible).
    pub deadline_stops: usize,
    /// Largest relative excess of the driven speeds and accelerations over the limits.
    pub limit_violation: f64,
    /// Times the vehicle entered a safe stop (no feasible band, or the end of time).
    pub safe_stops: usize,
    /// Times the oscillation recovery reset the candidates.
    pub oscillation_recoveries: usize,
    /// Times the shrink-horizon backup set a nearer goal.
    pub shrink_horizon_backups: usize,
}

/// One simulation step of the log.
#[derive(Debug, Clone, PartialEq)]
pub struct StepRow {
    /// Time [s].
    pub t: f64,
    /// Vehicle state.
    pub state: VehicleState,
    /// Command (v [m/s], ω [rad/s]) in force.
    pub cmd: (f64, f64),
    /// True obstacle positions [m].
    pub obstacles: Vec<Vec2>,
    /// Id of the selected candidate (-1 during a safe stop).
    pub class: i64,
    /// Ground-truth clearance of the footprint [m].
    pub clearance: f64,
}

/// What a planning cycle saw and chose, for figures and the replay.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleSnap {
    /// Time [s].
    pub t: f64,
    /// The selected band's poses (x, y, θ).
    pub band: Vec<[f64; 3]>,
    /// The other candidates' positions.
    pub candidates: Vec<Vec<[f64; 2]>>,
    /// Perceived obstacles' predicted positions over the next 5 s (1 s apart).
    pub predictions: Vec<Vec<[f64; 2]>>,
    /// Whether the cycle commanded a safe stop.
    pub safe_stop: bool,
}

/// A whole run.
#[derive(Debug, Clone)]
pub struct RunLog {
    /// Figures.
    pub metrics: Metrics,
    /// Every simulation step.
    pub steps: Vec<StepRow>,
    /// Every planning cycle.
    pub cycles: Vec<CycleSnap>,
    /// Shapes of the true obstacles (same order as in the steps).
    pub shapes: Vec<Shape>,
}

/// A scenario the simulator cannot run, naming the field.
#[derive(Debug, thiserror::Error)]
#[error("{field}: {msg}")]
pub struct SimError {
    /// The offending field.
    pub field: String,
    /// What is wrong.
    pub msg: String,
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        0.0
    } else {
        sorted[((sorted.len() - 1) as f64 * p).round() as usize]
    }
}

/// Ground-truth clearance of the footprint at `pose` from the obstacles and walls [m].
fn clearance(fp: &crate::vehicle::Footprint, pose: Pose2, obs: &[TrueObstacle], field: Option<&DistanceField>) -> f64 {
    let mut c = f64::INFINITY;
    for o in obs {
        c = c.min(fp.clearance(pose, &o.shape, o.position).0);
    }
    if let Some(f) = field {
        c = c.min(fp.field_clearance(pose, f).0);
    }
    c
}

/// Appends the step at `t` [s] to the log with its ground-truth clearance, which it returns [m].
#[allow(clippy::too_many_arguments)]
fn record(
    steps: &mut Vec<StepRow>,
    t: f64,
    state: VehicleState,
    cmd: (f64, f64),
    class: i64,
    truth: &[TrueObstacle],
    fp: &crate::vehicle::Footprint,
    field: Option<&DistanceField>,
) -> f64 {
    let c = clearance(fp, state.pose, truth, field);
    steps.push(StepRow {
        t,
        state,
        cmd,
        obstacles: truth.iter().map(|o| o.position).collect(),
        class,
        clearance: c,
    });
    c
}

/// Runs `sc` closed-loop; `costmap` is the scenario's map (walls), if any.
pub fn run(sc: &Scenario, costmap: Option<&Costmap>) -> Result<RunLog, SimError> {
    let p = sc.planner.clone();
    let sim = &sc.sim;
    let kin = sc.vehicle.kinematics;
    let fp = sc.vehicle.footprint.clone();
    let lim = Limits::from_params(&p, kin);
    let field = costmap.map(|cm| DistanceField::from_costmap(cm, true));
    let goal = sc.goal_pose();
    let mut truth = world::obstacles(sc);
    let shapes: Vec<Shape> = truth.iter().map(|o| o.shape.clone()).collect();
    let start = sc.start_pose();
    if clearance(&fp, start, &truth, field.as_ref()) <= 0.0 {
        return Err(SimError {
            field: "start".into(),
            msg: "the footprint at the start overlaps an obstacle or a wall".into(),
        });
    }
    if let Some(f) = &field {
        if fp.field_clearance(goal, f).0 <= 0.0 {
            return Err(SimError {
                field: "goal".into(),
                msg: "the goal is inside a wall of the map".into(),
            });
        }
    }
    // Global path on the map.
    let mut global = match costmap {
        Some(_) => Some(
            GlobalPlanner::new(GlobalPlannerParams::default()).map_err(|e| SimError {
                field: "global planner".into(),
                msg: e.to_string(),
            })?,
        ),
        None => None,
    };
    let plan_global = |g: &mut GlobalPlanner, from: Pose2| -> Option<Vec<Vec2>> {
        let cm = costmap?;
        g.plan(cm, from, goal)
            .ok()
            .map(|gp| gp.poses.iter().map(|q| q.pos()).collect())
    };
    let mut path: Option<Vec<Vec2>> = global.as_mut().and_then(|g| plan_global(g, start));
    if costmap.is_some() && path.is_none() {
        return Err(SimError {
            field: "goal".into(),
            msg: "no global path from the start to the goal on the map".into(),
        });
    }
    let mut hp = HomotopyPlanner::new(p.clone()).map_err(|e| SimError {
        field: "planner".into(),
        msg: e.to_string(),
    })?;
    let mut perception = Perceiver::new(sim, &[start.pos(), goal.pos()], &truth);
    let dt = sim.step_s;
    let per_cycle = ((1.0 / sim.control_rate) / dt).round().max(1.0) as usize;
    let ctrl_dt = per_cycle as f64 * dt;
    let max_steps = (sim.max_time_s / dt).ceil() as usize;
    let mut state = VehicleState {
        pose: start,
        v: sc.start_velocity[0],
        omega: sc.start_velocity[1],
        steer: 0.0,
    };
    let mut cmd = (0.0, 0.0);
    let mut class = -1i64;
    let mut steps = Vec::with_capacity(max_steps.min(100_000));
    let mut snaps = Vec::new();
    let mut ms = Vec::new();
    let (mut deadline_misses, mut deadline_stops, mut safe_stops, mut recoveries) = (0, 0, 0, 0);
    let mut in_stop = false;
    let mut infeasible_since: Option<f64> = None;
    // Shrink-horizon backup: a nearer goal on the last band, and until when it holds.
    let mut local_goal: Option<(Pose2, f64)> = None;
    let mut backups = 0;
    let mut min_clear = clearance(&fp, start, &truth, field.as_ref());
    let mut path_len = 0.0;
    let mut last_global = 0.0;
    let mut progress: Vec<(f64, f64)> = Vec::new(); // (t, distance to goal) per cycle
    let mut violation: f64 = 0.0;
    let mut outcome = ("safe_stop", String::new());
    let mut reached_at = None;
    let mut collision = false;
    let mut stop_reason = String::new();
    let mut i = 0usize;
    'run: loop {
        let t = i as f64 * dt;
        if i % per_cycle == 0 {
            // Goal check.
            let dxy = state.pose.pos().dist(goal.pos());
            let dyaw = normalize_angle(state.pose.theta - goal.theta).abs();
            if dxy <= p.xy_goal_tolerance && dyaw <= p.yaw_goal_tolerance {
                reached_at = Some(t);
                outcome = ("reached", format!("goal reached at {t:.2} s"));
                break 'run;
            }
            if i >= max_steps {
                stop_reason = format!(
                    "time limit {:.0} s (sim.max_time_s) reached {dxy:.2} m from the goal",
                    sim.max_time_s
                );
                break 'run;
            }
            let perceived = perception.perceive(&truth, ctrl_dt);
            if let Some(g) = global.as_mut() {
                if sim.global_rate > 0.0 && t - last_global >= 1.0 / sim.global_rate {
                    last_global = t;
                    if let Some(np) = plan_global(g, state.pose) {
                        path = Some(np);
                    }
                }
            }
            // The rest of the global path from the point nearest to the vehicle.
            let rest: Option<Vec<Vec2>> = path.as_ref().map(|pp| {
                let k = (0..pp.len())
                    .min_by(|&a, &b| pp[a].dist(state.pose.pos()).total_cmp(&pp[b].dist(state.pose.pos())))
                    .unwrap_or(0);
                let mut v = vec![state.pose.pos()];
                v.extend_from_slice(&pp[(k + 1).min(pp.len() - 1)..]);
                v
            });
            if let Some((g, until)) = local_goal {
                if t >= until || state.pose.pos().dist(g.pos()) <= 2.0 * p.xy_goal_tolerance {
                    local_goal = None;
                }
            }
            let plan_goal = local_goal.map_or(goal, |g| g.0);
            let t0 = Instant::now();
            let req = Request {
                start: state.pose,
                goal: plan_goal,
                start_vel: (state.v, state.omega),
                obstacles: &perceived,
                kinematics: kin,
                footprint: fp.clone(),
                initial_path: if local_goal.is_some() { None } else { rest.as_deref() },
                field: field.as_ref(),
                via_points: &[],
                // The optimisation stops at 80% of the budget; the checks of the bands take the rest.
                deadline: Some(t0 + Duration::from_secs_f64(0.8 * sim.deadline_ms * 1e-3)),
            };
            let out = hp.plan(&req, t);
            let took = t0.elapsed().as_secs_f64() * 1e3;
            ms.push(took);
            if took > sim.deadline_ms {
                deadline_misses += 1;
            }
            if out.candidates.iter().any(|c| c.plan.stats.deadline_hit) {
                deadline_stops += 1;
            }
            // Follow the selected band when it is feasible; otherwise the cheapest candidate whose
            // first feasibility_check_no_poses poses keep the limits and the predicted clearance
            // (a conflict far ahead is re-planned in later cycles, as teb does); otherwise stop.
            // Predicted clearance of a band's first poses (and the time they span).
            let head_clearance = |pl: &crate::teb::Plan| {
                let k = p.feasibility_check_no_poses.clamp(1, pl.band.dts.len());
                let head = crate::teb::Band {
                    poses: pl.band.poses[..=k].to_vec(),
                    dts: pl.band.dts[..k].to_vec(),
                };
                let c = dense_predicted_clearance(&head, &perceived, field.as_ref(), &fp, 0.05);
                (c, head.duration())
            };
            let limits_ok = |pl: &crate::teb::Plan| pl.figures.limit_violation <= 0.01;
            let mut escape_cmd: Option<(f64, f64)> = None;
            let mut order: Vec<usize> = (0..out.candidates.len()).collect();
            order.sort_by(|&a, &b| out.candidates[a].cost.total_cmp(&out.candidates[b].cost));
            let follow = if out.best().status == Status::Ok {
                Some(out.selected)
            } else if let Some(k) = order.iter().copied().find(|&k| {
                let pl = &out.candidates[k].plan;
                limits_ok(pl) && head_clearance(pl).0 >= 0.99 * p.min_obstacle_dist
            }) {
                Some(k)
            } else {
                // Nothing keeps the clearance even at its start. Standing still is the safe stop
                // unless an obstacle is coming at the vehicle: then follow the candidate that
                // stays farthest from everything over the same horizon (evasion).
                let horizon = out
                    .candidates
                    .iter()
                    .map(|c| head_clearance(&c.plan).1)
                    .fold(0.5, f64::max);
                let still = crate::teb::Band {
                    poses: vec![state.pose, state.pose],
                    dts: vec![horizon],
                };
                let stay = dense_predicted_clearance(&still, &perceived, field.as_ref(), &fp, 0.05);
                let evade = order
                    .iter()
                    .copied()
                    .filter(|&k| limits_ok(&out.candidates[k].plan))
                    .map(|k| (k, head_clearance(&out.candidates[k].plan).0))
                    .max_by(|a, b| a.1.total_cmp(&b.1));
                let threat = stay < 0.99 * p.min_obstacle_dist;
                // The bands all head for the goal; when none gets away, a constant command
                // rolled out through the vehicle model may (backing off, turning away).
                let escape = threat.then(|| {
                    super::escape::escape_command(&state, horizon, kin, &lim, &perceived, field.as_ref(), &fp)
                });
                let c_band = evade.map_or(f64::NEG_INFINITY, |e| e.1);
                match (evade, escape) {
                    (_, Some((command, c))) if c > c_band && c > stay + 0.05 => {
                        escape_cmd = Some(command);
                        None
                    }
                    (Some((k, c)), _) if threat && c > stay + 0.05 => Some(k),
                    _ => None,
                }
            };
            let best = &out.candidates[follow.unwrap_or(out.selected)].plan;
            let snap_band = best.band.poses.iter().map(|q| [q.x, q.y, q.theta]).collect();
            let candidates = out
                .candidates
                .iter()
                .enumerate()
                .filter(|(k, _)| *k != out.selected)
                .map(|(_, c)| c.plan.band.poses.iter().map(|q| [q.x, q.y]).collect())
                .collect();
            let predictions = perceived
                .iter()
                .map(|o| (0..=5).map(|s| o.at(s as f64)).map(|q| [q.x, q.y]).collect())
                .collect();
            if let Some(k) = follow {
                let (v, w, _) = best.command(kin);
                cmd = (v, w);
                class = out.candidates[k].id as i64;
                in_stop = false;
                infeasible_since = None;
            } else {
                (cmd, class) = match escape_cmd {
                    Some(c) => (c, -2),
                    None => ((0.0, 0.0), -1),
                };
                if !in_stop {
                    safe_stops += 1;
                    in_stop = true;
                }
                // Shrink the horizon: plan for a while to the pose halfway along the band.
                let n = best.band.len();
                if p.shrink_horizon_backup && local_goal.is_none() && n >= 6 {
                    let mid = best.band.poses[n / 2];
                    if mid.pos().dist(state.pose.pos()) > 0.5 {
                        local_goal = Some((mid, t + p.shrink_horizon_min_duration));
                        backups += 1;
                    }
                }
                let since = *infeasible_since.get_or_insert(t);
                if t - since >= 5.0 && state.v.abs() < 1e-3 {
                    let why = match &best.status {
                        Status::Infeasible(r) => r.clone(),
                        Status::Ok => String::new(),
                    };
                    stop_reason = format!("no feasible band for 5 s, stopped at {t:.2} s: {why}");
                    break 'run;
                }
            }
            snaps.push(CycleSnap {
                t,
                band: snap_band,
                candidates,
                predictions,
                safe_stop: in_stop,
            });
            // Oscillation: no progress toward the goal over 10 s while moving on.
            progress.push((t, dxy));
            if let Some(&(t_old, d_old)) = progress.iter().rev().find(|(tp, _)| t - tp >= 10.0) {
                if d_old - dxy < 0.1 && t - t_old < 10.5 && !in_stop {
                    recoveries += 1;
                    hp.reset();
                    progress.clear();
                }
            }
        }
        let next = vehicle::step(&state, cmd, dt, kin, &lim);
        let acc = ((next.v - state.v) / dt).abs();
        let alpha = ((next.omega - state.omega) / dt).abs();
        let ex = |v: f64, l: f64| if l > 0.0 { (v / l - 1.0).max(0.0) } else { 0.0 };
        violation = violation
            .max(ex(next.v, p.max_vel_x))
            .max(ex(-next.v, p.max_vel_x_backwards))
            .max(ex(next.omega.abs(), p.max_vel_theta))
            .max(ex(acc, p.acc_lim_x))
            .max(ex(alpha, p.acc_lim_theta));
        path_len += next.pose.pos().dist(state.pose.pos());
        state = next;
        world::step(&mut truth, t, dt);
        i += 1;
        let c = record(
            &mut steps,
            i as f64 * dt,
            state,
            cmd,
            class,
            &truth,
            &fp,
            field.as_ref(),
        );
        min_clear = min_clear.min(c);
        if c <= 0.0 {
            collision = true;
            outcome = (
                "collision",
                format!("collision at {:.2} s (clearance {c:.3} m)", i as f64 * dt),
            );
            break 'run;
        }
    }
    if reached_at.is_none() && !collision {
        // A safe stop: bring the vehicle to rest within its limits, still checking clearance.
        if !in_stop {
            safe_stops += 1;
        }
        let mut n = 0;
        while (state.v.abs() > 1e-6 || state.omega.abs() > 1e-6) && n < 10_000 {
            state = vehicle::step(&state, (0.0, 0.0), dt, kin, &lim);
            world::step(&mut truth, i as f64 * dt, dt);
            i += 1;
            n += 1;
            let c = record(
                &mut steps,
                i as f64 * dt,
                state,
                (0.0, 0.0),
                -1,
                &truth,
                &fp,
                field.as_ref(),
            );
            min_clear = min_clear.min(c);
            if c <= 0.0 {
                collision = true;
                outcome = (
                    "collision",
                    format!("collision while stopping at {:.2} s", i as f64 * dt),
                );
                break;
            }
        }
        if !collision {
            outcome = ("safe_stop", stop_reason);
        }
    }
    ms.sort_by(f64::total_cmp);
    let metrics = Metrics {
        scenario: sc.name.clone(),
        outcome: outcome.0.into(),
        reason: outcome.1,
        reached_goal: reached_at.is_some(),
        collision,
        min_clearance_m: min_clear,
        time_to_goal_s: reached_at,
        path_length_m: path_len,
        cycles: ms.len(),
        cycle_ms: CycleMs {
            median: percentile(&ms, 0.5),
            p90: percentile(&ms, 0.9),
            p99: percentile(&ms, 0.99),
            max: ms.last().copied().unwrap_or(0.0),
        },
        deadline_misses,
        deadline_stops,
        limit_violation: violation,
        safe_stops,
        oscillation_recoveries: recoveries,
        shrink_horizon_backups: backups,
    };
    Ok(RunLog {
        metrics,
        steps,
        cycles: snaps,
        shapes,
    })
}

impl RunLog {
    /// The log as CSV: one row per simulation step (time, vehicle state, command, each
    /// obstacle's position, selected class).
    pub fn csv(&self) -> String {
        let n = self.shapes.len();
        let mut s = String::from("t,x,y,theta,v,omega,steer,cmd_v,cmd_omega,clearance");
        for k in 0..n {
            s += &format!(",obs{k}_x,obs{k}_y");
        }
        s += ",class\n";
        for r in &self.steps {
            s += &format!(
                "{:.3},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4}",
                r.t,
                r.state.pose.x,
                r.state.pose.y,
                r.state.pose.theta,
                r.state.v,
                r.state.omega,
                r.state.steer,
                r.cmd.0,
                r.cmd.1,
                r.clearance.min(1e6)
            );
            for o in &r.obstacles {
                s += &format!(",{:.4},{:.4}", o.x, o.y);
            }
            s += &format!(",{}\n", r.class);
        }
        s
    }
}
