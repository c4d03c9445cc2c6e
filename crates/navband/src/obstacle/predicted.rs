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
    /// Uncertainty of the predicted position, when the perception knows it: the optimiser counts
    /// the clearance to a moving obstacle less its [`Spread::margin`] at each time.
    pub spread: Option<Spread>,
}

/// How uncertain a predicted position is: per axis the variance of the position (m²), the
/// position-velocity covariance (m²/s) and the velocity variance (m²/s²) at the planning epoch,
/// propagated at constant velocity; the margin is `sigmas` standard deviations of the worse
/// axis, at most `max_m` (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// (var_p (m²), cov_pv (m²/s), var_v (m²/s²)) of the x and the y axis.
    pub axes: [(f64, f64, f64); 2],
    /// Standard deviations the margin spans.
    pub sigmas: f64,
    /// Largest margin (m).
    pub max_m: f64,
}

impl Spread {
    /// The margin at `t` (s) after the epoch (m) and its rate of change (m/s).
    pub fn margin(&self, t: f64) -> (f64, f64) {
        let (var, dvar) = self
            .axes
            .iter()
            .map(|&(p, c, v)| (p + 2.0 * t * c + t * t * v, 2.0 * (c + t * v)))
            .fold((0.0_f64, 0.0), |a, b| if b.0 > a.0 { b } else { a });
        if !(var > 1e-18) {
            return (0.0, 0.0);
        }
        let sd = var.sqrt();
        let m = self.sigmas * sd;
        if m >= self.max_m {
            (self.max_m, 0.0)
        } else {
            (m, self.sigmas * dvar / (2.0 * sd))
        }
    }
}

impl PredictedObstacle {
    /// A static obstacle of `shape` at `position` (m).
    pub fn fixed(shape: Shape, position: Vec2) -> Self {
        Self {
            shape,
            position,
            motion: None,
            spread: None,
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
            spread: None,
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

    /// With the uncertainty `spread` of its predicted position.
    pub fn with_spread(mut self, spread: Spread) -> Self {
        self.spread = Some(spread);
        self
    }

    /// The margin (m) the optimised clearance to this obstacle gives up to its uncertainty at `t`
    /// (s), and its rate (m/s); (0, 0) when static or without a spread.
    pub fn margin(&self, t: f64) -> (f64, f64) {
        match (&self.motion, &self.spread) {
            (Some(_), Some(s)) => s.margin(t),
            _ => (0.0, 0.0),
        }
    }

    /// An upper bound on the predicted speed over [t0, t1] (s) (m/s); 0 when static.
    pub fn max_speed(&self, t0: f64, t1: f64) -> f64 {
        self.motion.as_ref().map_or(0.0, |m| m.max_speed(t0, t1))
    }

    /// Predicted velocity at time `t` (m/s).
    pub fn velocity(&self, t: f64) -> Vec2 {
        self.motion.as_ref().map_or(Vec2::default(), |m| m.velocity_at(t))
    }
}
