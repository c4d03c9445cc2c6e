//! Vehicle models for planning: kinematics (differential drive or car-like) and footprints.

use serde::{Deserialize, Serialize};

/// How the vehicle can move.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Kinematics {
    /// Differential drive: turns on the spot, no sideways motion.
    #[default]
    DiffDrive,
    /// Car-like: no sideways motion, turning radius at least `min_turning_radius` [m];
    /// `wheelbase` [m] converts a turn rate to a steering angle.
    CarLike {
        /// Minimum turning radius [m].
        min_turning_radius: f64,
        /// Distance between the axles [m].
        wheelbase: f64,
    },
}

/// The vehicle's outline for clearance: a point or a circle about the pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Footprint {
    /// The pose itself.
    #[default]
    Point,
    /// A circle of `radius` [m] about the pose.
    Circular {
        /// Radius [m].
        radius: f64,
    },
}

impl Footprint {
    /// Radius [m] to subtract from a centre distance (0 for a point).
    pub fn radius(&self) -> f64 {
        match *self {
            Self::Point => 0.0,
            Self::Circular { radius } => radius,
        }
    }
}
