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

/// The largest footprint coordinate, radius or offset (m).
pub const MAX_FOOTPRINT_M: f64 = 1e3;

impl Footprint {
    /// Checks the dimensions: radii and offsets finite and non-negative, every coordinate within
    /// ±[`MAX_FOOTPRINT_M`], a polygon of at least three vertices. The error names the sub-field
    /// (`vertices`, or empty for the whole footprint) and what was expected.
    pub fn check(&self) -> Result<(), (&'static str, &'static str)> {
        let dims: Vec<f64> = match self {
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
                    return Err(("vertices", "at least three [x, y] vertices (m)"));
                }
                vertices.iter().flat_map(|v| [v[0].abs(), v[1].abs()]).collect()
            }
        };
        if dims
            .iter()
            .all(|v| v.is_finite() && (0.0..=MAX_FOOTPRINT_M).contains(v))
        {
            Ok(())
        } else {
            Err(("", "finite, non-negative radii and offsets, coordinates within ±1e3 m"))
        }
    }
}

mod footprint;
pub mod model;
mod walls;

pub use model::{Limits, VehicleState};
