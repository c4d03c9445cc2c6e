//! The paper's motion-planning experiments (its Table 2 and Fig. 5): the static,
//! constant-velocity and constant-acceleration scenarios (and all three obstacles together, and
//! teb's test_optim set-up) planned with the homotopy-class planner, warm-started over a number
//! of cycles from the fixed start; a table beside the paper's figures and Fig. 5-style figures.

use crate::homotopy::HomotopyPlanner;
use crate::scenario::file::Scenario;
use crate::stats::percentile;
use crate::teb::{run_cycles, LocalPlan};
use serde::Serialize;

/// The built-in scenario files: (file name, text).
pub const SCENARIOS: [(&str, &str); 5] = [
    ("paper-static.toml", include_str!("../../scenarios/paper-static.toml")),
    (
        "paper-constant-velocity.toml",
        include_str!("../../scenarios/paper-constant-velocity.toml"),
    ),
    (
        "paper-constant-acceleration.toml",
        include_str!("../../scenarios/paper-constant-acceleration.toml"),
    ),
    ("paper-all.toml", include_str!("../../scenarios/paper-all.toml")),
    ("test-optim.toml", include_str!("../../scenarios/test-optim.toml")),
];

/// The paper's Table 2 figures: (states, trajectory duration (s), cycle time (ms) on a 1.8 GHz
/// dual core) for the static, constant-velocity and constant-acceleration scenarios.
pub const PAPER: [(&str, usize, f64, f64); 3] = [
    ("paper-static", 81, 20.14, 14.91),
    ("paper-constant-velocity", 75, 19.22, 23.1),
    ("paper-constant-acceleration", 85, 21.12, 27.32),
];

/// One row of the table.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// Scenario name.
    pub scenario: String,
    /// Status of the selected band.
    pub status: String,
    /// Candidate classes in the last cycle.
    pub classes: usize,
    /// Poses ("states") of the selected band.
    pub states: usize,
    /// Its duration (s).
    pub duration_s: f64,
    /// Median cycle time (ms).
    pub cycle_ms_median: f64,
    /// 90th-percentile cycle time (ms).
    pub cycle_ms_p90: f64,
    /// Dense clearance over time from the predicted obstacles (m).
    pub min_predicted_clearance_m: f64,
    /// Largest relative limit excess.
    pub limit_violation: f64,
    /// The paper's states, duration (s) and cycle time (ms), where it gives them.
    pub paper: Option<(usize, f64, f64)>,
}

/// Runs one scenario for `cycles` warm-started cycles; the row and the last cycle's plan.
pub fn run_one(sc: &Scenario, cycles: usize) -> Result<(Row, LocalPlan), crate::teb::TebParamError> {
    let obstacles = sc.predicted_obstacles();
    let vias = sc.via_point_list();
    let req = sc.request(&obstacles, None, &vias);
    let mut planner = HomotopyPlanner::new(sc.planner.clone())?;
    let timed = run_cycles(&mut planner, &req, 0.0, cycles);
    let (out, mut ms) = (timed.last, timed.ms);
    ms.sort_by(f64::total_cmp);
    let q = |p: f64| percentile(&ms, p);
    let best = out.best();
    let row = Row {
        scenario: sc.name.clone(),
        status: best.status.as_str().into(),
        classes: out.classes(),
        states: best.band.len(),
        duration_s: best.band.duration(),
        cycle_ms_median: q(0.5),
        cycle_ms_p90: q(0.9),
        min_predicted_clearance_m: best.figures.min_predicted_clearance_m,
        limit_violation: best.figures.limit_violation,
        paper: PAPER.iter().find(|p| p.0 == sc.name).map(|&(_, s, d, c)| (s, d, c)),
    };
    Ok((row, out))
}

/// The table as Markdown.
pub fn markdown(rows: &[Row]) -> String {
    let mut s = String::from(
        "| scenario | status | classes | states (paper) | duration [s] (paper) | cycle median [ms] (paper) | predicted clearance [m] | limit violation |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for r in rows {
        let (ps, pd, pc) = match r.paper {
            Some((a, b, c)) => (a.to_string(), format!("{b:.2}"), format!("{c:.2}")),
            None => ("-".into(), "-".into(), "-".into()),
        };
        s += &format!(
            "| {} | {} | {} | {} ({ps}) | {:.2} ({pd}) | {:.2} ({pc}) | {:.3} | {:.4} |\n",
            r.scenario,
            r.status,
            r.classes,
            r.states,
            r.duration_s,
            r.cycle_ms_median,
            r.min_predicted_clearance_m,
            r.limit_violation
        );
    }
    s
}
