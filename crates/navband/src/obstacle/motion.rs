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
    /// The mean position of a walker at velocity `velocity` whose heading diffuses at
    /// `diffusion` (rad²/s): it covers only E[cos θ(t)] = exp(−λt) of its speed, λ = diffusion/2,
    /// so p(t) = p0 + v (1 − e^(−λt)) / λ (constant velocity when λ = 0). The prediction of
    /// `track::predict`'s `acv` model.
    DiffusingHeading {
        /// Position at t = 0 (m).
        position: Vec2,
        /// Velocity at t = 0 (m/s).
        velocity: Vec2,
        /// Heading diffusion (rad²/s), >= 0.
        diffusion: f64,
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
            Self::DiffusingHeading {
                position,
                velocity,
                diffusion,
            } => *position + *velocity * reach(0.5 * diffusion, t),
            Self::Samples { samples } => {
                let Some(first) = samples.first() else {
                    return Vec2::default();
                };
                if t <= first.0 {
                    return first.1;
                }
                // The first sample at or after t (the times increase; t is after the first).
                let j = samples.partition_point(|s| s.0 < t);
                let (Some(&(t1, p1)), Some(i)) = (samples.get(j), j.checked_sub(1)) else {
                    return samples[samples.len() - 1].1;
                };
                let (t0, p0) = samples[i];
                let f = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
                p0 + (p1 - p0) * f
            }
        }
    }

    /// An upper bound on the speed over [t0, t1] (s) (m/s): ∞ where the position jumps.
    pub fn max_speed(&self, t0: f64, t1: f64) -> f64 {
        match self {
            Self::Static { .. } => 0.0,
            Self::ConstantVelocity { velocity, .. } => velocity.norm(),
            // |v + a t| is convex in t: its largest value is at an end.
            Self::ConstantAcceleration {
                velocity, acceleration, ..
            } => (*velocity + *acceleration * t0)
                .norm()
                .max((*velocity + *acceleration * t1).norm()),
            // The speed decays as |v| e^(−diffusion t / 2): largest at t0.
            Self::DiffusingHeading {
                velocity, diffusion, ..
            } => velocity.norm() * (-0.5 * diffusion * t0).exp(),
            Self::Samples { samples } => {
                let start = samples.partition_point(|s| s.0 < t0).max(1);
                let mut top: f64 = 0.0;
                for w in samples.get(start - 1..).unwrap_or(&[]).windows(2) {
                    let ((ta, pa), (tb, pb)) = (w[0], w[1]);
                    if ta > t1 {
                        break;
                    }
                    let step = pa.dist(pb);
                    top = top.max(if tb > ta {
                        step / (tb - ta)
                    } else if step > 0.0 {
                        f64::INFINITY
                    } else {
                        0.0
                    });
                }
                if top.is_nan() {
                    f64::INFINITY
                } else {
                    top
                }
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
            Self::DiffusingHeading {
                velocity, diffusion, ..
            } => *velocity * (-0.5 * diffusion * t).exp(),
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

/// ∫₀ᵗ e^(−λs) ds (s): the time a walker slowing as e^(−λs) needs to cover what it covers by t.
fn reach(lambda: f64, t: f64) -> f64 {
    let x = lambda * t;
    if x.abs() < 1e-6 {
        t * (1.0 - 0.5 * x)
    } else {
        -(-x).exp_m1() / lambda
    }
}

/// How the planners are told a tracked moving obstacle will move (the tracker's `prediction`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum MotionPrediction {
    /// Constant velocity from the tracker's IMM velocity estimate (a quiet and a manoeuvring
    /// constant-velocity model, `track::imm`): the CA filter's velocity is too noisy to
    /// extrapolate seconds ahead (docs/tracking.md).
    #[default]
    ConstantVelocity,
    /// Constant velocity from the CA filter's velocity (what `constant_velocity` was until
    /// 2026-12-22).
    CaVelocity,
    /// Constant acceleration from the CA filter (the paper's model).
    ConstantAcceleration,
    /// Frozen where it is now (what teb_local_planner does with costmap obstacles).
    Frozen,
    /// navband's predictor for people (`track::predict`, docs/prediction.md) over the track's
    /// sampled history ([`ObstacleMotion::DiffusingHeading`]); constant velocity until the
    /// history has 3 positions.
    Acv,
}

impl MotionPrediction {
    /// Every kind with its name in files and on the command line.
    pub const ALL: [(&'static str, MotionPrediction); 5] = [
        ("constant_velocity", MotionPrediction::ConstantVelocity),
        ("ca_velocity", MotionPrediction::CaVelocity),
        ("constant_acceleration", MotionPrediction::ConstantAcceleration),
        ("frozen", MotionPrediction::Frozen),
        ("acv", MotionPrediction::Acv),
    ];
}

impl std::str::FromStr for MotionPrediction {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        crate::fsio::parse_named(&Self::ALL, s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_speed_bound_holds_over_any_interval() {
        let (p, v) = (Vec2::new(1.0, -2.0), Vec2::new(0.8, 0.3));
        let samples: Vec<(f64, Vec2)> = (0..30)
            .map(|k| {
                let t = 0.1 * k as f64;
                (t, p + v * t + Vec2::new(0.0, (4.0 * t).sin()))
            })
            .collect();
        let motions = [
            ObstacleMotion::Static { position: p },
            ObstacleMotion::ConstantVelocity {
                position: p,
                velocity: v,
            },
            ObstacleMotion::ConstantAcceleration {
                position: p,
                velocity: v,
                acceleration: Vec2::new(-0.5, 0.2),
            },
            ObstacleMotion::DiffusingHeading {
                position: p,
                velocity: v,
                diffusion: 0.3,
            },
            ObstacleMotion::Samples { samples },
        ];
        for m in &motions {
            for (t0, t1) in [(0.0, 0.5), (0.33, 0.47), (1.2, 2.9), (2.5, 4.0), (-1.0, 0.05)] {
                let bound = m.max_speed(t0, t1);
                // Every step of 1 ms within [t0, t1] moves no faster than the bound.
                let n = ((t1 - t0) / 1e-3).ceil() as usize;
                for i in 0..n {
                    let (a, b) = (
                        t0 + (t1 - t0) * i as f64 / n as f64,
                        t0 + (t1 - t0) * (i + 1) as f64 / n as f64,
                    );
                    let speed = m.position_at(a).dist(m.position_at(b)) / (b - a);
                    assert!(speed <= bound + 1e-9, "{m:?} [{t0}, {t1}]: {speed} above {bound}");
                }
            }
        }
        // A jump (two samples at the same time, apart) has no finite bound.
        let jump = ObstacleMotion::Samples {
            samples: vec![(0.0, p), (1.0, p), (1.0, p + v), (2.0, p + v)],
        };
        assert_eq!(jump.max_speed(0.5, 1.5), f64::INFINITY);
        assert_eq!(jump.max_speed(1.5, 1.9), 0.0);
    }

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
        let d = ObstacleMotion::DiffusingHeading {
            position: Vec2::new(1.0, 0.0),
            velocity: Vec2::new(1.0, 0.0),
            diffusion: 0.2,
        };
        // The velocity is the derivative of the position; λ → 0 is constant velocity.
        let h = 1e-5;
        let fd = (d.position_at(3.0 + h) - d.position_at(3.0 - h)) * (0.5 / h);
        assert!((fd - d.velocity_at(3.0)).norm() < 1e-8);
        assert!((d.position_at(10.0).x - (1.0 + (1.0 - (-1.0f64).exp()) / 0.1)).abs() < 1e-12);
        let cv = ObstacleMotion::DiffusingHeading {
            position: Vec2::new(1.0, 0.0),
            velocity: Vec2::new(1.0, 0.0),
            diffusion: 0.0,
        };
        assert_eq!(cv.position_at(4.0), Vec2::new(5.0, 0.0));
    }
}
