//! Validation of a parsed scenario file: every field in its domain, the error naming the file
//! and the field (`obstacles[2].truth`, `sim.step_s`, `vehicle.plant_limits`, ...).

use super::file::{Scenario, ScenarioError, SimSpec, TruthMotion, VehicleSpec};
use crate::fsio::FileError;
use crate::limits::Limit;
use crate::obstacle::Shape;
use crate::vehicle::Kinematics;
use std::path::Path;

pub use crate::geom::MAX_COORDINATE_M;
/// Largest obstacle speed a scenario may give (m/s).
pub const MAX_OBSTACLE_SPEED_MPS: f64 = 1e3;
/// Largest obstacle acceleration a scenario may give (m/s²).
pub const MAX_OBSTACLE_ACCELERATION: f64 = 1e3;

impl Scenario {
    /// Checks every field; `path` names the file in errors.
    pub(super) fn validate(&self, path: &Path) -> Result<(), ScenarioError> {
        let s = self;
        let bad = |field: &str, expected: &str| bad(path, field, expected);
        let coords = format!("finite numbers within ±{MAX_COORDINATE_M:e} m");
        if !s.via_points.iter().all(|v| within(v, MAX_COORDINATE_M)) {
            return Err(bad("via_points", &format!("[x, y] pairs of {coords}")));
        }
        if !within(&s.start[..2], MAX_COORDINATE_M) || !s.start[2].is_finite() {
            return Err(bad(
                "start",
                &format!("[x, y, θ] with x, y {coords} and a finite θ (rad)"),
            ));
        }
        if !within(&s.goal[..2], MAX_COORDINATE_M) || !s.goal[2].is_finite() {
            return Err(bad(
                "goal",
                &format!("[x, y, θ] with x, y {coords} and a finite θ (rad)"),
            ));
        }
        if !within(&s.start_velocity, MAX_OBSTACLE_SPEED_MPS) {
            return Err(bad("start_velocity", "finite [v m/s, ω rad/s] within ±1e3"));
        }
        s.validate_obstacles(path)?;
        if s.costmap.is_some() && s.map.is_none() {
            return Err(bad(
                "costmap",
                "a `map` for it to apply to (costmap parameters without a map)",
            ));
        }
        if let Some(cm) = &s.costmap {
            cm.validate(path).map_err(|e| match e {
                crate::map::MapError::Field {
                    field, expected, found, ..
                } => bad(&format!("costmap.{field}"), &format!("{expected}, found {found}")),
                e => bad("costmap", &e.to_string()),
            })?;
        }
        s.sim.validate(path)?;
        s.vehicle.validate(path)?;
        s.planner.validate(&path.display().to_string()).map_err(|e| match e {
            crate::teb::TebParamError::Invalid {
                name, expected, found, ..
            } => bad(&format!("planner.{name}"), &format!("{expected}, found {found}")),
            crate::teb::TebParamError::Type {
                name, expected, found, ..
            } => bad(&format!("planner.{name}"), &format!("{expected}, found {found}")),
            e => bad("planner", &e.to_string()),
        })?;
        Ok(())
    }

    pub(super) fn validate_obstacles(&self, path: &Path) -> Result<(), ScenarioError> {
        let s = self;
        let bad = |field: &str, expected: &str| bad(path, field, expected);
        for (i, o) in s.obstacles.iter().enumerate() {
            if !within(&o.position, MAX_COORDINATE_M) {
                return Err(bad(
                    &format!("obstacles[{i}].position"),
                    &format!("finite [x, y] within ±{MAX_COORDINATE_M:e} m"),
                ));
            }
            if !o.velocity.is_none_or(|v| within(&v, MAX_OBSTACLE_SPEED_MPS)) {
                return Err(bad(
                    &format!("obstacles[{i}].velocity"),
                    &format!("finite [vx, vy] within ±{MAX_OBSTACLE_SPEED_MPS:e} m/s"),
                ));
            }
            if !o.acceleration.is_none_or(|v| within(&v, MAX_OBSTACLE_ACCELERATION)) {
                return Err(bad(
                    &format!("obstacles[{i}].acceleration"),
                    &format!("finite [ax, ay] within ±{MAX_OBSTACLE_ACCELERATION:e} m/s²"),
                ));
            }
            let extent_ok = match &o.shape {
                Shape::Point => true,
                Shape::Circle { radius } => radius.is_finite() && (0.0..=MAX_COORDINATE_M).contains(radius),
                Shape::Segment { a, b } => within(&[a.x, a.y, b.x, b.y], MAX_COORDINATE_M),
                Shape::Polygon { vertices } => {
                    !vertices.is_empty() && vertices.iter().all(|v| within(&[v.x, v.y], MAX_COORDINATE_M))
                }
            };
            if !extent_ok {
                return Err(bad(
                    &format!("obstacles[{i}].shape"),
                    &format!("a radius >= 0, or at least one vertex, of finite numbers within ±{MAX_COORDINATE_M:e} m"),
                ));
            }
        }
        for (i, o) in s.obstacles.iter().enumerate() {
            validate_truth(path, i, o)?;
        }
        Ok(())
    }

    /// Every walking obstacle keeps its shape clear of the walls of `field` along its whole walk
    /// (sampled every 0.02 m): an error naming the obstacle, the leg and the point otherwise.
    pub fn check_walks(&self, path: &Path, field: &crate::map::DistanceField) -> Result<(), ScenarioError> {
        for (i, o) in self.obstacles.iter().enumerate() {
            let Some(walk) = o.truth.as_ref().and_then(|t| t.walk_path(o.position)) else {
                continue;
            };
            let r = o.shape.extent();
            for (k, leg) in walk.windows(2).enumerate() {
                let n = (leg[0].dist(leg[1]) / 0.02).ceil().clamp(1.0, 1e5) as usize;
                for j in 0..=n {
                    let p = leg[0] + (leg[1] - leg[0]) * (j as f64 / n as f64);
                    let d = field.query(p).0;
                    if d < r {
                        let name = |m: usize| match m {
                            0 => "position".to_string(),
                            m if m <= walk_points(o) => format!("points[{}]", m - 1),
                            _ => "position (the loop's way back)".to_string(),
                        };
                        let (from, to) = (name(k), name(k + 1));
                        return Err(bad(
                            path,
                            &format!("obstacles[{i}].truth"),
                            &format!(
                                "a walk clear of the map's walls: the leg {from} -> {to} comes within {d:.3} m \
                                 of a wall at ({:.2}, {:.2}) m, less than the obstacle's radius {r:.3} m",
                                p.x, p.y
                            ),
                        ));
                    }
                }
            }
        }
        Ok(())
    }
}

/// Checks obstacle `i`'s ground-truth motion.
fn validate_truth(path: &Path, i: usize, o: &super::file::ObstacleSpec) -> Result<(), ScenarioError> {
    let bad = |field: &str, expected: &str| bad(path, field, expected);
    match &o.truth {
        Some(TruthMotion::Bounce { min, max })
            if !(finite(min) && finite(max) && min[0] < max[0] && min[1] < max[1]) =>
        {
            return Err(bad(&format!("obstacles[{i}].truth"), "a box with min < max [m]"));
        }
        Some(TruthMotion::RandomVelocity {
            period,
            sigma,
            max_speed,
            ..
        }) if !(*period > 0.0 && sigma.is_finite() && *sigma >= 0.0 && *max_speed >= 0.0 && max_speed.is_finite()) => {
            return Err(bad(
                &format!("obstacles[{i}].truth"),
                "period > 0 [s], sigma >= 0 and max_speed >= 0 [m/s]",
            ));
        }
        Some(TruthMotion::Recorded { samples }) => {
            let field = format!("obstacles[{i}].truth.samples");
            let max = Limit::RecordedSamples;
            if samples.is_empty() || samples.len() > max.get_usize() {
                return Err(bad(
                    &field,
                    &format!("1 to {} samples [t, x, y] ({})", max.get(), max.hint()),
                ));
            }
            if !samples.iter().all(|s| within(s, 1e6)) {
                return Err(bad(&field, "finite [t s, x m, y m] within ±1e6"));
            }
            if let Some(k) = samples.windows(2).position(|w| !(w[1][0] > w[0][0])) {
                return Err(bad(
                    &format!("{field}[{}]", k + 1),
                    "a time after the previous sample's (s)",
                ));
            }
        }
        Some(TruthMotion::Walk {
            points, speed, start_s, ..
        }) => {
            let field = format!("obstacles[{i}].truth");
            if o.velocity.is_some() || o.acceleration.is_some() {
                return Err(bad(
                    &format!("obstacles[{i}]"),
                    "no velocity or acceleration beside a walk (the walk sets them)",
                ));
            }
            let max = Limit::WalkPoints;
            if points.is_empty() || points.len() > max.get_usize() {
                return Err(bad(
                    &format!("{field}.points"),
                    &format!("1 to {} waypoints [x, y] ({})", max.get(), max.hint()),
                ));
            }
            if let Some(k) = points.iter().position(|p| !within(p, MAX_COORDINATE_M)) {
                return Err(bad(
                    &format!("{field}.points[{k}]"),
                    &format!("finite [x, y] within ±{MAX_COORDINATE_M:e} m"),
                ));
            }
            if !(speed.is_finite() && *speed > 0.0 && *speed <= MAX_OBSTACLE_SPEED_MPS) {
                return Err(bad(
                    &format!("{field}.speed"),
                    &format!("a speed > 0 and at most {MAX_OBSTACLE_SPEED_MPS:e} [m/s], found {speed}"),
                ));
            }
            if !(start_s.is_finite() && (0.0..=1e6).contains(start_s)) {
                return Err(bad(
                    &format!("{field}.start_s"),
                    &format!("a time from 0 to 1e6 [s], found {start_s}"),
                ));
            }
        }
        _ => {}
    }
    Ok(())
}

/// The number of waypoints of an obstacle's walk (0 for other motions).
fn walk_points(o: &super::file::ObstacleSpec) -> usize {
    match &o.truth {
        Some(TruthMotion::Walk { points, .. }) => points.len(),
        _ => 0,
    }
}

/// The shortest simulation step (s).
pub const MIN_STEP_S: f64 = 1e-4;

/// Every entry of a scenario's `[planner]` table has its parameter's type, and every name is one navband uses: a misspelt name (with the
/// closest known one), a teb name navband ignores or `footprint_model` (the vehicle's footprint
/// is `[vehicle] footprint`) is an error naming the field.
pub(super) fn planner_entries(path: &Path, planner: &toml::Table) -> Result<(), ScenarioError> {
    let known = crate::teb::TebParams::names();
    if let Ok(serde_json::Value::Object(map)) = serde_json::to_value(planner) {
        if let Some((name, found, expected)) = crate::fsio::first_bad_entry::<crate::teb::TebParams>(&map) {
            return Err(bad(
                path,
                &format!("planner.{name}"),
                &format!("{expected}, found {found}"),
            ));
        }
    }
    for name in planner.keys() {
        if known.contains(name) {
            continue;
        }
        let field = format!("planner.{name}");
        let expected = if name == "footprint_model" {
            "no footprint_model here: the footprint is [vehicle] footprint (same types and fields)".to_string()
        } else if crate::teb::ros_names::IGNORED.contains(&name.as_str()) {
            "a parameter navband uses: this teb_local_planner parameter has no effect in navband".to_string()
        } else {
            match crate::teb::TebParams::check_name("", name, &known) {
                Some(crate::teb::TebParamError::Unknown { hint: Some(h), .. }) => {
                    format!("a navband or teb_local_planner parameter name (did you mean `{h}`?)")
                }
                _ => "a navband or teb_local_planner parameter name".to_string(),
            }
        };
        return Err(bad(path, &field, &expected));
    }
    Ok(())
}

/// The error for `field` of the scenario file at `path`.
pub(super) fn bad(path: &Path, field: &str, expected: &str) -> ScenarioError {
    ScenarioError::File(FileError::field(path, field, expected))
}

pub(super) fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Every value finite and within ±`limit`.
pub(super) fn within(v: &[f64], limit: f64) -> bool {
    v.iter().all(|x| x.is_finite() && x.abs() <= limit)
}

impl super::file::SocialForce {
    fn validate(&self, path: &Path) -> Result<(), ScenarioError> {
        let f = self;
        for (name, v, ok, expected) in [
            (
                "strength",
                f.strength,
                (0.0..=100.0).contains(&f.strength),
                "from 0 to 100 (m/s²)",
            ),
            (
                "range",
                f.range,
                f.range > 0.0 && f.range <= 10.0,
                "above 0 and at most 10 (m)",
            ),
            (
                "relaxation_s",
                f.relaxation_s,
                f.relaxation_s >= 0.01 && f.relaxation_s <= 100.0,
                "from 0.01 to 100 (s)",
            ),
            (
                "anisotropy",
                f.anisotropy,
                (0.0..=1.0).contains(&f.anisotropy),
                "from 0 to 1",
            ),
            (
                "max_speed",
                f.max_speed,
                f.max_speed > 0.0 && f.max_speed <= MAX_OBSTACLE_SPEED_MPS,
                "above 0 and at most 1000 (m/s)",
            ),
        ] {
            if !ok {
                return Err(bad(
                    path,
                    &format!("sim.social_force.{name}"),
                    &format!("{expected}, found {}", crate::fsio::show(v)),
                ));
            }
        }
        Ok(())
    }
}

impl SimSpec {
    pub(super) fn validate(&self, path: &Path) -> Result<(), ScenarioError> {
        let bad = |field: &str, expected: &str| bad(path, field, expected);
        let sim = self;
        for (name, v, ok, expected) in [
            (
                "sim.control_rate",
                sim.control_rate,
                sim.control_rate > 0.0 && sim.control_rate <= 1000.0,
                "a rate above 0 and at most 1000 (Hz)",
            ),
            (
                "sim.step_s",
                sim.step_s,
                sim.step_s >= MIN_STEP_S && sim.step_s <= 1.0 / sim.control_rate,
                "from 1e-4 to 1 / control_rate (s)",
            ),
            (
                "sim.max_time_s",
                sim.max_time_s,
                sim.max_time_s > 0.0 && sim.max_time_s <= 1e5,
                "above 0 and at most 1e5 (s)",
            ),
            (
                "sim.deadline_ms",
                sim.deadline_ms,
                sim.deadline_ms > 0.0 && sim.deadline_ms.is_finite(),
                "a finite number above 0 (ms)",
            ),
            (
                "sim.noise_std_m",
                sim.noise_std_m,
                sim.noise_std_m >= 0.0 && sim.noise_std_m.is_finite(),
                "a finite number >= 0 (m)",
            ),
            (
                "sim.dropout",
                sim.dropout,
                (0.0..1.0).contains(&sim.dropout),
                "a probability in [0, 1)",
            ),
            (
                "sim.global_rate",
                sim.global_rate,
                sim.global_rate >= 0.0 && sim.global_rate.is_finite(),
                "a finite number >= 0 (Hz; 0 plans once)",
            ),
            (
                "sim.prediction_margin_sigmas",
                sim.prediction_margin_sigmas,
                sim.prediction_margin_sigmas >= 0.0 && sim.prediction_margin_sigmas <= 10.0,
                "a number from 0 to 10",
            ),
        ] {
            if !ok {
                return Err(bad(name, &format!("{expected}, found {}", crate::fsio::show(v))));
            }
        }
        if let Some(f) = &sim.social_force {
            f.validate(path)?;
        }
        let steps = sim.max_time_s / sim.step_s;
        // The log holds a row per step.
        let max = Limit::SimSteps;
        if !(steps <= max.get() as f64) {
            return Err(bad(
                "sim.max_time_s",
                &format!(
                    "at most {} simulation steps (max_time_s / step_s), found {} / {} = {steps:.0} ({})",
                    max.get(),
                    crate::fsio::show(sim.max_time_s),
                    crate::fsio::show(sim.step_s),
                    max.hint()
                ),
            ));
        }
        Ok(())
    }
}

impl VehicleSpec {
    pub(super) fn validate(&self, path: &Path) -> Result<(), ScenarioError> {
        let bad = |field: &str, expected: &str| bad(path, field, expected);
        if let Err((sub, expected)) = self.footprint.check() {
            let field = if sub.is_empty() {
                "vehicle.footprint".to_string()
            } else {
                format!("vehicle.footprint.{sub}")
            };
            return Err(bad(&field, expected));
        }
        if let Kinematics::CarLike {
            min_turning_radius,
            wheelbase,
        } = self.kinematics
        {
            if !(min_turning_radius.is_finite() && min_turning_radius > 0.0 && wheelbase.is_finite() && wheelbase > 0.0)
            {
                return Err(bad(
                    "vehicle.kinematics",
                    &format!(
                        "min_turning_radius > 0 and wheelbase > 0 (m), found {min_turning_radius} and {wheelbase}"
                    ),
                ));
            }
        }
        if let Some(l) = &self.plant_limits {
            let v = [
                l.max_vel_x,
                l.max_vel_x_backwards,
                l.max_vel_theta,
                l.acc_lim_x,
                l.acc_lim_theta,
                l.max_steer,
                l.max_steer_rate,
            ];
            if !v.iter().all(|x| x.is_finite() && *x >= 0.0)
                || l.max_vel_x <= 0.0
                || l.acc_lim_x <= 0.0
                || l.acc_lim_theta <= 0.0
            {
                return Err(bad(
                    "vehicle.plant_limits",
                    "finite limits >= 0, with max_vel_x, acc_lim_x and acc_lim_theta > 0",
                ));
            }
        }
        Ok(())
    }
}
