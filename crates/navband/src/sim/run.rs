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

use super::log::{CycleSnap, Metrics, RunLimits, RunLog};
use super::outcome::{Outcome, RunStop, SimError};
use super::perceive::Perceiver;
use super::plant::Plant;
use crate::map::Costmap;
use crate::nav::{Cycle, Mode, NavParams, NavStats, Navigator, StopReason};
use crate::obstacle::PredictedObstacle;
use crate::scenario::file::Scenario;
use crate::stats::Summary;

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
    run_observed(sc, costmap, &mut |_| {})
}

/// [`run`], telling `on_cycle` the simulated time (s) at every control cycle (progress).
pub fn run_observed(
    sc: &Scenario,
    costmap: Option<&Costmap>,
    on_cycle: &mut dyn FnMut(f64),
) -> Result<RunLog, SimError> {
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
    let mut perception = Perceiver::new(sim, &[start.pos(), goal.pos()], &plant.truth)?;
    let per_cycle = ((1.0 / sim.control_rate) / plant.dt).round().max(1.0) as usize;
    let ctrl_dt = per_cycle as f64 * plant.dt;
    let max_steps = (sim.max_time_s / plant.dt).ceil() as usize;
    plant.steps.reserve(max_steps.min(100_000));
    let (mut snaps, mut ms) = (Vec::new(), Vec::new());
    let mut cmd = (0.0, 0.0);
    let mut mode = Mode::SafeStop(StopReason::NoGoal);
    let (mut in_contact, mut standing_contacts) = (false, 0usize);
    let end = loop {
        let t = plant.i as f64 * plant.dt;
        if plant.i % per_cycle == 0 {
            on_cycle(t);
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
            if !sim.count_contacts_not_at_fault || plant.at_fault() {
                break End::Collision(plant.i as f64 * plant.dt, c);
            }
            // A new contact the vehicle is not at fault for is counted once; the run goes on.
            if !in_contact {
                standing_contacts += 1;
            }
        }
        in_contact = c <= 0.0;
    };
    let shapes = plant.truth.iter().map(|o| o.shape.clone()).collect();
    let mut metrics = finish(sc, &mut plant, end, mode, *nav.stats(), &ms);
    metrics.standing_contacts = standing_contacts;
    Ok(RunLog {
        metrics,
        steps: plant.steps,
        cycles: snaps,
        shapes,
        labels: sc
            .obstacles
            .iter()
            .map(|o| o.label.clone().unwrap_or_default())
            .collect(),
        limits: RunLimits {
            max_vel_x: p.robot.max_vel_x,
            max_vel_x_backwards: p.robot.max_vel_x_backwards,
            max_vel_theta: p.robot.max_vel_theta,
            acc_lim_x: p.robot.acc_lim_x,
            min_obstacle_dist: p.obstacles.min_obstacle_dist,
            goal: [goal.x, goal.y, goal.theta],
            xy_goal_tolerance: p.goal_tolerance.xy_goal_tolerance,
        },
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
            match plant.stop(resting, sc.sim.count_contacts_not_at_fault) {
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
        stall_resets: stats.stall_resets,
        standing_contacts: 0,
        close_s: plant.close_s,
    }
}
