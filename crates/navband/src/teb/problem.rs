//! What the band's optimisation minimises besides the band itself: the parameters, obstacles,
//! footprint, start velocity, walls and via-points of one planning request (the problem, kept
//! apart from the solver that minimises it and the assembly that evaluates it).

use super::params::TebParams;
use crate::geom::Vec2;
use crate::obstacle::PredictedObstacle;

/// What the optimisation needs besides the band.
#[derive(Debug, Clone, Copy)]
pub struct Context<'a> {
    /// Parameters.
    pub params: &'a TebParams,
    /// Obstacles.
    pub obstacles: &'a [PredictedObstacle],
    /// The vehicle's footprint.
    pub footprint: &'a crate::vehicle::Footprint,
    /// Velocity at the start: forward speed (m/s) and turn rate (rad/s).
    pub start_vel: (f64, f64),
    /// Minimum turning radius (m) (0: differential drive).
    pub r_min: f64,
    /// The walls of a map as a signed distance field, if any.
    pub field: Option<&'a crate::map::DistanceField>,
    /// Via-points the band should pass (m).
    pub via_points: &'a [Vec2],
    /// Stop with the best band so far once this instant has passed.
    pub deadline: Option<std::time::Instant>,
    /// Iterations of this optimisation.
    pub budget: super::local::Budget,
}

