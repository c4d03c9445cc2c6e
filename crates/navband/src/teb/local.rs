//! The role every local planner plays: given a request and the time, return candidate bands
//! and the one to follow. The single band ([`super::TebPlanner`]) and the homotopy-class planner
//! both implement [`LocalPlanner`]; the navigator, `navband optimize` and the paper's tables drive
//! either through it, and [`run_cycles`] is the one timed loop of warm-started cycles.

use super::params::TebParams;
use super::planner::{Plan, Request, TebPlanner};
pub use super::problem::Budget;
use std::time::Instant;

/// One candidate band of a cycle.
#[derive(Debug, Clone)]
pub struct Candidate {
    /// Stable id across cycles (its homotopy class while it lives).
    pub id: u64,
    /// Its plan.
    pub plan: Plan,
    /// Selection cost: duration (s) plus the weighted clearance shortfall, the initial-plan factor
    /// applied; a large constant added when infeasible.
    pub cost: f64,
    /// Whether it is the initial plan's candidate.
    pub initial: bool,
}

/// What a local planner returns for a cycle.
#[derive(Debug, Clone)]
pub struct LocalPlan {
    /// Index of the selected candidate in `candidates`.
    pub selected: usize,
    /// Every candidate optimised this cycle, the selected one included (never empty).
    pub candidates: Vec<Candidate>,
    /// Candidates held but not optimised this cycle (parked homotopy classes).
    pub parked: usize,
}

impl LocalPlan {
    /// The selected plan.
    pub fn best(&self) -> &Plan {
        &self.candidates[self.selected].plan
    }

    /// Number of classes the planner holds: the candidates and the parked ones.
    pub fn classes(&self) -> usize {
        self.candidates.len() + self.parked
    }

    /// Whether a compute deadline cut any candidate's optimisation short.
    pub fn deadline_hit(&self) -> bool {
        self.candidates.iter().any(|c| c.plan.stats.deadline_hit)
    }

    /// The candidates other than the selected one.
    pub fn alternatives(&self) -> impl Iterator<Item = &Candidate> {
        let s = self.selected;
        self.candidates
            .iter()
            .enumerate()
            .filter(move |(k, _)| *k != s)
            .map(|(_, c)| c)
    }
}

/// A local planner: warm-started from cycle to cycle, reset when its candidates must be dropped.
pub trait LocalPlanner: Send {
    /// Plans a cycle for `req` at time `now_s` (s; for switching_blocking_period).
    fn plan_cycle(&mut self, req: &Request, now_s: f64) -> LocalPlan;
    /// Forgets every warm-start band.
    fn reset(&mut self);
    /// The validated parameters in force.
    fn params(&self) -> &TebParams;
    /// Caps max_vel_x and max_vel_x_backwards at `limit` (m/s, finite and positive) from the
    /// next cycle on, or lifts the cap (None): the configured limits hold again.
    fn set_speed_limit(&mut self, limit: Option<f64>);
}

/// Penalty added to the selection cost of an infeasible candidate (s).
pub(crate) const INFEASIBLE_COST: f64 = 1e6;

impl LocalPlanner for TebPlanner {
    fn plan_cycle(&mut self, req: &Request, _now_s: f64) -> LocalPlan {
        let plan = self.plan(req);
        let cost = plan.band.duration()
            + if plan.status.infeasibility().is_some() {
                INFEASIBLE_COST
            } else {
                0.0
            };
        LocalPlan {
            selected: 0,
            candidates: vec![Candidate {
                id: 0,
                plan,
                cost,
                initial: true,
            }],
            parked: 0,
        }
    }

    fn reset(&mut self) {
        TebPlanner::reset(self);
    }

    fn params(&self) -> &TebParams {
        TebPlanner::params(self)
    }

    fn set_speed_limit(&mut self, limit: Option<f64>) {
        TebPlanner::set_speed_limit(self, limit);
    }
}

/// The last plan of a run of cycles and each cycle's wall time (ms).
#[derive(Debug, Clone)]
pub struct TimedCycles {
    /// The last cycle's plan.
    pub last: LocalPlan,
    /// Wall time of each cycle (ms), in order.
    pub ms: Vec<f64>,
}

/// Runs `cycles` (at least 1) warm-started cycles of `planner` on the same `req` at `now_s` (s),
/// timing each.
pub fn run_cycles<P: LocalPlanner + ?Sized>(planner: &mut P, req: &Request, now_s: f64, cycles: usize) -> TimedCycles {
    let mut ms = Vec::with_capacity(cycles.clamp(1, 4096));
    let mut timed = || {
        let t0 = Instant::now();
        let out = planner.plan_cycle(req, now_s);
        ms.push(t0.elapsed().as_secs_f64() * 1e3);
        out
    };
    let mut last = timed();
    for _ in 1..cycles {
        last = timed();
    }
    TimedCycles { last, ms }
}
