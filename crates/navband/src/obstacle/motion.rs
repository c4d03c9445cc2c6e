//! Obstacle motion models: where an obstacle is at time t (s) after the model's epoch.

use crate::geom::Vec2;
use serde::{Deserialize, Serialize};

/// How an obstacle moves. Times are relative to the model's epoch (s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ObstacleMotion {
    /// Does not move.
    Static {
        /// Position (m).
        position: Vec2,
    },
    /// Constant velocity: p(t) = p0 + v t.
    ConstantVelocity {
        /// Position at t = 0 (m).
        position: Vec2,
        /// Velocity (m/s).
        velocity: Vec2,
    },
    /// Constant acceleration (the paper's eq. 5): p(t) = p0 + v t + a t² / 2.
    ConstantAcceleration {
        /// Position at t = 0 (m).
        position: Vec2,
        /// Velocity at t = 0 (m/s).
        velocity: Vec2,
        /// Acceleration (m/s²).
        acceleration: Vec2,
    },
    /// Timed samples (t (s), position (m)) in increasing time, linearly interpolated and held
    /// at the ends.
    Samples {
        /// The samples.
        samples: Vec<(f64, Vec2)>,
    },
}

impl ObstacleMotion {
    /// Position at time `t` (s).
    pub fn position_at(&self, t: f64) -> Vec2 {
        match self {
            Self::Static { position } => *position,
            Self::ConstantVelocity { position, velocity } => *position + *velocity * t,
            Self::ConstantAcceleration {
                position,
                velocity,
                acceleration,
            } => *position + *velocity * t + *acceleration * (0.5 * t * t),
            Self::Samples { samples } => {
                let Some(first) = samples.first() else {
                    return Vec2::default();
                };
                if t <= first.0 {
                    return first.1;
                }
                for w in samples.windows(2) {
                    let ((t0, p0), (t1, p1)) = (w[0], w[1]);
                    if t <= t1 {
                        let f = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
                        return p0 + (p1 - p0) * f;
                    }
                }
                samples[samples.len() - 1].1
            }
        }
    }

    /// Velocity at time `t` (m/s).
    pub fn velocity_at(&self, t: f64) -> Vec2 {
        match self {
            Self::Static { .. } => Vec2::default(),
            Self::ConstantVelocity { velocity, .. } => *velocity,
            Self::ConstantAcceleration {
                velocity, acceleration, ..
            } => *velocity + *acceleration * t,
            Self::Samples { samples } => {
                for w in samples.windows(2) {
                    let ((t0, p0), (t1, p1)) = (w[0], w[1]);
                    if t >= t0 && t <= t1 && t1 > t0 {
                        return (p1 - p0) * (1.0 / (t1 - t0));
                    }
                }
                Vec2::default()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn models_follow_their_equations() {
        let m = ObstacleMotion::ConstantAcceleration {
            position: Vec2::new(0.0, 0.0),
            velocity: Vec2::new(0.2, -0.2),
            acceleration: Vec2::new(-0.02, 0.03),
        };
        let p = m.position_at(10.0);
        assert!((p.x - (2.0 - 1.0)).abs() < 1e-12 && (p.y - (-2.0 + 1.5)).abs() < 1e-12);
        let s = ObstacleMotion::Samples {
            samples: vec![(0.0, Vec2::new(0.0, 0.0)), (2.0, Vec2::new(2.0, 4.0))],
        };
        assert_eq!(s.position_at(1.0), Vec2::new(1.0, 2.0));
        assert_eq!(s.position_at(5.0), Vec2::new(2.0, 4.0));
        assert_eq!(s.velocity_at(1.0), Vec2::new(1.0, 2.0));
    }
}
