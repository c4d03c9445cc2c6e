//! The flags `run`, `batch` and `optimize` share to change a scenario before it runs: teb
//! parameters from a YAML file, the perception, the time limit and the compute deadline.

use navband::scenario::file::Scenario;
use navband::scenario::overrides::Overrides;
use std::path::{Path, PathBuf};

/// teb parameters from a file over a scenario's.
#[derive(clap::Args, Debug, Default)]
pub struct ParamFlags {
    /// teb_local_planner parameter YAML applied over the scenario's parameters (its
    /// footprint_model over the scenario's footprint).
    #[arg(long, value_name = "TEB.yaml")]
    pub params: Option<PathBuf>,
    /// Accept names in --params that neither navband nor teb_local_planner has (with a warning)
    /// instead of refusing them.
    #[arg(long)]
    pub allow_unknown: bool,
}

/// Closed-loop settings over a scenario's `[sim]`.
#[derive(clap::Args, Debug, Default)]
pub struct SimFlags {
    /// Override the perception: ground_truth, centroids (noisy centroids through the Kalman
    /// tracker) or costmap (a costmap scan through extraction and tracking).
    #[arg(long, value_parser = ["ground_truth", "centroids", "costmap"])]
    pub perception: Option<String>,
    /// Override the time limit (s).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub max_time: Option<f64>,
    /// Override the compute deadline per cycle (ms) (a long one makes runs reproducible on a
    /// loaded machine or under a profiler).
    #[arg(long, allow_hyphen_values = true)]
    pub deadline_ms: Option<f64>,
}

impl SimFlags {
    /// The overrides these flags (and a sensor `seed`) ask for.
    pub fn overrides(&self, seed: Option<u64>) -> anyhow::Result<Overrides> {
        let perception = match &self.perception {
            Some(p) => Some(p.parse().map_err(|e: String| anyhow::anyhow!("--perception: {e}"))?),
            None => None,
        };
        Ok(Overrides {
            perception,
            seed,
            max_time_s: self.max_time,
            deadline_ms: self.deadline_ms,
        })
    }
}

impl ParamFlags {
    /// Applies --params over `sc`, saying on stderr what navband does not use and which
    /// footprint it took when `announce`; returns the names not used.
    pub fn apply(&self, sc: &mut Scenario, announce: bool) -> anyhow::Result<Vec<String>> {
        let Some(f) = &self.params else {
            return Ok(Vec::new());
        };
        apply_teb_yaml(sc, f, self.allow_unknown, announce)
    }
}

fn apply_teb_yaml(sc: &mut Scenario, f: &Path, allow_unknown: bool, announce: bool) -> anyhow::Result<Vec<String>> {
    let text = navband::fsio::read_text(f)?;
    let applied = sc.apply_teb_yaml(&f.display().to_string(), &text, allow_unknown)?;
    if announce && !applied.ignored.is_empty() {
        eprintln!(
            "navband: {}: {} parameter(s) not used by navband: {}",
            f.display(),
            applied.ignored.len(),
            applied.ignored.join(", ")
        );
    }
    if let (true, Some(fp)) = (announce, &applied.footprint) {
        eprintln!(
            "navband: {}: footprint_model {} replaces the scenario's footprint",
            f.display(),
            serde_json::to_string(fp)?
        );
    }
    Ok(applied.ignored)
}
