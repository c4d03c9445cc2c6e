//! Vehicle models: kinematics (differential drive or car-like), footprints, and the motion
//! model that steps a vehicle state under a command within its limits.

use serde::{Deserialize, Serialize};

/// How the vehicle can move.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Kinematics {
    /// Differential drive: turns on the spot, no sideways motion.
    #[default]
    DiffDrive,
    /// Car-like: no sideways motion, turning radius at least `min_turning_radius` (m);
    /// `wheelbase` (m) converts a turn rate to a steering angle.
    CarLike {
        /// Minimum turning radius (m).
        min_turning_radius: f64,
        /// Distance between the axles (m).
        wheelbase: f64,
    },
}

/// The vehicle's outline for clearance (teb_local_planner's footprint models), in the robot
/// frame: x forward, y left (m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Footprint {
    /// The pose itself.
    #[default]
    Point,
    /// A circle of `radius` (m) about the pose.
    Circular {
        /// Radius (m).
        radius: f64,
    },
    /// Two circles on the x axis: one `front_offset` (m) ahead, one `rear_offset` (m) behind.
    TwoCircles {
        /// Front circle centre ahead of the pose (m).
        front_offset: f64,
        /// Front circle radius (m).
        front_radius: f64,
        /// Rear circle centre behind the pose (m).
        rear_offset: f64,
        /// Rear circle radius (m).
        rear_radius: f64,
    },
    /// A segment from `line_start` to `line_end` (m).
    Line {
        /// One end [x, y] (m).
        line_start: [f64; 2],
        /// The other end [x, y] (m).
        line_end: [f64; 2],
    },
    /// A polygon [[x, y], ...] (m).
    Polygon {
        /// Vertices (m).
        vertices: Vec<[f64; 2]>,
    },
}

mod footprint;
pub mod model;

pub use model::{Limits, VehicleState};
