//! The ground truth: obstacles moving by their scenario motion (velocity, acceleration) or by a
//! motion the planner does not assume (bouncing in a box, seeded random velocity changes),
//! integrated at the simulation step.

use crate::geom::Vec2;
use crate::obstacle::Shape;
use crate::scenario::file::{Scenario, TruthMotion};
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

/// One true obstacle.
#[derive(Debug, Clone)]
pub struct TrueObstacle {
    /// Shape about the position.
    pub shape: Shape,
    /// Position (m).
    pub position: Vec2,
    /// Velocity (m/s).
    pub velocity: Vec2,
    /// Acceleration (m/s²).
    pub acceleration: Vec2,
    truth: Option<TruthMotion>,
    rng: Option<rand_chacha::ChaCha8Rng>,
    next_change: f64,
}

impl TrueObstacle {
    /// Bounding radius of the shape (m).
    pub fn radius(&self) -> f64 {
        self.shape.extent()
    }

    /// Whether it moves now.
    pub fn moving(&self) -> bool {
        self.velocity.norm() > 1e-9 || self.acceleration.norm() > 1e-9 || self.truth.is_some()
    }
}

/// The obstacles of a scenario at t = 0.
pub fn obstacles(sc: &Scenario) -> Vec<TrueObstacle> {
    sc.obstacles
        .iter()
        .map(|o| {
            let v = o.velocity.map_or(Vec2::default(), |v| Vec2::new(v[0], v[1]));
            let a = o.acceleration.map_or(Vec2::default(), |a| Vec2::new(a[0], a[1]));
            let rng = match &o.truth {
                Some(TruthMotion::RandomVelocity { seed, .. }) => Some(rand_chacha::ChaCha8Rng::seed_from_u64(*seed)),
                _ => None,
            };
            let next_change = match &o.truth {
                Some(TruthMotion::RandomVelocity { period, .. }) => *period,
                _ => f64::INFINITY,
            };
            TrueObstacle {
                shape: o.shape.clone(),
                position: Vec2::new(o.position[0], o.position[1]),
                velocity: v,
                acceleration: a,
                truth: o.truth.clone(),
                rng,
                next_change,
            }
        })
        .collect()
}

/// Advances every obstacle from time `t` (s) by `dt` (s).
pub fn step(obs: &mut [TrueObstacle], t: f64, dt: f64) {
    for o in obs {
        o.position = o.position + o.velocity * dt + o.acceleration * (0.5 * dt * dt);
        o.velocity = o.velocity + o.acceleration * dt;
        match &o.truth {
            Some(TruthMotion::Bounce { min, max }) => {
                let (lo, hi) = (Vec2::new(min[0], min[1]), Vec2::new(max[0], max[1]));
                if (o.position.x < lo.x && o.velocity.x < 0.0) || (o.position.x > hi.x && o.velocity.x > 0.0) {
                    o.velocity.x = -o.velocity.x;
                    o.acceleration.x = -o.acceleration.x;
                }
                if (o.position.y < lo.y && o.velocity.y < 0.0) || (o.position.y > hi.y && o.velocity.y > 0.0) {
                    o.velocity.y = -o.velocity.y;
                    o.acceleration.y = -o.acceleration.y;
                }
            }
            Some(TruthMotion::RandomVelocity {
                period,
                sigma,
                max_speed,
                ..
            }) if t + dt >= o.next_change => {
                o.next_change += period;
                if let (Some(rng), Ok(n)) = (o.rng.as_mut(), Normal::new(0.0, sigma.max(0.0))) {
                    let mut v = o.velocity + Vec2::new(n.sample(rng), n.sample(rng));
                    let s = v.norm();
                    if s > *max_speed && s > 0.0 {
                        v = v * (max_speed / s);
                    }
                    o.velocity = v;
                }
            }
            _ => {}
        }
    }
}
