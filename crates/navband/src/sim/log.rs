//! What a run leaves behind: its figures (`metrics.json`), a row per simulation step (`log.csv`)
//! and a snapshot per planning cycle (figures and the replay).

use super::outcome::{Outcome, RunStop};
use crate::geom::Vec2;
use crate::nav::Mode;
use crate::obstacle::Shape;
use crate::stats::Summary;
use crate::vehicle::VehicleState;
use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// The figures of a run (`metrics.json`). Every field but `cycle_ms` is a function of the
/// scenario alone — the same scenario gives the same values — as long as `deadline_stops` is 0
/// (cycle_ms is measured wall time; a deadline cuts work at a wall-clock instant).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Metrics {
    /// Scenario name.
    pub scenario: String,
    /// How the run ended.
    pub outcome: Outcome,
    /// Why, in words.
    pub reason: String,
    /// Why a run that did not reach the goal stopped, with the figures.
    pub stop: Option<RunStop>,
    /// Whether the goal was reached within tolerance.
    pub reached_goal: bool,
    /// Whether the footprint touched an obstacle or a wall.
    pub collision: bool,
    /// Smallest ground-truth clearance over the run (m).
    #[serde(deserialize_with = "crate::stats::nan_from_null")]
    pub min_clearance_m: f64,
    /// Time to the goal (s), when reached.
    pub time_to_goal_s: Option<f64>,
    /// Driven path length (m).
    pub path_length_m: f64,
    /// Planning cycles.
    pub cycles: usize,
    /// Planning time per cycle (ms; wall clock, not reproducible).
    pub cycle_ms: Summary,
    /// Cycles whose planning ran past sim.deadline_ms.
    pub deadline_misses: usize,
    /// Cycles in which the compute deadline cut an optimisation short (such a run depends on the
    /// machine's speed and is not reproducible).
    pub deadline_stops: usize,
    /// Largest relative excess of the driven speeds and accelerations over the planner's limits.
    pub limit_violation: f64,
    /// Times the vehicle entered a safe stop (no feasible band, an escape, or the end).
    pub safe_stops: usize,
    /// Times the oscillation recovery reset the candidates.
    pub oscillation_recoveries: usize,
    /// Times the shrink-horizon backup set a nearer goal.
    pub shrink_horizon_backups: usize,
    /// Times the navigator's stall reset made the local planner start afresh.
    #[serde(default)]
    pub stall_resets: usize,
    /// Contacts the vehicle was not at fault for (it stood still or gave way), which did not
    /// end the run (sim.count_contacts_not_at_fault).
    #[serde(default)]
    pub standing_contacts: usize,
    /// Time with ground-truth clearance below 0.5 m, e.g. inside a person's personal space (s).
    #[serde(default)]
    pub close_s: f64,
}

impl Metrics {
    /// A warning when the compute deadline (`deadline_ms`, ms) shaped this run: its cycles missed
    /// the deadline or were cut short by it, so its figures depend on the machine's load and a
    /// replay may differ. None when the run is a function of its scenario alone.
    pub fn load_warning(&self, deadline_ms: f64) -> Option<String> {
        (self.deadline_misses > 0 || self.deadline_stops > 0).then(|| {
            format!(
                "{} deadline misses and {} deadline stops at deadline_ms = {}: this run depends on the \
                 machine's load; replay it with a deadline that cannot bind (e.g. 1e9 ms) to get the \
                 run of the scenario alone",
                self.deadline_misses,
                self.deadline_stops,
                crate::fsio::show(deadline_ms)
            )
        })
    }
}

/// One simulation step of the log.
#[derive(Debug, Clone, PartialEq)]
pub struct StepRow {
    /// Time (s).
    pub t: f64,
    /// Vehicle state.
    pub state: VehicleState,
    /// Command (v (m/s), ω (rad/s)) in force.
    pub cmd: (f64, f64),
    /// True obstacle positions (m).
    pub obstacles: Vec<Vec2>,
    /// Whether each obstacle is in the scene (a recorded person outside their track is not).
    pub present: Vec<bool>,
    /// How the command in force was chosen.
    pub mode: Mode,
    /// Ground-truth clearance of the footprint (m).
    pub clearance: f64,
}

impl StepRow {
    /// The positions of the obstacles in the scene (m).
    pub fn present_obstacles(&self) -> impl Iterator<Item = Vec2> + '_ {
        self.obstacles
            .iter()
            .zip(&self.present)
            .filter(|(_, &here)| here)
            .map(|(o, _)| *o)
    }
}

/// What a planning cycle saw and chose, for figures and the replay.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleSnap {
    /// Time (s).
    pub t: f64,
    /// The followed (or else the selected) band's poses (x, y, θ).
    pub band: Vec<[f64; 3]>,
    /// The other candidates' positions.
    pub candidates: Vec<Vec<[f64; 2]>>,
    /// Perceived obstacles' predicted positions over the next 5 s (1 s apart).
    pub predictions: Vec<Vec<[f64; 2]>>,
    /// Whether the cycle commanded a safe stop (or an escape).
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
    /// Their labels from the scenario (empty when none).
    pub labels: Vec<String>,
    /// The planner's limits, drawn beside the driven figures.
    pub limits: RunLimits,
}

/// The planner limits a run was driven under (teb's names).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunLimits {
    /// max_vel_x (m/s).
    pub max_vel_x: f64,
    /// max_vel_x_backwards (m/s).
    pub max_vel_x_backwards: f64,
    /// max_vel_theta (rad/s).
    pub max_vel_theta: f64,
    /// acc_lim_x (m/s²).
    pub acc_lim_x: f64,
    /// min_obstacle_dist (m).
    pub min_obstacle_dist: f64,
    /// The goal: x (m), y (m), yaw (rad).
    pub goal: [f64; 3],
    /// xy_goal_tolerance (m).
    pub xy_goal_tolerance: f64,
}

impl RunLog {
    /// The log as CSV: one row per simulation step (time, vehicle state, command, each
    /// obstacle's position — empty while it is not in the scene —, the followed candidate's id — empty when none — and the mode).
    pub fn csv(&self) -> String {
        let n = self.shapes.len();
        let mut s = String::from("t,x,y,theta,v,omega,steer,cmd_v,cmd_omega,clearance");
        for k in 0..n {
            let _ = write!(s, ",obs{k}_x,obs{k}_y");
        }
        s += ",class,mode\n";
        for r in &self.steps {
            let _ = write!(
                s,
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
            for (o, &here) in r.obstacles.iter().zip(&r.present) {
                if here {
                    let _ = write!(s, ",{:.4},{:.4}", o.x, o.y);
                } else {
                    s += ",,";
                }
            }
            let class = r.mode.class().map_or(String::new(), |c| c.to_string());
            let _ = writeln!(s, ",{class},{}", r.mode.name());
        }
        s
    }
}
