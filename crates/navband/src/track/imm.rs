//! An interacting multiple model (IMM) estimator of a track's planar velocity: two
//! constant-velocity models per axis, a quiet one (little process noise: a walker keeping its
//! pace) and a manoeuvring one (much: a walker changing course), with one pair of mode
//! probabilities shared by both axes (a turn shows on either). Each update mixes the models'
//! estimates by the Markov switching probabilities, runs each model's Kalman filter, weighs the
//! modes by how well each predicted the detection, and combines: the mean is the probability-
//! weighted mean, the covariance the weighted covariances plus the spread of the means (so it is
//! wide exactly while the models disagree, after a change of course).
//!
//! This is what a constant-velocity prediction extrapolates (docs/tracking.md): the quiet model
//! alone is smooth but lags a turn by seconds; the manoeuvring one (and the CA filter's velocity)
//! follows a turn but is too noisy to extrapolate seconds ahead.

use super::kalman::CvFilter;
use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

/// Settings of the IMM velocity estimator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImmParams {
    /// White-acceleration standard deviation of the quiet model (m/s²).
    pub quiet_sigma_a: f64,
    /// White-acceleration standard deviation of the manoeuvring model (m/s²).
    pub manoeuvre_sigma_a: f64,
    /// Mean time spent in the quiet mode before a manoeuvre (s).
    pub quiet_sojourn_s: f64,
    /// Mean duration of a manoeuvre (s).
    pub manoeuvre_sojourn_s: f64,
}

impl Default for ImmParams {
    fn default() -> Self {
        Self {
            quiet_sigma_a: 0.05,
            manoeuvre_sigma_a: 1.0,
            quiet_sojourn_s: 5.0,
            manoeuvre_sojourn_s: 1.0,
        }
    }
}

/// Mode probabilities are kept at least this (a mode never dies out).
const MIN_PROBABILITY: f64 = 1e-6;

/// The estimator's state: per mode (quiet, manoeuvring) and axis (x, y) a CV filter, and the
/// mode probabilities.
#[derive(Debug, Clone, PartialEq)]
pub struct Imm {
    filters: [[CvFilter; 2]; 2],
    mu: [f64; 2],
}

impl Imm {
    /// An estimator at position `z` (m) with the velocity standard deviation `v_std` (m/s),
    /// the measurement variance `r` (m²), started in the quiet mode with probability 0.5.
    pub fn new(z: Vector2<f64>, r: f64, v_std: f64, p: &ImmParams) -> Self {
        let p0 = Matrix2::from_diagonal(&Vector2::new(r, v_std * v_std));
        let axis =
            |i: usize, s: f64| CvFilter::new(Vector2::new(z[i], 0.0), p0, s, r, super::kalman::Formulation::Standard);
        let (q, m) = (p.quiet_sigma_a, p.manoeuvre_sigma_a);
        Self {
            filters: [[axis(0, q), axis(1, q)], [axis(0, m), axis(1, m)]],
            mu: [0.5, 0.5],
        }
    }

    /// Mixes, predicts by `dt` (s) and, when `z` (m) is given, updates and re-weighs the modes.
    pub fn step(&mut self, dt: f64, z: Option<Vector2<f64>>, p: &ImmParams) {
        self.predict(dt, p);
        if let Some(z) = z {
            self.update(z);
        }
    }

    /// Mixes the modes and predicts each by `dt` (s); the mode probabilities become the
    /// predicted ones (what they stay when no detection comes).
    pub fn predict(&mut self, dt: f64, p: &ImmParams) {
        // Switching probabilities over dt: leave a mode at its rate, at most surely.
        let leave = |sojourn: f64| {
            if sojourn > 0.0 {
                (dt / sojourn).clamp(0.0, 1.0)
            } else {
                1.0
            }
        };
        let (lq, lm) = (leave(p.quiet_sojourn_s), leave(p.manoeuvre_sojourn_s));
        let pi = [[1.0 - lq, lq], [lm, 1.0 - lm]];
        let c = [
            pi[0][0] * self.mu[0] + pi[1][0] * self.mu[1],
            pi[0][1] * self.mu[0] + pi[1][1] * self.mu[1],
        ];
        // Mixing: each mode starts from the mixture of both, weighted by how likely each mode
        // was to switch into it.
        let old = self.filters.clone();
        for (j, cj) in c.iter().enumerate() {
            if *cj <= 0.0 {
                continue;
            }
            let w = [pi[0][j] * self.mu[0] / cj, pi[1][j] * self.mu[1] / cj];
            for (a, f) in self.filters[j].iter_mut().enumerate() {
                let x = old[0][a].x * w[0] + old[1][a].x * w[1];
                let mut cov = Matrix2::zeros();
                for (i, wi) in w.iter().enumerate() {
                    let d = old[i][a].x - x;
                    cov += (old[i][a].p + d * d.transpose()) * *wi;
                }
                f.x = x;
                f.p = cov;
            }
        }
        for modes in &mut self.filters {
            for f in modes {
                f.predict(dt);
            }
        }
        self.set_probabilities(c);
    }

    /// Updates every mode with the detection `z` (m) and re-weighs the modes by how likely each
    /// made it. A non-finite detection is ignored.
    pub fn update(&mut self, z: Vector2<f64>) {
        if !(z[0].is_finite() && z[1].is_finite()) {
            return;
        }
        let mut like = [1.0f64; 2];
        for (j, modes) in self.filters.iter_mut().enumerate() {
            for (a, f) in modes.iter_mut().enumerate() {
                let s = f.innovation_variance();
                let y = z[a] - f.position();
                like[j] *= (-0.5 * y * y / s).exp() / (2.0 * std::f64::consts::PI * s).sqrt();
                // The filters' gate is infinite and z is finite: the update succeeds.
                let _ = f.update(z[a]);
            }
        }
        let w = [self.mu[0] * like[0], self.mu[1] * like[1]];
        let total = w[0] + w[1];
        if total.is_finite() && total > 0.0 {
            self.set_probabilities([w[0] / total, w[1] / total]);
        }
    }

    fn set_probabilities(&mut self, mu: [f64; 2]) {
        let m = mu.map(|m| m.clamp(MIN_PROBABILITY, 1.0 - MIN_PROBABILITY));
        let sum = m[0] + m[1];
        self.mu = [m[0] / sum, m[1] / sum];
    }

    /// The combined (position (m), velocity (m/s)) estimate of axis `a` (0: x, 1: y) and its
    /// covariance (the modes' covariances plus the spread of their means).
    pub fn axis(&self, a: usize) -> (Vector2<f64>, Matrix2<f64>) {
        let x = self.filters[0][a].x * self.mu[0] + self.filters[1][a].x * self.mu[1];
        let mut cov = Matrix2::zeros();
        for (i, modes) in self.filters.iter().enumerate() {
            let d = modes[a].x - x;
            cov += (modes[a].p + d * d.transpose()) * self.mu[i];
        }
        (x, cov)
    }

    /// The combined velocity (m/s).
    pub fn velocity(&self) -> Vector2<f64> {
        Vector2::new(self.axis(0).0[1], self.axis(1).0[1])
    }

    /// Probability of the manoeuvring mode.
    pub fn manoeuvre_probability(&self) -> f64 {
        self.mu[1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, Normal};

    /// A walker at 0.5 m/s along x turns to 0.5 m/s along y at 10 s, seen at 10 Hz with
    /// 0.05 m noise; velocity errors of the IMM against its two models run alone.
    fn errors(seed: u64) -> [(f64, f64); 3] {
        let p = ImmParams::default();
        let r = 0.1f64 * 0.1;
        let mut imm = Imm::new(Vector2::zeros(), r, 1.0, &p);
        let mut alone = [p.quiet_sigma_a, p.manoeuvre_sigma_a].map(|s| {
            let q = ImmParams {
                quiet_sigma_a: s,
                manoeuvre_sigma_a: s,
                ..p.clone()
            };
            (Imm::new(Vector2::zeros(), r, 1.0, &q), q)
        });
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let noise = Normal::new(0.0, 0.05).unwrap();
        let dt = 0.1;
        let mut truth = Vector2::zeros();
        // (steady error: 5-10 s and 15-20 s; after the turn: 10-12 s), squared sums and counts.
        let mut acc = [[(0.0, 0); 2]; 3];
        for k in 1..=200 {
            let t = k as f64 * dt;
            let v = if t <= 10.0 {
                Vector2::new(0.5, 0.0)
            } else {
                Vector2::new(0.0, 0.5)
            };
            truth += v * dt;
            let z = truth + Vector2::new(noise.sample(&mut rng), noise.sample(&mut rng));
            imm.step(dt, Some(z), &p);
            for (f, q) in &mut alone {
                f.step(dt, Some(z), q);
            }
            let phase = if (5.0..10.0).contains(&t) || t >= 15.0 {
                0
            } else if t > 10.0 && t <= 12.0 {
                1
            } else {
                continue;
            };
            for (m, est) in [imm.velocity(), alone[0].0.velocity(), alone[1].0.velocity()]
                .iter()
                .enumerate()
            {
                acc[m][phase].0 += (est - v).norm_squared();
                acc[m][phase].1 += 1;
            }
        }
        acc.map(|a| ((a[0].0 / a[0].1 as f64).sqrt(), (a[1].0 / a[1].1 as f64).sqrt()))
    }

    #[test]
    fn the_imm_is_nearly_as_smooth_as_its_quiet_model_and_follows_a_turn_nearly_as_fast_as_its_manoeuvring_one() {
        let mut sum = [(0.0, 0.0); 3];
        for seed in 1..=20 {
            for (s, e) in sum.iter_mut().zip(errors(seed)) {
                s.0 += e.0 / 20.0;
                s.1 += e.1 / 20.0;
            }
        }
        let [imm, quiet, manoeuvre] = sum;
        // Steady walking: the quiet model is the smoothest, the manoeuvring one several times
        // noisier; the IMM stays close to the quiet one.
        assert!(
            quiet.0 < imm.0 && imm.0 < 0.5 * manoeuvre.0,
            "steady: {imm:?} {quiet:?} {manoeuvre:?}"
        );
        // The 2 s after a right-angle turn: the quiet model lags far behind, the IMM follows.
        assert!(
            manoeuvre.1 < imm.1 && imm.1 < 0.6 * quiet.1,
            "turn: {imm:?} {quiet:?} {manoeuvre:?}"
        );
    }

    #[test]
    fn the_combined_covariance_grows_while_the_models_disagree() {
        let p = ImmParams::default();
        let mut imm = Imm::new(Vector2::zeros(), 0.01, 1.0, &p);
        let dt = 0.1;
        for k in 1..=100 {
            imm.step(dt, Some(Vector2::new(0.05 * k as f64, 0.0)), &p);
        }
        let steady = imm.axis(1).1[(1, 1)];
        let quiet_mode = imm.manoeuvre_probability();
        // A sudden change of course: y starts moving at 0.5 m/s; within a second the manoeuvring
        // mode takes over and the velocity covariance widens.
        for k in 1..=10 {
            imm.step(dt, Some(Vector2::new(0.05 * (100 + k) as f64, 0.05 * k as f64)), &p);
        }
        assert!(
            imm.manoeuvre_probability() > 0.5 && quiet_mode < 0.5,
            "{quiet_mode} -> {}",
            imm.manoeuvre_probability()
        );
        assert!(
            imm.axis(1).1[(1, 1)] > 4.0 * steady,
            "{steady} -> {}",
            imm.axis(1).1[(1, 1)]
        );
        let mut m = imm.clone();
        m.step(dt, None, &p);
        assert!(
            m.axis(1).1[(0, 0)] > imm.axis(1).1[(0, 0)],
            "a miss only predicts: the position spreads"
        );
    }
}
