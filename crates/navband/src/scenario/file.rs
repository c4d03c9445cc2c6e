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
    /// A name shown beside it in the replay (e.g. the person's id in a recording).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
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
    /// Replays recorded samples [t (s), x (m), y (m)] (increasing t), linearly interpolated;
    /// the obstacle exists only from the first sample's time to the last's (a person of a
    /// recording walking into and out of the scene). `position` is ignored.
    Recorded {
        /// The samples [t, x, y].
        samples: Vec<[f64; 3]>,
    },
    /// Walks from `position` through `points` [[x, y], ...] (m) at `speed` (m/s), after standing
    /// at `position` until `start_s` (s); `repeat` says what happens at the last point. A walk
    /// on a map must keep its shape clear of the walls (checked when the map is loaded), so
    /// people walk the free space, not through pillars. No `velocity` or `acceleration` with it.
    Walk {
        /// The waypoints after `position` (m).
        points: Vec<[f64; 2]>,
        /// Walking speed (m/s).
        speed: f64,
        /// At the last point: stand (`once`), walk the points back (`back_and_forth`) or walk
        /// straight back to `position` and round again (`loop`).
        #[serde(default)]
        repeat: WalkRepeat,
        /// Time standing at `position` before walking off (s).
        #[serde(default)]
        start_s: f64,
    },
}

impl TruthMotion {
    /// A walk's path from `position` (m): `position`, the points, and `position` again for a
    /// loop; None for the other motions.
    pub fn walk_path(&self, position: [f64; 2]) -> Option<Vec<Vec2>> {
        let TruthMotion::Walk { points, repeat, .. } = self else {
            return None;
        };
        let at = |p: &[f64; 2]| Vec2::new(p[0], p[1]);
        let mut path: Vec<Vec2> = std::iter::once(&position).chain(points).map(at).collect();
        if *repeat == WalkRepeat::Loop {
            path.push(at(&position));
        }
        Some(path)
    }
}

/// What a walking obstacle does at its last waypoint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum WalkRepeat {
    /// Stands there.
    Once,
    /// Walks the waypoints back to `position`, and again.
    #[default]
    BackAndForth,
    /// Walks straight back to `position` and round again.
    Loop,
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

impl PerceptionKind {
    /// Every kind with its name in scenario files.
    pub const ALL: [(&'static str, PerceptionKind); 3] = [
        ("ground_truth", PerceptionKind::GroundTruth),
        ("centroids", PerceptionKind::Centroids),
        ("costmap", PerceptionKind::Costmap),
    ];
}

impl std::str::FromStr for PerceptionKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        crate::fsio::parse_named(&Self::ALL, s)
    }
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
    /// How the tracker of the centroid perception predicts moving obstacles: constant_velocity
    /// (the IMM velocity of its quiet and manoeuvring models), ca_velocity (the CA filter's),
    /// constant_acceleration, frozen or acv (docs/prediction.md).
    pub prediction: crate::obstacle::MotionPrediction,
    /// The optimiser keeps this many standard deviations of a tracked obstacle's predicted
    /// position as extra clearance (the tracker's prediction_margin_sigmas); 0: none.
    pub prediction_margin_sigmas: f64,
    /// A contact the vehicle is not at fault for is counted in `standing_contacts` and the run
    /// goes on (people replayed from a recording walk through the robot); false: every contact
    /// ends the run as a collision. At fault: it touches a wall, or an obstacle it closes on
    /// faster than 0.05 m/s and at least as fast as the obstacle closes on it, which has been in
    /// the scene longer than the vehicle needs to stop (v / acc_lim_x + 0.1 s) and appeared no
    /// closer than the vehicle, at its speed then, needed to stop in (v² / (2 acc_lim_x) + 0.1 s · v).
    pub count_contacts_not_at_fault: bool,
    /// People who give way: walking and recorded obstacles keep to their paths but are pushed
    /// off them by a social force from the robot (and the walls, on a map), and steer back; None:
    /// they follow their paths whatever the robot does (a replay).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub social_force: Option<SocialForce>,
}

/// The social force that makes walking and recorded people give way to the robot (after Helbing
/// and Molnár's pedestrian model): a person steers toward where their path has them now,
/// relaxing to that velocity in `relaxation_s`, and is pushed away from the robot's footprint
/// circle by `strength` · exp((r_person + r_robot − d) / `range`) (m/s²), weighted by
/// `anisotropy` for a robot behind them (1 ahead), and from walls by the same law. The defaults
/// (navband's choice, not a calibration) keep a person walking at 1 m/s past a standing robot,
/// 0.1 m off a head-on line, at least 0.15 m off its footprint (a unit test holds it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SocialForce {
    /// Push at contact (m/s²).
    pub strength: f64,
    /// Decay length of the push (m).
    pub range: f64,
    /// Time to relax to the path's velocity (s).
    pub relaxation_s: f64,
    /// Weight of a robot behind the person against one ahead (0..1).
    pub anisotropy: f64,
    /// Fastest a pushed person moves (m/s); one whose path is faster may move at 1.3 times
    /// its speed.
    pub max_speed: f64,
}

impl Default for SocialForce {
    fn default() -> Self {
        Self {
            strength: 8.0,
            range: 0.5,
            relaxation_s: 0.5,
            anisotropy: 0.35,
            max_speed: 2.0,
        }
    }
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
            prediction: crate::obstacle::MotionPrediction::ConstantVelocity,
            prediction_margin_sigmas: 1.0,
            count_contacts_not_at_fault: false,
            social_force: None,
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
    /// The costmap of the map (costmap_2d's static and inflation layer names: robot_radius,
    /// inflation_radius (m), cost_scaling_factor (1/m), lethal_cost_threshold,
    /// track_unknown_space, trinary_costmap); given, the global planner plans over the
    /// inflated costmap; absent, over the static layer alone.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub costmap: Option<crate::map::CostmapParams>,
    /// Planner parameters (teb_local_planner names).
    #[serde(default)]
    pub planner: TebParams,
    /// Closed-loop simulation settings (`navband run`).
    #[serde(default)]
    pub sim: SimSpec,
}

/// The first array of `file` longer than the same array read back in `read` (its field path,
/// the length read, the length in the file).
fn longer_array(file: &toml::Table, read: &toml::Table, prefix: &str) -> Option<(String, usize, usize)> {
    fn walk(a: &toml::Value, b: &toml::Value, at: String) -> Option<(String, usize, usize)> {
        match (a, b) {
            (toml::Value::Table(a), toml::Value::Table(b)) => longer_array(a, b, &at),
            (toml::Value::Array(a), toml::Value::Array(b)) => {
                if a.len() > b.len() {
                    return Some((at, b.len(), a.len()));
                }
                a.iter()
                    .zip(b)
                    .enumerate()
                    .find_map(|(i, (x, y))| walk(x, y, format!("{at}[{i}]")))
            }
            _ => None,
        }
    }
    file.iter().find_map(|(k, v)| {
        let at = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        read.get(k).and_then(|w| walk(v, w, at))
    })
}

/// What [`Scenario::apply_teb_yaml`] did besides setting parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct TebYamlApplied {
    /// teb names (or, allowed, unknown names) that navband does not use, sorted.
    pub ignored: Vec<String>,
    /// The footprint taken from `footprint_model`, if the file had one.
    pub footprint: Option<crate::vehicle::Footprint>,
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
        // `planner` flattens teb's groups, which serde cannot check for unknown names itself,
        // nor name the key of a wrong type: checked first, entry by entry.
        // (A generic table cannot hold an integer above i64::MAX, as a u64 seed may be: then
        // the typed parse below is the only check.)
        let table: Option<toml::Table> = toml::from_str(text).ok();
        if let Some(toml::Value::Table(planner)) = table.as_ref().and_then(|t| t.get("planner")) {
            super::validate::planner_entries(path, planner)?;
        }
        let s: Scenario = parse_toml(path, text)?;
        // A fixed-size array ([x, y, θ]) given more elements than it holds is an error, not
        // truncated: found by comparing the file with what was read.
        if let (Some(table), Ok(toml::Value::Table(back))) = (&table, toml::Value::try_from(&s)) {
            if let Some((field, want, got)) = longer_array(table, &back, "") {
                return Err(super::validate::bad(
                    path,
                    &field,
                    &format!("{want} elements, found {got}"),
                ));
            }
        }
        s.validate(path)?;
        Ok(s)
    }

    /// The walls of the scenario's map as a signed distance field (lethal and unknown cells are
    /// walls), or None without a map; `path` is the scenario file, which `map` is relative to.
    pub fn distance_field(&self, path: &Path) -> Result<Option<crate::map::DistanceField>, ScenarioError> {
        Ok(self
            .costmap(path)?
            .map(|cm| crate::map::DistanceField::from_costmap(&cm, true)))
    }

    /// The costmap of the scenario's map, or None without a map: static and inflation layer with
    /// `costmap`'s parameters when it has them, else the static layer (costmap_2d defaults).
    /// Every walking obstacle's walk is checked against its walls ([`Self::check_walks`]).
    pub fn costmap(&self, path: &Path) -> Result<Option<crate::map::Costmap>, ScenarioError> {
        let Some(m) = &self.map else { return Ok(None) };
        let file = path.parent().unwrap_or(Path::new(".")).join(m);
        let grid = crate::map::load_map(&file).map_err(|source| ScenarioError::Map {
            path: path.to_path_buf(),
            source,
        })?;
        let cm = match &self.costmap {
            Some(p) => crate::map::Costmap::from_occupancy(&grid, p),
            None => crate::map::Costmap::from_occupancy_static(&grid, &crate::map::CostmapParams::default()),
        };
        if self
            .obstacles
            .iter()
            .any(|o| matches!(o.truth, Some(TruthMotion::Walk { .. })))
        {
            self.check_walks(path, &crate::map::DistanceField::from_costmap(&cm, true))?;
        }
        Ok(Some(cm))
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

    /// Applies a teb_local_planner parameter YAML over the scenario: its parameters over
    /// `planner`, its `footprint_model` as the vehicle's footprint. Returns the teb names navband
    /// ignores and the footprint it took; a name that is neither navband's nor teb's is an error
    /// unless `allow_unknown` (then it is among the ignored). Unchanged on error.
    pub fn apply_teb_yaml(
        &mut self,
        source_name: &str,
        text: &str,
        allow_unknown: bool,
    ) -> Result<TebYamlApplied, crate::teb::TebParamError> {
        let map = TebParams::yaml_entries(source_name, text)?;
        let footprint = TebParams::footprint_model(source_name, &map)?;
        let mut planner = self.planner.clone();
        let ignored = planner.merge_map_with(source_name, map, allow_unknown)?;
        self.planner = planner;
        if let Some(f) = &footprint {
            self.vehicle.footprint = f.clone();
        }
        Ok(TebYamlApplied { ignored, footprint })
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
