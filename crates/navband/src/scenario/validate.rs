//! Validation of a parsed scenario file: every field in its domain, the error naming the file
//! and the field (`obstacles[2].truth`, `sim.step_s`, `vehicle.plant_limits`, ...).

use super::file::{Scenario, ScenarioError, SimSpec, TruthMotion, VehicleSpec};
use crate::fsio::FileError;
use crate::obstacle::Shape;
use crate::vehicle::{Footprint, Kinematics};
use std::path::Path;

impl Scenario {
    /// Checks every field; `path` names the file in errors.
    pub(super) fn validate(&self, path: &Path) -> Result<(), ScenarioError> {
        let s = self;
        let bad = |field: &str, expected: &str| bad(path, field, expected);
        if !s.via_points.iter().all(|v| finite(v)) {
            return Err(bad("via_points", "finite [x, y] pairs (m)"));
        }
        if !finite(&s.start) || !finite(&s.goal) || !finite(&s.start_velocity) {
            return Err(bad("start", "finite numbers in start, goal and start_velocity"));
        }
        s.validate_obstacles(path)?;
        s.sim.validate(path)?;
        s.vehicle.validate(path)?;
        s.planner
            .validate(&path.display().to_string())
            .map_err(|e| bad("planner", &e.to_string()))?;
        Ok(())
    }

    pub(super) fn validate_obstacles(&self, path: &Path) -> Result<(), ScenarioError> {
        let s = self;
        let bad = |field: &str, expected: &str| bad(path, field, expected);
        for (i, o) in s.obstacles.iter().enumerate() {
            let ok = finite(&o.position)
                && o.velocity.is_none_or(|v| finite(&v))
                && o.acceleration.is_none_or(|v| finite(&v));
            if !ok {
                return Err(bad(
                    &format!("obstacles[{i}]"),
                    "finite position, velocity and acceleration",
                ));
            }
            if let Shape::Circle { radius } = o.shape {
                if !(radius.is_finite() && radius >= 0.0) {
                    return Err(bad(&format!("obstacles[{i}].shape.radius"), "a finite number >= 0 [m]"));
                }
            }
        }
        for (i, o) in s.obstacles.iter().enumerate() {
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
                }) if !(*period > 0.0
                    && sigma.is_finite()
                    && *sigma >= 0.0
                    && *max_speed >= 0.0
                    && max_speed.is_finite()) =>
                {
                    return Err(bad(
                        &format!("obstacles[{i}].truth"),
                        "period > 0 [s], sigma >= 0 and max_speed >= 0 [m/s]",
                    ));
                }
                _ => {}
            }
        }
        Ok(())
    }
}

/// The error for `field` of the scenario file at `path`.
pub(super) fn bad(path: &Path, field: &str, expected: &str) -> ScenarioError {
    ScenarioError::File(FileError::field(path, field, expected))
}

pub(super) fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl SimSpec {
    pub(super) fn validate(&self, path: &Path) -> Result<(), ScenarioError> {
        let bad = |field: &str, expected: &str| bad(path, field, expected);
        let sim = self;
        for (name, v, ok) in [
            (
                "sim.control_rate",
                sim.control_rate,
                sim.control_rate > 0.0 && sim.control_rate <= 1000.0,
            ),
            (
                "sim.step_s",
                sim.step_s,
                sim.step_s > 0.0 && sim.step_s <= 1.0 / sim.control_rate,
            ),
            (
                "sim.max_time_s",
                sim.max_time_s,
                sim.max_time_s > 0.0 && sim.max_time_s <= 1e5,
            ),
            (
                "sim.deadline_ms",
                sim.deadline_ms,
                sim.deadline_ms > 0.0 && sim.deadline_ms.is_finite(),
            ),
            (
                "sim.noise_std_m",
                sim.noise_std_m,
                sim.noise_std_m >= 0.0 && sim.noise_std_m.is_finite(),
            ),
            ("sim.dropout", sim.dropout, (0.0..1.0).contains(&sim.dropout)),
            (
                "sim.global_rate",
                sim.global_rate,
                sim.global_rate >= 0.0 && sim.global_rate.is_finite(),
            ),
        ] {
            if !ok {
                return Err(bad(
                    name,
                    &format!("a value in its range (found {v}; step_s at most 1 / control_rate)"),
                ));
            }
        }
        Ok(())
    }
}

impl VehicleSpec {
    pub(super) fn validate(&self, path: &Path) -> Result<(), ScenarioError> {
        let bad = |field: &str, expected: &str| bad(path, field, expected);
        let dims: Vec<f64> = match &self.footprint {
            Footprint::Point => vec![],
            Footprint::Circular { radius } => vec![*radius],
            Footprint::TwoCircles {
                front_offset,
                front_radius,
                rear_offset,
                rear_radius,
            } => vec![*front_offset, *front_radius, *rear_offset, *rear_radius],
            Footprint::Line { line_start, line_end } => vec![
                line_start[0].abs(),
                line_start[1].abs(),
                line_end[0].abs(),
                line_end[1].abs(),
            ],
            Footprint::Polygon { vertices } => {
                if vertices.len() < 3 {
                    return Err(bad("vehicle.footprint.vertices", "at least three [x, y] vertices (m)"));
                }
                vertices.iter().flat_map(|v| [v[0].abs(), v[1].abs()]).collect()
            }
        };
        if !dims.iter().all(|v| v.is_finite() && *v >= 0.0) {
            return Err(bad("vehicle.footprint", "finite, non-negative radii and offsets (m)"));
        }
        if let Kinematics::CarLike {
            min_turning_radius,
            wheelbase,
        } = self.kinematics
        {
            if !(min_turning_radius.is_finite() && min_turning_radius > 0.0 && wheelbase.is_finite()) {
                return Err(bad(
                    "vehicle.kinematics",
                    "min_turning_radius > 0 and a finite wheelbase (m)",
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
