//! Batch runs: many scenarios closed-loop in parallel (rayon, `jobs` threads), each run
//! independent, results in input order; a summary and the scenarios that failed.

use super::log::Metrics;
use super::outcome::Outcome;
use super::run::run;
use crate::fsio::{self, WriteError};
use crate::limits::Limit;
use crate::map::Costmap;
use crate::scenario::file::Scenario;
use crate::scenario::file::ScenarioError;
use rayon::prelude::*;
use serde::Serialize;
use std::path::{Path, PathBuf};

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
    /// Cycles over all runs whose planning ran past the deadline.
    pub deadline_misses: usize,
    /// Cycles over all runs in which the deadline cut an optimisation short.
    pub deadline_stops: usize,
    /// Runs with at least one deadline stop: their figures depend on the machine's load.
    pub runs_cut_by_deadline: usize,
    /// Names of the runs that did not reach the goal or collided.
    pub failed_seeds: Vec<String>,
}

impl Summary {
    /// The failed runs' names, comma-separated, or "none".
    pub fn failed_list(&self) -> String {
        if self.failed_seeds.is_empty() {
            "none".to_string()
        } else {
            self.failed_seeds.join(", ")
        }
    }
}

/// A scenario and its map, ready to run.
pub type Job = (Scenario, Option<Costmap>);

/// Why a batch could not be set up or its results not written.
#[derive(Debug, thiserror::Error)]
pub enum BatchError {
    /// The folder of scenarios could not be listed.
    #[error("{}: cannot read the folder: {source}", path.display())]
    Folder {
        /// The folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A scenario file is unusable.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// An output file could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// A compute deadline override outside its domain.
    #[error("deadline_ms: expected a positive number of milliseconds, found {0}")]
    Deadline(f64),
    /// More runs or worker threads than a batch takes.
    #[error("expected at most {} {what}, found {found} ({})", limit.get(), limit.hint())]
    TooMany {
        /// What is counted (runs, worker threads).
        what: &'static str,
        /// The request.
        found: u64,
        /// The limit.
        limit: crate::limits::Limit,
    },
    /// A scenario could not be written back as TOML.
    #[error("{name}: cannot write the scenario as TOML: {msg}")]
    Toml {
        /// The scenario.
        name: String,
        /// The serialiser's message.
        msg: String,
    },
}

/// The scenario files of `dir` that a batch runs: every `*.toml`, sorted by name, except the
/// filter-experiment files (kf-*.toml: no `goal`, a `[motion]` table). A file that is not valid
/// TOML is kept, so that loading it reports the error.
pub fn scenario_files(dir: &Path) -> Result<Vec<PathBuf>, BatchError> {
    let entries = std::fs::read_dir(dir).map_err(|source| BatchError::Folder {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    let mut out = Vec::new();
    for f in files {
        let text = fsio::read_text(&f).map_err(ScenarioError::from)?;
        let experiment = text
            .parse::<toml::Table>()
            .is_ok_and(|t| !t.contains_key("goal") && t.contains_key("motion"));
        if !experiment {
            out.push(f);
        }
    }
    Ok(out)
}

/// Every scenario of [`scenario_files`] with its map.
pub fn load_dir(dir: &Path) -> Result<Vec<Job>, BatchError> {
    let mut jobs = Vec::new();
    for f in scenario_files(dir)? {
        let sc = Scenario::load(&f)?;
        let cm = sc.costmap(&f)?;
        jobs.push((sc, cm));
    }
    Ok(jobs)
}

/// `n` seeded random scenarios (`sim::random::scenario(seed, i)`, i = 0 .. n), without maps.
pub fn random_jobs(seed: u64, n: u64) -> Result<Vec<Job>, BatchError> {
    generated_jobs(super::random::Generator::Mixed, seed, n)
}

/// `n` seeded random scenarios of `generator` (i = 0 .. n), without maps.
pub fn generated_jobs(generator: super::random::Generator, seed: u64, n: u64) -> Result<Vec<Job>, BatchError> {
    if n > Limit::Runs.get() {
        return Err(BatchError::TooMany {
            what: "runs",
            found: n,
            limit: Limit::Runs,
        });
    }
    Ok((0..n).map(|i| (generator.scenario(seed, i), None)).collect())
}

/// Checks a worker-thread count (0: one per core) against [`Limit::Threads`].
pub fn check_threads(threads: usize) -> Result<usize, BatchError> {
    if threads as u64 > Limit::Threads.get() {
        return Err(BatchError::TooMany {
            what: "worker threads",
            found: threads as u64,
            limit: Limit::Threads,
        });
    }
    Ok(threads)
}

/// Sets every job's compute deadline per cycle (ms); a long one makes runs reproducible on a
/// loaded machine.
pub fn set_deadline(jobs: &mut [Job], ms: f64) -> Result<(), BatchError> {
    if !(ms.is_finite() && ms > 0.0) {
        return Err(BatchError::Deadline(ms));
    }
    for (sc, _) in jobs {
        sc.sim.deadline_ms = ms;
    }
    Ok(())
}

/// Applies `o` to every scenario (named by its name in errors); unchanged on error.
pub fn apply_overrides(
    jobs: &mut [Job],
    o: &crate::scenario::overrides::Overrides,
) -> Result<(), crate::scenario::overrides::OverrideError> {
    let mut changed: Vec<Scenario> = Vec::with_capacity(jobs.len());
    for (sc, _) in jobs.iter() {
        let mut s = sc.clone();
        o.apply(&mut s, std::path::Path::new(&sc.name))?;
        changed.push(s);
    }
    for ((sc, _), s) in jobs.iter_mut().zip(changed) {
        *sc = s;
    }
    Ok(())
}

/// Sets every scenario's perception to `kind`.
pub fn set_perception(jobs: &mut [Job], kind: crate::scenario::file::PerceptionKind) {
    for (sc, _) in jobs {
        sc.sim.perception = kind;
    }
}

/// Whether a run counts as failed: the goal not reached, or a collision.
pub fn is_failure(m: &Metrics) -> bool {
    !m.reached_goal || m.collision
}

/// The names of the failed runs, in run order.
pub(crate) fn failed_names(metrics: &[Metrics]) -> Vec<String> {
    metrics
        .iter()
        .filter(|m| is_failure(m))
        .map(|m| m.scenario.clone())
        .collect()
}

/// The largest per-run 99th-percentile planning time (ms).
pub(crate) fn worst_cycle_p99_ms(metrics: &[Metrics]) -> f64 {
    metrics.iter().map(|m| m.cycle_ms.p99).fold(0.0, f64::max)
}

/// Writes a batch's files into `out`: `summary.json`, `runs.json`, each failing scenario as
/// `failed/NAME.toml` (replayable with `navband run`, its outcome in the first line) and, with
/// `keep_all`, every scenario as `scenarios/NAME.toml`. Each file is written whole or not at all.
pub fn write_outputs(out: &Path, jobs: &[Job], metrics: &[Metrics], keep_all: bool) -> Result<(), BatchError> {
    fsio::create_dir(&out.join("failed"))?;
    fsio::write_json(&out.join("summary.json"), &summarize(metrics))?;
    fsio::write_json(&out.join("runs.json"), &metrics)?;
    if keep_all {
        fsio::create_dir(&out.join("scenarios"))?;
    }
    for ((sc, _), m) in jobs.iter().zip(metrics) {
        for (keep, sub) in [(is_failure(m), "failed"), (keep_all, "scenarios")] {
            if !keep {
                continue;
            }
            let body = toml::to_string(sc).map_err(|e| BatchError::Toml {
                name: sc.name.clone(),
                msg: e.to_string(),
            })?;
            let load = m
                .load_warning(sc.sim.deadline_ms)
                .map(|w| format!("# {w}\n"))
                .unwrap_or_default();
            let text = format!("# {}: {} — {}\n{load}{body}", sc.name, m.outcome, m.reason);
            let file = out.join(sub).join(format!("{}.toml", fsio::safe_file_name(&sc.name)));
            fsio::write_file(&file, text.as_bytes())?;
        }
    }
    Ok(())
}

/// Runs every job on a pool of `jobs` threads (0: rayon's default); `tick` is called after
/// each run. A scenario the simulator rejects counts as failed with its error as the reason.
/// The runs are the parallel unit: each run optimises its candidates in turn
/// (enable_multithreading off), since a planning cycle that waited on the pool could pick up
/// another whole run meanwhile and miss its deadline; the results do not depend on it.
pub fn run_all(jobs: &[Job], threads: usize, tick: &(dyn Fn() + Sync)) -> Vec<Metrics> {
    run_all_paths(jobs, threads, 0.0, tick)
        .into_iter()
        .map(|(m, _)| m)
        .collect()
}

/// [`run_all`], keeping each run's driven path (m) sampled every `every_s` (s; the last pose
/// too); 0: no path.
pub fn run_all_paths(
    jobs: &[Job],
    threads: usize,
    every_s: f64,
    tick: &(dyn Fn() + Sync),
) -> Vec<(Metrics, Vec<[f64; 2]>)> {
    let work = || {
        jobs.par_iter()
            .map(|(sc, cm)| {
                let mut sc = sc.clone();
                sc.planner.homotopy.enable_multithreading = false;
                let out = match run(&sc, cm.as_ref()) {
                    Ok(log) => {
                        let path = if every_s > 0.0 {
                            sampled_path(&log, every_s)
                        } else {
                            Vec::new()
                        };
                        (log.metrics, path)
                    }
                    Err(e) => (failed(&sc, &e.to_string()), Vec::new()),
                };
                tick();
                out
            })
            .collect()
    };
    in_pool(threads, jobs.len(), work)
}

/// Runs `work` on a pool of `threads` threads (0: rayon's default), never more than `units`
/// independent pieces need nor [`Limit::Threads`]; on the caller's pool if one cannot be made.
pub fn in_pool<R: Send>(threads: usize, units: usize, work: impl FnOnce() -> R + Send) -> R {
    // More threads than pieces would only idle.
    let threads = threads.min(units.max(1)).min(Limit::Threads.get_usize());
    match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(pool) => pool.install(work),
        Err(_) => work(),
    }
}

/// The driven path of `log` every `every_s` (s), and its last pose (m).
fn sampled_path(log: &super::RunLog, every_s: f64) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    let mut next = 0.0;
    for r in &log.steps {
        if r.t + 1e-9 >= next {
            out.push([r.state.pose.x, r.state.pose.y]);
            next = r.t + every_s;
        }
    }
    if let Some(r) = log.steps.last() {
        if out.last() != Some(&[r.state.pose.x, r.state.pose.y]) {
            out.push([r.state.pose.x, r.state.pose.y]);
        }
    }
    out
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
        stall_resets: 0,
        standing_contacts: 0,
        close_s: 0.0,
    }
}

/// The summary of `metrics`.
pub fn summarize(metrics: &[Metrics]) -> Summary {
    Summary {
        runs: metrics.len(),
        reached_goal: metrics.iter().filter(|m| m.reached_goal).count(),
        collisions: metrics.iter().filter(|m| m.collision).count(),
        safe_stops: metrics.iter().filter(|m| m.outcome == Outcome::SafeStop).count(),
        cycle_ms_p99: worst_cycle_p99_ms(metrics),
        deadline_misses: metrics.iter().map(|m| m.deadline_misses).sum(),
        deadline_stops: metrics.iter().map(|m| m.deadline_stops).sum(),
        runs_cut_by_deadline: metrics.iter().filter(|m| m.deadline_stops > 0).count(),
        failed_seeds: failed_names(metrics),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_runs_its_scenarios_not_the_filter_experiments() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
        let files = scenario_files(&dir).unwrap();
        let names: Vec<String> = files
            .iter()
            .filter_map(|f| f.file_stem().map(|s| s.to_string_lossy().into_owned()))
            .collect();
        assert!(names.contains(&"paper-all".to_string()), "{names:?}");
        assert!(names.iter().all(|n| !n.starts_with("kf-")), "{names:?}");
        let mut sorted = names.clone();
        sorted.sort();
        assert_eq!(names, sorted);
    }

    #[test]
    fn metrics_read_back_from_their_json_with_nan_as_null() {
        let sc = super::super::random::scenario(1, 0);
        let m = failed(&sc, "rejected for the test");
        let text = serde_json::to_string(&vec![m.clone()]).unwrap();
        assert!(text.contains("\"min_clearance_m\":null"), "{text}");
        let back: Vec<Metrics> = serde_json::from_str(&text).unwrap();
        assert!(back[0].min_clearance_m.is_nan());
        assert_eq!(summarize(&back), summarize(&[m]));
        assert!(set_deadline(&mut [], f64::INFINITY).is_err());
    }

    #[test]
    fn hostile_names_are_written_inside_the_output_folder() {
        let out = std::env::temp_dir().join(format!("navband-hostile-{}", std::process::id()));
        let mut jobs = random_jobs(1, 3).unwrap();
        jobs[0].0.name = "../../../x".into();
        jobs[1].0.name = "/etc/passwd\u{7}".into();
        jobs[2].0.name = String::new();
        let metrics: Vec<Metrics> = jobs.iter().map(|(sc, _)| failed(sc, "for the test")).collect();
        write_outputs(&out, &jobs, &metrics, true).unwrap();
        let mut names: Vec<String> = std::fs::read_dir(out.join("failed"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["_._.._.._x.toml", "_etc_passwd_.toml", "unnamed.toml"]);
        assert!(!out.parent().unwrap().join("x.toml").exists());
        std::fs::remove_dir_all(&out).unwrap();
    }
}
