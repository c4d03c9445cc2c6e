//! Checking and reading TEB parameters: every value against its domain (the error names the
//! parameter and where it came from), and a teb ROS parameter YAML (`TebLocalPlannerROS:`
//! namespace or top level) loaded as is — keys navband does not use
//! are reported, not dropped.

use super::params::TebParams;
use super::ros_names;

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
    /// A value of the wrong type or size for its parameter.
    #[error("{source_name}: parameter `{name}`: expected {expected}, found {found}")]
    Type {
        /// Where the parameters came from.
        source_name: String,
        /// The parameter.
        name: String,
        /// What it takes.
        expected: String,
        /// The value.
        found: String,
    },
    /// A name that is neither navband's nor teb_local_planner's.
    #[error("{source_name}: unknown parameter `{name}`{}; neither navband nor teb_local_planner has it (allow_unknown accepts it with a warning)", hint.as_ref().map(|h| format!(" (did you mean `{h}`?)")).unwrap_or_default())]
    Unknown {
        /// Where the parameters came from.
        source_name: String,
        /// The name.
        name: String,
        /// The closest known name, when close.
        hint: Option<String>,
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

/// The error for parameter `name` of `source_name`: `expected`, `found`.
fn invalid(source_name: &str, name: &'static str, expected: &'static str, found: f64) -> TebParamError {
    TebParamError::Invalid {
        source_name: source_name.into(),
        name,
        expected,
        found: crate::fsio::show(found),
    }
}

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

    /// The motion model these parameters describe, as teb reads them: car-like when
    /// min_turning_radius > 0 (m) (with wheelbase (m)), differential drive otherwise.
    pub fn kinematics(&self) -> crate::vehicle::Kinematics {
        if self.robot.min_turning_radius > 0.0 {
            crate::vehicle::Kinematics::CarLike {
                min_turning_radius: self.robot.min_turning_radius,
                wheelbase: self.robot.wheelbase,
            }
        } else {
            crate::vehicle::Kinematics::DiffDrive
        }
    }

    /// Every number finite; every weight (`weight_*`) and tolerance (`*_tolerance`) >= 0.
    fn validate_all_finite(&self, source_name: &str) -> Result<(), TebParamError> {
        let (Ok(now), Ok(base)) = (serde_json::to_value(self), serde_json::to_value(Self::default())) else {
            return Ok(());
        };
        let (Some(now), Some(base)) = (now.as_object(), base.as_object()) else {
            return Ok(());
        };
        for (name, v) in now {
            let number = base.get(name).is_some_and(serde_json::Value::is_number);
            // serde_json writes NaN and infinities as null.
            let bad = if number && v.is_null() {
                Some("a finite number")
            } else if (name.starts_with("weight_") || name.ends_with("_tolerance"))
                && v.as_f64().is_some_and(|x| x < 0.0)
            {
                Some("a finite number >= 0")
            } else {
                None
            };
            if let Some(expected) = bad {
                return Err(TebParamError::Type {
                    source_name: source_name.into(),
                    name: name.clone(),
                    expected: expected.into(),
                    found: if v.is_null() {
                        "NaN or an infinity".into()
                    } else {
                        v.to_string()
                    },
                });
            }
        }
        Ok(())
    }

    /// The checks of [`TebParams::validate`] against plausible physical ranges and the size limits.
    fn validate_ranges(&self, source_name: &str) -> Result<(), TebParamError> {
        let bad = |name, expected, found: f64| Err(invalid(source_name, name, expected, found));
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
        if self.trajectory.max_samples > crate::limits::Limit::BandPoses.get_usize() {
            return bad(
                "max_samples",
                "at most the band-poses limit (10000 unless raised with --limit band-poses=N)",
                self.trajectory.max_samples as f64,
            );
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
        let bad = |name, expected, found: f64| Err(invalid(source_name, name, expected, found));
        let pos = |v: f64| v.is_finite() && v > 0.0;
        let nonneg = |v: f64| v.is_finite() && v >= 0.0;
        for (name, v) in [
            ("dt_ref", self.trajectory.dt_ref),
            (
                "max_global_plan_lookahead_dist",
                self.trajectory.max_global_plan_lookahead_dist,
            ),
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
        self.validate_all_finite(source_name)?;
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
    /// level) over `self`; returns the teb names that navband does not use. A name that is
    /// neither navband's nor teb's is an error naming the closest known one.
    pub fn merge_yaml(&mut self, source_name: &str, text: &str) -> Result<Vec<String>, TebParamError> {
        let map = Self::yaml_entries(source_name, text)?;
        self.merge_map(source_name, map)
    }

    /// The names navband reads as parameters (teb's flat names and navband's own), sorted.
    pub fn names() -> Vec<String> {
        let mut v: Vec<String> = serde_json::to_value(Self::default())
            .ok()
            .and_then(|v| v.as_object().map(|o| o.keys().cloned().collect()))
            .unwrap_or_default();
        v.sort();
        v
    }

    /// The error for `name` when it is neither navband's nor teb's (None when it is either).
    pub fn check_name(source_name: &str, name: &str, known: &[String]) -> Option<TebParamError> {
        if known.iter().any(|k| k == name) || name == "footprint_model" || ros_names::IGNORED.contains(&name) {
            return None;
        }
        let candidates = known
            .iter()
            .map(String::as_str)
            .chain(ros_names::IGNORED.iter().copied());
        let hint = ros_names::suggestion(name, candidates).map(str::to_string);
        Some(TebParamError::Unknown {
            source_name: source_name.into(),
            name: name.into(),
            hint,
        })
    }

    /// The footprint a teb YAML's `footprint_model` describes (teb's types `point`, `circular`,
    /// `two_circles`, `line`, `polygon` with their fields, in m), checked; None without one.
    pub fn footprint_model(
        source_name: &str,
        map: &serde_json::Map<String, serde_json::Value>,
    ) -> Result<Option<crate::vehicle::Footprint>, TebParamError> {
        let Some(v) = map.get("footprint_model") else {
            return Ok(None);
        };
        let invalid = |found: String| TebParamError::Invalid {
            source_name: source_name.into(),
            name: "footprint_model",
            expected: "a teb footprint model: type point, circular (radius), two_circles (front_offset, \
                       front_radius, rear_offset, rear_radius), line (line_start, line_end) or polygon \
                       (vertices), in m",
            found,
        };
        // teb's `is_footprint_dynamic` and the like sit beside the model, not in it.
        let fp: crate::vehicle::Footprint = serde_json::from_value(v.clone()).map_err(|e| invalid(e.to_string()))?;
        fp.check().map_err(|(_, expected)| invalid(expected.to_string()))?;
        Ok(Some(fp))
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
    /// returns the teb names that navband does not use, sorted (`footprint_model` is not among
    /// them: [`TebParams::footprint_model`] reads it). A name that is neither navband's nor teb's
    /// is an error. `self` is unchanged on error.
    pub fn merge_map(
        &mut self,
        source_name: &str,
        map: serde_json::Map<String, serde_json::Value>,
    ) -> Result<Vec<String>, TebParamError> {
        self.merge_map_with(source_name, map, false)
    }

    /// [`TebParams::merge_map`]; with `allow_unknown`, names that are neither navband's nor
    /// teb's are returned among the ignored ones instead of being an error.
    pub fn merge_map_with(
        &mut self,
        source_name: &str,
        map: serde_json::Map<String, serde_json::Value>,
        allow_unknown: bool,
    ) -> Result<Vec<String>, TebParamError> {
        let err = |msg: String| TebParamError::Yaml {
            source_name: source_name.into(),
            msg,
        };
        if let Some((name, found, expected)) = crate::fsio::first_bad_entry::<TebParams>(&map) {
            return Err(TebParamError::Type {
                source_name: source_name.into(),
                name,
                expected,
                found,
            });
        }
        let mut current = serde_json::to_value(&*self).map_err(|e| err(e.to_string()))?;
        let known = current
            .as_object()
            .map(|o| o.keys().cloned().collect::<Vec<_>>())
            .unwrap_or_default();
        let mut unknown = Vec::new();
        for (k, v) in map {
            if known.contains(&k) {
                current[&k] = v;
            } else if k == "footprint_model" {
                continue;
            } else if let Some(e) = Self::check_name(source_name, &k, &known) {
                if !allow_unknown {
                    return Err(e);
                }
                unknown.push(k);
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
