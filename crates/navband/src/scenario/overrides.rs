//! What a command line may change in a scenario before it runs: its perception, the sensor
//! seed, the time limit and the compute deadline, each checked and named by its flag.

use super::file::{PerceptionKind, Scenario, ScenarioError};
use std::path::Path;

/// Changes to a scenario's `[sim]` settings; None keeps the scenario's.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Overrides {
    /// sim.perception.
    pub perception: Option<PerceptionKind>,
    /// sim.seed (the sensor noise).
    pub seed: Option<u64>,
    /// sim.max_time_s (s).
    pub max_time_s: Option<f64>,
    /// sim.deadline_ms (ms).
    pub deadline_ms: Option<f64>,
}

/// A value a flag cannot take.
#[derive(Debug, thiserror::Error)]
pub enum OverrideError {
    /// The value alone is out of its domain.
    #[error("{flag}: expected {expected}, found {found}")]
    Value {
        /// The flag (`--max-time`).
        flag: &'static str,
        /// Its domain.
        expected: &'static str,
        /// The value.
        found: f64,
    },
    /// The scenario with the value is not valid (e.g. too many simulation steps).
    #[error("with the command-line overrides: {0}")]
    Scenario(#[from] ScenarioError),
}

impl Overrides {
    /// Applies the changes to `sc` (read from `path`) and checks the result; `sc` is unchanged on
    /// error.
    pub fn apply(&self, sc: &mut Scenario, path: &Path) -> Result<(), OverrideError> {
        let mut s = sc.clone();
        if let Some(p) = self.perception {
            s.sim.perception = p;
        }
        if let Some(seed) = self.seed {
            s.sim.seed = seed;
        }
        if let Some(t) = self.max_time_s {
            if !(t.is_finite() && t > 0.0 && t <= 1e5) {
                return Err(OverrideError::Value {
                    flag: "--max-time",
                    expected: "a time above 0 and at most 1e5 s",
                    found: t,
                });
            }
            s.sim.max_time_s = t;
        }
        if let Some(d) = self.deadline_ms {
            if !(d.is_finite() && d > 0.0) {
                return Err(OverrideError::Value {
                    flag: "--deadline-ms",
                    expected: "a positive number of milliseconds",
                    found: d,
                });
            }
            s.sim.deadline_ms = d;
        }
        s.validate(path)?;
        *sc = s;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_apply_checked_and_leave_the_scenario_alone_on_error() {
        let path = Path::new("x.toml");
        let mut sc = Scenario::parse(path, "name = \"x\"\nstart = [0.0, 0.0, 0.0]\ngoal = [1.0, 0.0, 0.0]\n").unwrap();
        let o = Overrides {
            perception: Some(PerceptionKind::Centroids),
            seed: Some(7),
            max_time_s: Some(12.0),
            deadline_ms: Some(1e6),
        };
        o.apply(&mut sc, path).unwrap();
        assert_eq!(
            (sc.sim.perception, sc.sim.seed, sc.sim.max_time_s, sc.sim.deadline_ms),
            (PerceptionKind::Centroids, 7, 12.0, 1e6)
        );
        let before = sc.clone();
        let e = Overrides {
            max_time_s: Some(-1.0),
            ..Overrides::default()
        }
        .apply(&mut sc, path)
        .unwrap_err();
        assert!(e.to_string().contains("--max-time"), "{e}");
        assert_eq!(sc, before);
    }
}
