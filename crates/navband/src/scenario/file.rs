//! Scenario files (TOML, documented in docs/scenario.md): start, goal, vehicle, obstacles with
//! their motion, an optional ROS map, and planner parameters under teb_local_planner's names.

use crate::fsio::{parse_toml, read_text, FileError};
use crate::geom::{Pose2, Vec2};
use crate::obstacle::PredictedObstacle;
use crate::obstacle::{ObstacleMotion, Shape};
use crate::teb::TebParams;
use crate::vehicle::{Footprint, Kinematics};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One obstacle of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// Shape; a point when absent.
    #[serde(default = "point")]
    pub shape: Shape,
    /// Position at t = 0 (m).
    pub position: [f64; 2],
    /// Velocity at t = 0 (m/s); static when absent.
    #[serde(default)]
    pub velocity: Option<[f64; 2]>,
    /// Constant acceleration (m/s²).
    #[serde(default)]
    pub acceleration: Option<[f64; 2]>,
    /// Simulation only: how the obstacle really moves, beyond its velocity and acceleration
    /// (the planner still predicts from what it perceives).
    #[serde(default)]
    pub truth: Option<TruthMotion>,
}

/// Ground-truth motions the planner's models do not assume.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TruthMotion {
    /// Moves by its velocity and acceleration and bounces (velocity component reversed) off the
    /// sides of a box.
    Bounce {
        /// Lower-left corner (m).
        min: [f64; 2],
        /// Upper-right corner (m).
        max: [f64; 2],
    },
    /// Constant velocity, redrawn every `period` (s): each component gets a seeded normal step of
    /// `sigma` (m/s), the speed capped at `max_speed` (m/s).
    RandomVelocity {
        /// Time between changes (s).
        period: f64,
        /// Standard deviation of a change per component (m/s).
        sigma: f64,
        /// Speed cap (m/s).
        max_speed: f64,
        /// Seed.
        seed: u64,
    },
}

/// How the simulated vehicle perceives obstacles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum PerceptionKind {
    /// True positions and velocities, predicted at constant velocity.
    #[default]
    GroundTruth,
    /// Noisy centroids (sim.noise_std_m, sim.dropout) through the Kalman tracker.
    Centroids,
    /// A costmap scan (0.1 m cells over the scenario's area; sim.dropout is the probability that
    /// an obstacle cell is missed) through cluster extraction and the tracker.
    Costmap,
}

/// Closed-loop simulation settings of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SimSpec {
    /// Planning (control) rate (Hz).
    pub control_rate: f64,
    /// Integration step of the vehicle and the obstacles (s).
    pub step_s: f64,
    /// Give up after this simulated time (s).
    pub max_time_s: f64,
    /// Compute deadline of a planning cycle (ms).
    pub deadline_ms: f64,
    /// Perception.
    pub perception: PerceptionKind,
    /// Position noise of the centroid sensor (m).
    pub noise_std_m: f64,
    /// Probability that the sensor misses an obstacle in a scan.
    pub dropout: f64,
    /// Seed of the sensor noise.
    pub seed: u64,
    /// Global re-planning rate (Hz) when the scenario has a map (0: once at the start).
    pub global_rate: f64,
}

impl Default for SimSpec {
    fn default() -> Self {
        Self {
            control_rate: 10.0,
            step_s: 0.02,
            max_time_s: 60.0,
            deadline_ms: 50.0,
            perception: PerceptionKind::GroundTruth,
            noise_std_m: 0.05,
            dropout: 0.0,
            seed: 1,
            global_rate: 0.0,
        }
    }
}

fn point() -> Shape {
    Shape::Point
}

/// The vehicle of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleSpec {
    /// Kinematics.
    pub kinematics: Kinematics,
    /// Footprint.
    pub footprint: Footprint,
    /// The simulated plant's limits when they differ from the planner's (a plant/model
    /// mismatch): max_vel_x, max_vel_x_backwards (m/s), max_vel_theta (rad/s), acc_lim_x (m/s²),
    /// acc_lim_theta (rad/s²), max_steer (rad), max_steer_rate (rad/s). None: the planner's.
    #[serde(default)]
    pub plant_limits: Option<crate::vehicle::Limits>,
}

/// A scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name used in reports.
    pub name: String,
    /// One sentence for people.
    #[serde(default)]
    pub description: String,
    /// Start pose [x m, y m, θ rad].
    pub start: [f64; 3],
    /// Goal pose [x m, y m, θ rad].
    pub goal: [f64; 3],
    /// Velocity at the start [v m/s, ω rad/s].
    #[serde(default)]
    pub start_velocity: [f64; 2],
    /// The vehicle.
    #[serde(default)]
    pub vehicle: VehicleSpec,
    /// Obstacles.
    #[serde(default)]
    pub obstacles: Vec<ObstacleSpec>,
    /// Via-points [[x, y], ...] the band should pass (m) (weight_viapoint).
    #[serde(default)]
    pub via_points: Vec<[f64; 2]>,
    /// A ROS map_server YAML for walls, relative to the scenario file.
    #[serde(default)]
    pub map: Option<PathBuf>,
    /// Planner parameters (teb_local_planner names).
    #[serde(default)]
    pub planner: TebParams,
    /// Closed-loop simulation settings (`navband run`).
    #[serde(default)]
    pub sim: SimSpec,
}

/// Why a scenario file is unusable.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// Unreadable, malformed, or a field outside its domain.
    #[error(transparent)]
    File(#[from] FileError),
    /// The scenario's map could not be loaded.
    #[error("{path}: field `map`: {source}")]
    Map {
        /// The scenario file.
        path: PathBuf,
        /// Why the map failed.
        source: crate::map::MapError,
    },
}

/// The JSON Schema of scenario files, generated from the types (docs/scenario.schema.json).
pub fn json_schema() -> String {
    let schema = schemars::schema_for!(Scenario);
    serde_json::to_string_pretty(&schema).unwrap_or_default() + "\n"
}

impl Scenario {
    /// Reads and validates a scenario file.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        Self::parse(path, &read_text(path)?)
    }

    /// Parses and validates scenario text; `path` names it in errors.
    pub fn parse(path: &Path, text: &str) -> Result<Self, ScenarioError> {
        let s: Scenario = parse_toml(path, text)?;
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
        Ok(s)
    }

    fn validate_obstacles(&self, path: &Path) -> Result<(), ScenarioError> {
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

    /// The walls of the scenario's map as a signed distance field (lethal and unknown cells are
    /// walls), or None without a map; `path` is the scenario file, which `map` is relative to.
    pub fn distance_field(&self, path: &Path) -> Result<Option<crate::map::DistanceField>, ScenarioError> {
        Ok(self
            .costmap(path)?
            .map(|cm| crate::map::DistanceField::from_costmap(&cm, true)))
    }

    /// The static costmap of the scenario's map (costmap_2d defaults), or None without a map.
    pub fn costmap(&self, path: &Path) -> Result<Option<crate::map::Costmap>, ScenarioError> {
        let Some(m) = &self.map else { return Ok(None) };
        let file = path.parent().unwrap_or(Path::new(".")).join(m);
        let grid = crate::map::load_map(&file).map_err(|source| ScenarioError::Map {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(Some(crate::map::Costmap::from_occupancy_static(
            &grid,
            &crate::map::CostmapParams::default(),
        )))
    }

    /// The planning request of this scenario from its start, over `obstacles` and the walls of
    /// `field`, with no initial path.
    pub fn request<'a>(
        &'a self,
        obstacles: &'a [PredictedObstacle],
        field: Option<&'a crate::map::DistanceField>,
        via_points: &'a [Vec2],
    ) -> crate::teb::Request<'a> {
        crate::teb::Request::new(self.start_pose(), self.goal_pose())
            .with_start_vel(self.start_velocity[0], self.start_velocity[1])
            .with_obstacles(obstacles)
            .with_vehicle(self.vehicle.kinematics, self.vehicle.footprint.clone())
            .with_field(field)
            .with_via_points(via_points)
    }

    /// The via-points as points (m).
    pub fn via_point_list(&self) -> Vec<Vec2> {
        self.via_points.iter().map(|v| Vec2::new(v[0], v[1])).collect()
    }

    /// Start pose.
    pub fn start_pose(&self) -> Pose2 {
        Pose2::new(self.start[0], self.start[1], self.start[2])
    }
    /// Goal pose.
    pub fn goal_pose(&self) -> Pose2 {
        Pose2::new(self.goal[0], self.goal[1], self.goal[2])
    }
    /// Each obstacle's motion model.
    pub fn motions(&self) -> Vec<ObstacleMotion> {
        self.obstacles
            .iter()
            .map(|o| {
                let position = Vec2::new(o.position[0], o.position[1]);
                let v = o.velocity.map(|v| Vec2::new(v[0], v[1]));
                let a = o.acceleration.map(|a| Vec2::new(a[0], a[1]));
                match (v, a) {
                    (_, Some(acceleration)) => ObstacleMotion::ConstantAcceleration {
                        position,
                        velocity: v.unwrap_or_default(),
                        acceleration,
                    },
                    (Some(velocity), None) => ObstacleMotion::ConstantVelocity { position, velocity },
                    (None, None) => ObstacleMotion::Static { position },
                }
            })
            .collect()
    }
    /// The obstacles frozen at their t = 0 positions (for references that treat them as static).
    pub fn frozen_obstacles(&self) -> Vec<PredictedObstacle> {
        self.obstacles
            .iter()
            .map(|o| PredictedObstacle::fixed(o.shape.clone(), Vec2::new(o.position[0], o.position[1])))
            .collect()
    }

    /// The obstacles with their motion models, as the optimiser predicts them.
    pub fn predicted_obstacles(&self) -> Vec<PredictedObstacle> {
        self.obstacles
            .iter()
            .zip(self.motions())
            .map(|(o, m)| PredictedObstacle::moving(o.shape.clone(), m))
            .collect()
    }
}

/// The error for `field` of the scenario file at `path`.
fn bad(path: &Path, field: &str, expected: &str) -> ScenarioError {
    ScenarioError::File(FileError::field(path, field, expected))
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl SimSpec {
    fn validate(&self, path: &Path) -> Result<(), ScenarioError> {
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
    fn validate(&self, path: &Path) -> Result<(), ScenarioError> {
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

#[cfg(test)]
mod tests {
    #[test]
    fn the_shipped_schema_is_the_generated_one() {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scenario.schema.json");
        let shipped = std::fs::read_to_string(p).expect("docs/scenario.schema.json");
        assert_eq!(shipped, super::json_schema(), "regenerate with `navband schema`");
        assert!(shipped.contains("\"min_obstacle_dist\"") && shipped.contains("\"obstacles\""));
    }
}
