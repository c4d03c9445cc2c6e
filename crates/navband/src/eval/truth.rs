//! The truth of the filter experiments: seeded motions integrated exactly with the acceleration
//! held over each step, and seeded noisy measurements of them.

use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

/// The truth's motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Motion {
    /// Along one axis, a velocity target redrawn uniformly in [-max_speed, max_speed] after a
    /// random hold in `hold` (s), approached with at most `max_acc`; near the bounds the target
    /// points back inside, so the obstacle reverses at them. The other axis stays still.
    RandomVelocity {
        /// `"x"` or `"y"`.
        axis: String,
        /// Lower and upper bound of the moving coordinate (m).
        bounds: [f64; 2],
        /// Largest speed (m/s).
        max_speed: f64,
        /// Largest acceleration (m/s²).
        max_acc: f64,
        /// Range of the hold between target changes (s).
        hold: [f64; 2],
    },
    /// Both axes: velocity = amplitude · triangle(t / period + phase) per axis, so that the
    /// acceleration is piecewise constant (±4 amplitude / period).
    Triangular {
        /// Velocity amplitude per axis (m/s).
        amplitude: [f64; 2],
        /// Period per axis (s).
        period: [f64; 2],
        /// Phase per axis (periods).
        phase: [f64; 2],
    },
}

impl Motion {
    /// The truth from rest at `start` (m): per step of `dt` (s), position (m), velocity (m/s) and
    /// acceleration (m/s²) for x and y, integrated exactly with the acceleration held constant
    /// over each step; a sample's acceleration is the one applied over the step that led to it.
    pub fn simulate(&self, start: [f64; 2], dt: f64, steps: usize, seed: u64) -> Vec<[f64; 6]> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut s = [start[0], start[1], 0.0, 0.0, 0.0, 0.0];
        let mut out = Vec::with_capacity(steps);
        let mut target = 0.0;
        let mut next_change = 0.0;
        for k in 0..steps {
            let t = k as f64 * dt;
            out.push(s);
            let acc: [f64; 2] = match self {
                Motion::RandomVelocity {
                    axis,
                    bounds,
                    max_speed,
                    max_acc,
                    hold,
                } => {
                    let i = usize::from(axis == "y");
                    if t >= next_change {
                        target = rng.random_range(-max_speed..=*max_speed);
                        next_change = t + rng.random_range(hold[0]..=hold[1]);
                    }
                    // Stopping distance at max_acc: turn back before the bound.
                    let (p, v) = (s[i], s[2 + i]);
                    let stop = v * v / (2.0 * max_acc) + v.abs() * dt;
                    if v > 0.0 && p + stop >= bounds[1] {
                        target = -target.abs().max(0.3 * max_speed);
                    } else if v < 0.0 && p - stop <= bounds[0] {
                        target = target.abs().max(0.3 * max_speed);
                    }
                    let a = ((target - v) / dt).clamp(-max_acc, *max_acc);
                    let mut acc = [0.0; 2];
                    acc[i] = a;
                    acc
                }
                Motion::Triangular {
                    amplitude,
                    period,
                    phase,
                } => {
                    // d/dt of amplitude · tri(t/period + phase), tri in [-1, 1] with slope ±4.
                    let slope = |a: f64, p: f64, ph: f64| {
                        let u = (t / p + ph).rem_euclid(1.0);
                        if u < 0.5 {
                            4.0 * a / p
                        } else {
                            -4.0 * a / p
                        }
                    };
                    [
                        slope(amplitude[0], period[0], phase[0]),
                        slope(amplitude[1], period[1], phase[1]),
                    ]
                }
            };
            s[4..6].copy_from_slice(&acc);
            for i in 0..2 {
                s[i] += s[2 + i] * dt + 0.5 * acc[i] * dt * dt;
                s[2 + i] += acc[i] * dt;
            }
        }
        out
    }
}

/// Position measurements of `truth` with Gaussian noise of `std` (m), seeded; `std` must be
/// finite and >= 0 (validated with the experiment).
pub fn measure(truth: &[[f64; 6]], std: f64, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x9e37_79b9_7f4a_7c15);
    let n = Normal::new(0.0, std).unwrap_or_else(|_| unreachable!("validated std"));
    truth
        .iter()
        .map(|s| [s[0] + n.sample(&mut rng), s[1] + n.sample(&mut rng)])
        .collect()
}
