//! Global planner parameters, with ROS global_planner's names and defaults — except
//! `use_dijkstra`, which defaults to false here: the paper's planner is A* (Algorithm 1).

use serde::{Deserialize, Serialize};

/// Parameters of [`super::GlobalPlanner`] (ROS global_planner names).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GlobalPlannerParams {
    /// Cost at or above which a cell may not be entered (253 = inscribed).
    pub lethal_cost: u8,
    /// Step cost of a free cell: the potential gained per cell of travel.
    pub neutral_cost: u8,
    /// Multiplier of a cell's cost in its step cost.
    pub cost_factor: f64,
    /// Dijkstra instead of A* (global_planner's default is true; navband's is false).
    pub use_dijkstra: bool,
    /// Quadratic potential interpolation instead of the simple sum.
    pub use_quadratic: bool,
    /// Grid-walk traceback instead of gradient descent.
    pub use_grid_path: bool,
    /// Whether unknown cells (255) may be planned through.
    pub allow_unknown: bool,
    /// When the goal is blocked or unreachable, plan to the nearest reachable cell this close (m).
    pub default_tolerance: f64,
    /// Heading assignment, global_planner's numbering 0..=6 (see [`super::OrientationMode`]).
    pub orientation_mode: i64,
    /// Look-ahead for the direction of travel (poses).
    pub orientation_window_size: usize,
    /// When the gradient traceback steps to the lowest neighbour instead (navband's own; see
    /// [`super::GradientFallback`]): `landing` (default) or `neighbourhood` (global_planner).
    pub gradient_fallback: super::GradientFallback,
    /// Treat the map's border cells as lethal; navband always does (only `true` is accepted).
    pub outline_map: bool,
}

impl Default for GlobalPlannerParams {
    fn default() -> Self {
        Self {
            lethal_cost: 253,
            neutral_cost: 50,
            cost_factor: 3.0,
            use_dijkstra: false,
            use_quadratic: true,
            use_grid_path: false,
            allow_unknown: true,
            default_tolerance: 0.0,
            orientation_mode: 0,
            orientation_window_size: 1,
            gradient_fallback: super::GradientFallback::Landing,
            outline_map: true,
        }
    }
}

/// A parameter outside its domain.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("parameter `{name}`: expected {expected}, found {found}")]
pub struct ParamError {
    /// The parameter's name.
    pub name: &'static str,
    /// Its domain.
    pub expected: &'static str,
    /// The rejected value.
    pub found: String,
}

impl GlobalPlannerParams {
    /// Checks every value against its domain.
    pub fn validate(&self) -> Result<(), ParamError> {
        let err = |name, expected, found: String| Err(ParamError { name, expected, found });
        if !(1..=254).contains(&self.lethal_cost) {
            return err("lethal_cost", "1..=254", self.lethal_cost.to_string());
        }
        if self.neutral_cost == 0 || self.neutral_cost >= self.lethal_cost {
            return err("neutral_cost", "1..lethal_cost", self.neutral_cost.to_string());
        }
        if !(self.cost_factor.is_finite() && self.cost_factor >= 0.0) {
            return err("cost_factor", "a finite number >= 0", self.cost_factor.to_string());
        }
        if !(self.default_tolerance.is_finite() && self.default_tolerance >= 0.0) {
            return err(
                "default_tolerance",
                "a finite number >= 0 [m]",
                self.default_tolerance.to_string(),
            );
        }
        if !self.outline_map {
            return err("outline_map", "true (navband always outlines the map)", "false".into());
        }
        if !(0..=6).contains(&self.orientation_mode) {
            return err("orientation_mode", "0..=6", self.orientation_mode.to_string());
        }
        Ok(())
    }

    /// Step cost of entering a cell of each cost byte, as global_planner computes it:
    /// `min(cost · cost_factor + neutral_cost, lethal_cost - 1)` below `lethal_cost - 1`,
    /// `lethal_cost` at `lethal_cost - 1`, infinite (not enterable) at or above `lethal_cost`,
    /// and for unknown cells the capped formula when `allow_unknown`, else infinite.
    pub fn step_cost_table(&self) -> [f32; 256] {
        let lethal = self.lethal_cost as f64;
        let formula = |c: f64| (c * self.cost_factor + self.neutral_cost as f64).min(lethal - 1.0) as f32;
        let mut t = [f32::INFINITY; 256];
        for (c, v) in t.iter_mut().enumerate() {
            let cf = c as f64;
            *v = if c == 255 {
                if self.allow_unknown {
                    formula(cf)
                } else {
                    f32::INFINITY
                }
            } else if cf >= lethal {
                f32::INFINITY
            } else if cf < lethal - 1.0 {
                formula(cf)
            } else {
                lethal as f32
            };
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_costs_follow_global_planner() {
        let p = GlobalPlannerParams::default();
        let t = p.step_cost_table();
        assert_eq!(t[0], 50.0);
        assert_eq!(t[10], 80.0);
        assert_eq!(t[100], 252.0);
        assert_eq!(t[252], 253.0);
        assert!(t[253].is_infinite() && t[254].is_infinite());
        assert_eq!(t[255], 252.0);
        let q = GlobalPlannerParams {
            allow_unknown: false,
            ..p
        };
        assert!(q.step_cost_table()[255].is_infinite());
    }

    #[test]
    fn invalid_values_are_named() {
        let p = GlobalPlannerParams {
            cost_factor: f64::NAN,
            ..Default::default()
        };
        assert_eq!(p.validate().unwrap_err().name, "cost_factor");
    }
}

/// Why a parameter file could not be used.
#[derive(Debug, thiserror::Error)]
pub enum ParamFileError {
    /// The YAML is malformed, has an unknown key or a value of the wrong type.
    #[error("{path}: {msg}")]
    Yaml {
        /// The file.
        path: std::path::PathBuf,
        /// The parser's message (names the key, line and column).
        msg: String,
    },
    /// A value is outside its domain.
    #[error("{path}: {source}")]
    Invalid {
        /// The file.
        path: std::path::PathBuf,
        /// Which parameter and why.
        source: ParamError,
    },
}

#[derive(Deserialize)]
struct Namespaced {
    #[serde(rename = "GlobalPlanner")]
    inner: GlobalPlannerParams,
}

impl GlobalPlannerParams {
    /// Reads global_planner parameters from YAML, either at the top level or under a
    /// `GlobalPlanner:` namespace as in a ROS parameter file; unknown keys are errors.
    pub fn from_yaml(path: &std::path::Path, text: &str) -> Result<Self, ParamFileError> {
        let yaml_err = |e: serde_saphyr::Error| ParamFileError::Yaml {
            path: path.to_path_buf(),
            msg: e.to_string(),
        };
        let namespaced = text.lines().any(|l| l.trim_start().starts_with("GlobalPlanner:"));
        // Each entry checked alone first, so that a wrong type or size names its key.
        if let Ok(doc) = serde_saphyr::from_str::<serde_json::Value>(text) {
            let inner = if namespaced {
                doc.get("GlobalPlanner")
            } else {
                Some(&doc)
            };
            if let Some(serde_json::Value::Object(map)) = inner {
                if let Some((name, found, expected)) = crate::fsio::first_bad_entry::<Self>(map) {
                    return Err(ParamFileError::Yaml {
                        path: path.to_path_buf(),
                        msg: format!("parameter `{name}`: expected {expected}, found {found}"),
                    });
                }
            }
        }
        let p = if namespaced {
            serde_saphyr::from_str::<Namespaced>(text).map_err(yaml_err)?.inner
        } else {
            serde_saphyr::from_str::<Self>(text).map_err(yaml_err)?
        };
        p.validate().map_err(|source| ParamFileError::Invalid {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(p)
    }
}

#[cfg(test)]
mod yaml_tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn reads_namespaced_ros_file_and_rejects_unknown_keys() {
        let p = GlobalPlannerParams::from_yaml(
            Path::new("gp.yaml"),
            "GlobalPlanner:\n  use_dijkstra: true\n  cost_factor: 0.55\n  neutral_cost: 66\n",
        )
        .unwrap();
        assert!(p.use_dijkstra);
        assert_eq!(p.neutral_cost, 66);
        let e = GlobalPlannerParams::from_yaml(Path::new("gp.yaml"), "use_dijkstr: true\n").unwrap_err();
        assert!(e.to_string().contains("use_dijkstr"), "{e}");
        let e = GlobalPlannerParams::from_yaml(Path::new("gp.yaml"), "cost_factor: -1\n").unwrap_err();
        assert!(e.to_string().contains("cost_factor"), "{e}");
    }
}
