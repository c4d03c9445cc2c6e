//! Batch runs: many scenarios closed-loop in parallel (rayon, `jobs` threads), each run
//! independent, results in input order; a summary and the scenarios that failed.

use super::log::Metrics;
use super::outcome::Outcome;
use super::run::run;
use crate::map::Costmap;
use crate::scenario::file::Scenario;
use rayon::prelude::*;
use serde::Serialize;

/// The summary of a batch. Every field but `cycle_ms_p99` is reproducible: the same scenarios
/// give the same values whatever `jobs` is.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Summary {
    /// Runs.
    pub runs: usize,
    /// Runs that reached the goal.
    pub reached_goal: usize,
    /// Runs with a collision.
    pub collisions: usize,
    /// Runs that ended in a safe stop (not at the goal, no collision).
    pub safe_stops: usize,
    /// Largest per-run 99th-percentile planning time (ms) (wall clock).
    pub cycle_ms_p99: f64,
    /// Names of the runs that did not reach the goal or collided.
    pub failed_seeds: Vec<String>,
}

/// A scenario and its map, ready to run.
pub type Job = (Scenario, Option<Costmap>);

/// Runs every job on a pool of `jobs` threads (0: rayon's default); `tick` is called after
/// each run. A scenario the simulator rejects counts as failed with its error as the reason.
/// The runs are the parallel unit: each run optimises its candidates in turn
/// (enable_multithreading off), since a planning cycle that waited on the pool could pick up
/// another whole run meanwhile and miss its deadline; the results do not depend on it.
pub fn run_all(jobs: &[Job], threads: usize, tick: &(dyn Fn() + Sync)) -> Vec<Metrics> {
    let work = || {
        jobs.par_iter()
            .map(|(sc, cm)| {
                let mut sc = sc.clone();
                sc.planner.homotopy.enable_multithreading = false;
                let m = match run(&sc, cm.as_ref()) {
                    Ok(log) => log.metrics,
                    Err(e) => failed(&sc, &e.to_string()),
                };
                tick();
                m
            })
            .collect()
    };
    match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(pool) => pool.install(work),
        Err(_) => work(),
    }
}

fn failed(sc: &Scenario, reason: &str) -> Metrics {
    Metrics {
        scenario: sc.name.clone(),
        outcome: Outcome::Rejected,
        stop: None,
        reason: reason.into(),
        reached_goal: false,
        collision: false,
        min_clearance_m: f64::NAN,
        time_to_goal_s: None,
        path_length_m: 0.0,
        cycles: 0,
        cycle_ms: Default::default(),
        deadline_misses: 0,
        deadline_stops: 0,
        limit_violation: 0.0,
        safe_stops: 0,
        oscillation_recoveries: 0,
        shrink_horizon_backups: 0,
    }
}

/// The summary of `metrics`.
pub fn summarize(metrics: &[Metrics]) -> Summary {
    Summary {
        runs: metrics.len(),
        reached_goal: metrics.iter().filter(|m| m.reached_goal).count(),
        collisions: metrics.iter().filter(|m| m.collision).count(),
        safe_stops: metrics.iter().filter(|m| m.outcome == Outcome::SafeStop).count(),
        cycle_ms_p99: metrics.iter().map(|m| m.cycle_ms.p99).fold(0.0, f64::max),
        failed_seeds: metrics
            .iter()
            .filter(|m| !m.reached_goal || m.collision)
            .map(|m| m.scenario.clone())
            .collect(),
    }
}
