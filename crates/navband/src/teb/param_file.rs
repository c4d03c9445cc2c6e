//! Checking and reading TEB parameters: every value against its domain (the error names the
//! parameter and where it came from), and a teb ROS parameter YAML (`TebLocalPlannerROS:`
//! namespace or top level) loaded as is — keys navband does not use are reported, not dropped.

use super::params::TebParams;

/// A parameter problem, naming the parameter.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TebParamError {
    /// A value outside its domain.
    #[error("{source_name}: parameter `{name}`: expected {expected}, found {found}")]
    Invalid {
        /// Where the parameters came from.
        source_name: String,
        /// The parameter.
        name: &'static str,
        /// Its domain.
        expected: &'static str,
        /// The value.
        found: String,
    },
    /// The YAML could not be read.
    #[error("{source_name}: {msg}")]
    Yaml {
        /// Where the parameters came from.
        source_name: String,
        /// The parser's message.
        msg: String,
    },
}

/// The most poses a band may have (`max_samples`).
pub const MAX_SAMPLES: usize = 10_000;
/// The most inner or outer iterations per cycle (`no_inner_iterations`, `no_outer_iterations`).
pub const MAX_ITERATIONS: usize = 1000;

impl TebParams {
    /// The vehicle limits these parameters promise, for the motion model of `kin` (m/s, rad/s,
    /// m/s², rad/s²).
    pub fn limits(&self, kin: crate::vehicle::Kinematics) -> crate::vehicle::Limits {
        crate::vehicle::Limits::new(
            self.robot.max_vel_x,
            self.robot.max_vel_x_backwards,
            self.robot.max_vel_theta,
            (self.robot.acc_lim_x, self.robot.acc_lim_theta),
            kin,
        )
    }

    /// The checks of [`TebParams::validate`] against plausible physical ranges and the size limits.
    fn validate_ranges(&self, source_name: &str) -> Result<(), TebParamError> {
        let bad = |name, expected, found: f64| {
            Err(TebParamError::Invalid {
                source_name: source_name.into(),
                name,
                expected,
                found: crate::fsio::show(found),
            })
        };
        // Plausible physical ranges: outside them a band's intervals grow without bound (an
        // acceleration of 1e-300 m/s² makes every interval 1e150 s) and the work with them.
        for (name, v, lo, hi, expected) in [
            ("dt_ref", self.trajectory.dt_ref, 1e-3, 100.0, "0.001 to 100 (s)"),
            ("max_vel_x", self.robot.max_vel_x, 1e-3, 1e3, "0.001 to 1000 (m/s)"),
            (
                "max_vel_theta",
                self.robot.max_vel_theta,
                1e-3,
                1e3,
                "0.001 to 1000 (rad/s)",
            ),
            ("acc_lim_x", self.robot.acc_lim_x, 1e-3, 1e4, "0.001 to 10000 (m/s²)"),
            (
                "acc_lim_theta",
                self.robot.acc_lim_theta,
                1e-3,
                1e4,
                "0.001 to 10000 (rad/s²)",
            ),
        ] {
            if !(lo..=hi).contains(&v) {
                return bad(name, expected, v);
            }
        }
        if self.trajectory.max_samples > MAX_SAMPLES {
            return bad("max_samples", "at most 10000", self.trajectory.max_samples as f64);
        }
        for (name, v) in [
            ("no_inner_iterations", self.optim.no_inner_iterations),
            ("no_outer_iterations", self.optim.no_outer_iterations),
        ] {
            if v == 0 || v > MAX_ITERATIONS {
                return bad(name, "1 to 1000", v as f64);
            }
        }
        Ok(())
    }

    /// Checks every value; `source_name` names the origin in errors.
    pub fn validate(&self, source_name: &str) -> Result<(), TebParamError> {
        let bad = |name, expected, found: f64| {
            Err(TebParamError::Invalid {
                source_name: source_name.into(),
                name,
                expected,
                found: crate::fsio::show(found),
            })
        };
        let pos = |v: f64| v.is_finite() && v > 0.0;
        let nonneg = |v: f64| v.is_finite() && v >= 0.0;
        for (name, v) in [
            ("dt_ref", self.trajectory.dt_ref),
            ("max_vel_x", self.robot.max_vel_x),
            ("max_vel_theta", self.robot.max_vel_theta),
            ("acc_lim_x", self.robot.acc_lim_x),
            ("acc_lim_theta", self.robot.acc_lim_theta),
        ] {
            if !pos(v) {
                return bad(name, "a positive number", v);
            }
        }
        self.validate_ranges(source_name)?;
        for (name, v) in [
            ("dt_hysteresis", self.trajectory.dt_hysteresis),
            ("max_vel_x_backwards", self.robot.max_vel_x_backwards),
            ("min_turning_radius", self.robot.min_turning_radius),
            ("min_obstacle_dist", self.obstacles.min_obstacle_dist),
            ("inflation_dist", self.obstacles.inflation_dist),
            ("penalty_epsilon", self.optim.penalty_epsilon),
            ("trajectory_density_gain", self.navband.trajectory_density_gain),
            ("weight_optimaltime", self.optim.weight_optimaltime),
            ("weight_obstacle", self.optim.weight_obstacle),
            ("selection_obst_cost_scale", self.homotopy.selection_obst_cost_scale),
            ("switching_blocking_period", self.homotopy.switching_blocking_period),
            ("roadmap_graph_area_width", self.homotopy.roadmap_graph_area_width),
            ("obstacle_keypoint_offset", self.homotopy.obstacle_keypoint_offset),
        ] {
            if !nonneg(v) {
                return bad(name, "a finite number >= 0", v);
            }
        }
        for (name, v) in [
            ("selection_cost_hysteresis", self.homotopy.selection_cost_hysteresis),
            (
                "selection_prefer_initial_plan",
                self.homotopy.selection_prefer_initial_plan,
            ),
            (
                "roadmap_graph_area_length_scale",
                self.homotopy.roadmap_graph_area_length_scale,
            ),
            (
                "max_ratio_detours_duration_best_duration",
                self.homotopy.max_ratio_detours_duration_best_duration,
            ),
        ] {
            if !pos(v) {
                return bad(name, "a positive number", v);
            }
        }
        if self.homotopy.max_number_classes == 0 {
            return bad("max_number_classes", "at least 1", 0.0);
        }
        if self.navband.parked_replan_period == 0 {
            return bad("parked_replan_period", "at least 1", 0.0);
        }
        if self.trajectory.dt_hysteresis >= self.trajectory.dt_ref {
            return bad("dt_hysteresis", "less than dt_ref", self.trajectory.dt_hysteresis);
        }
        if self.trajectory.min_samples < 2 || self.trajectory.max_samples < self.trajectory.min_samples {
            return bad(
                "min_samples",
                "at least 2 and at most max_samples",
                self.trajectory.min_samples as f64,
            );
        }
        if self.optim.penalty_epsilon * 2.0 >= self.robot.max_vel_x.min(self.robot.max_vel_theta) {
            return bad(
                "penalty_epsilon",
                "below half of max_vel_x and max_vel_theta",
                self.optim.penalty_epsilon,
            );
        }
        Ok(())
    }

    /// Reads teb parameters from a ROS parameter YAML (under `TebLocalPlannerROS:` or at the top
    /// level) over `self`; returns the keys that navband does not use.
    pub fn merge_yaml(&mut self, source_name: &str, text: &str) -> Result<Vec<String>, TebParamError> {
        let map = Self::yaml_entries(source_name, text)?;
        self.merge_map(source_name, map)
    }

    /// The entries of a teb ROS parameter YAML (under `TebLocalPlannerROS:` or at the top level),
    /// unchecked: every key the file sets, with its value.
    pub fn yaml_entries(
        source_name: &str,
        text: &str,
    ) -> Result<serde_json::Map<String, serde_json::Value>, TebParamError> {
        let yaml_err = |msg: String| TebParamError::Yaml {
            source_name: source_name.into(),
            msg,
        };
        let doc: serde_json::Value = serde_saphyr::from_str(text).map_err(|e| yaml_err(e.to_string()))?;
        let map = match doc.get("TebLocalPlannerROS") {
            Some(inner) => inner.clone(),
            None => doc,
        };
        match map {
            serde_json::Value::Object(map) => Ok(map),
            _ => Err(yaml_err("expected a mapping of parameter names to values".into())),
        }
    }

    /// Sets the parameters named in `map` (teb's flat names) over `self` and checks the result;
    /// returns the names that navband does not use, sorted. `self` is unchanged on error.
    pub fn merge_map(
        &mut self,
        source_name: &str,
        map: serde_json::Map<String, serde_json::Value>,
    ) -> Result<Vec<String>, TebParamError> {
        let err = |msg: String| TebParamError::Yaml {
            source_name: source_name.into(),
            msg,
        };
        let mut current = serde_json::to_value(&*self).map_err(|e| err(e.to_string()))?;
        let known = current
            .as_object()
            .map(|o| o.keys().cloned().collect::<Vec<_>>())
            .unwrap_or_default();
        let mut unknown = Vec::new();
        for (k, v) in map {
            if known.contains(&k) {
                current[&k] = v;
            } else {
                unknown.push(k);
            }
        }
        let merged: TebParams =
            serde_json::from_value(current).map_err(|e| err(format!("bad parameter value: {e}")))?;
        merged.validate(source_name)?;
        *self = merged;
        unknown.sort();
        Ok(unknown)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ros_yaml_loads_and_reports_unknown_keys() {
        let mut p = TebParams::default();
        let unknown = p
            .merge_yaml(
                "teb.yaml",
                "TebLocalPlannerROS:\n  max_vel_x: 0.6\n  odom_topic: odom\n  dt_ref: 0.25\n  enable_homotopy_class_planning: true\n",
            )
            .unwrap();
        assert_eq!(p.robot.max_vel_x, 0.6);
        assert_eq!(p.trajectory.dt_ref, 0.25);
        assert_eq!(unknown, vec!["enable_homotopy_class_planning", "odom_topic"]);
        let e = TebParams::default()
            .merge_yaml("teb.yaml", "max_vel_x: -1\n")
            .unwrap_err();
        assert!(e.to_string().contains("max_vel_x"), "{e}");
        let e = TebParams::default()
            .merge_yaml("teb.yaml", "max_vel_x: fast\n")
            .unwrap_err();
        assert!(e.to_string().contains("teb.yaml"), "{e}");
    }
}
