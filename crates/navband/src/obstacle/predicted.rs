//! An obstacle as a planner sees it: a shape at a position now, and its predicted motion from
//! there (the output of perception, the input of the local planners).

use super::{ObstacleMotion, Shape};
use crate::geom::Vec2;

/// An obstacle as the planners see it: a shape at a position, and how it moves from there.
#[derive(Debug, Clone, PartialEq)]
pub struct PredictedObstacle {
    /// Shape about `position`.
    pub shape: Shape,
    /// Position at the planning epoch t = 0 (m).
    pub position: Vec2,
    /// Predicted motion from the planning epoch; None for a static obstacle.
    pub motion: Option<ObstacleMotion>,
}

impl PredictedObstacle {
    /// A static obstacle of `shape` at `position` (m).
    pub fn fixed(shape: Shape, position: Vec2) -> Self {
        Self {
            shape,
            position,
            motion: None,
        }
    }

    /// An obstacle of `shape` moving by `motion` (times from the planning epoch).
    pub fn moving(shape: Shape, motion: ObstacleMotion) -> Self {
        let position = motion.position_at(0.0);
        let motion = match motion {
            ObstacleMotion::Static { .. } => None,
            m => Some(m),
        };
        Self {
            shape,
            position,
            motion,
        }
    }

    /// Whether the obstacle moves.
    pub fn is_dynamic(&self) -> bool {
        self.motion.is_some()
    }

    /// Predicted position at time `t` after the planning epoch (m).
    pub fn at(&self, t: f64) -> Vec2 {
        self.motion.as_ref().map_or(self.position, |m| m.position_at(t))
    }

    /// Predicted velocity at time `t` (m/s).
    pub fn velocity(&self, t: f64) -> Vec2 {
        self.motion.as_ref().map_or(Vec2::default(), |m| m.velocity_at(t))
    }
}
