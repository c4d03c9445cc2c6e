//! Kalman filters for one axis of an obstacle's motion: constant acceleration (state
//! [p, v, a], the paper's model) and constant velocity ([p, v]), with the piecewise-constant
//! white-acceleration process noise `Q = σ_a² Γ Γᵀ`, `Γ = [Δt²/2, Δt, 1]ᵀ` (CA) or
//! `[Δt²/2, Δt]ᵀ` (CV), over a variable Δt (s).
//!
//! Formulations ([`Formulation`]):
//! - `Standard`: predict with F, update with H = [1 0 0], Joseph-form covariance (stays symmetric
//!   positive semi-definite; the same equations as filterpy's `KalmanFilter`).
//! - `Augmented`: the paper's Table 1 written consistently: the new measurement z(n+1) observes the
//!   *previous* state through H_aug = H F = [1, Δt, Δt²/2], with noise H w(n) + v(n+1) of
//!   variance R_aug = H Q Hᵀ + R, correlated with the process noise by T_aug = Q Hᵀ; the gain for
//!   the new state carries the T_aug term: K = (F Σ H_augᵀ + T_aug) S⁻¹ with
//!   S = H_aug Σ H_augᵀ + R_aug. Algebraically this is the standard filter; see docs/tracking.md.
//! - `AugmentedAsPrinted`: the paper's equations literally (with G = I so that the products are
//!   defined): predict with F, residual against H_aug x(n|n-1), gain (Σ H_augᵀ + T_aug) R_aug⁻¹ and
//!   Σ − K H_aug Σ. Kept to measure what the printed equations do; not for use.
//!
//! A measurement that is not finite, or whose normalised innovation squared exceeds the gate, is
//! rejected with a reason and the filter only predicts.

use nalgebra::{SMatrix, SVector};

/// Which set of equations the filter runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Formulation {
    /// Standard Kalman filter (the default).
    Standard,
    /// The paper's augmented-state filter with correlated noise, consistently derived.
    Augmented,
    /// The paper's augmented equations exactly as printed.
    AugmentedAsPrinted,
}

/// Why a measurement was not used.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum Rejection {
    /// The measurement is NaN or infinite.
    #[error("measurement is not a finite number")]
    NotFinite,
    /// The update would leave a non-finite state or a covariance that is not positive definite
    /// (only the as-printed equations do this); the filter keeps its previous estimate.
    #[error("the filter diverged: the update gave a non-finite state or an indefinite covariance")]
    Diverged,
    /// The normalised innovation squared is beyond the gate.
    #[error("measurement is an outlier: normalised innovation squared {nis:.1} > gate {gate:.1}")]
    Outlier {
        /// y² / S.
        nis: f64,
        /// The gate.
        gate: f64,
    },
}

/// A linear Kalman filter for one axis with N states: N = 3 constant acceleration, N = 2
/// constant velocity.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisFilter<const N: usize> {
    /// State estimate: position (m), velocity (m/s), (acceleration (m/s²)).
    pub x: SVector<f64, N>,
    /// Estimate covariance.
    pub p: SMatrix<f64, N, N>,
    /// Process noise: standard deviation of the white acceleration (m/s²).
    pub sigma_a: f64,
    /// Measurement noise variance (m²).
    pub r: f64,
    /// Equations used.
    pub formulation: Formulation,
    /// Normalised innovation squared above which a measurement is rejected.
    pub gate: f64,
}

/// The constant-acceleration axis filter.
pub type CaFilter = AxisFilter<3>;
/// The constant-velocity axis filter.
pub type CvFilter = AxisFilter<2>;

/// State transition over Δt (s): rows of the Taylor expansion.
pub fn transition<const N: usize>(dt: f64) -> SMatrix<f64, N, N> {
    let mut f = SMatrix::<f64, N, N>::identity();
    for i in 0..N {
        for j in i + 1..N {
            let k = (j - i) as i32;
            let fact = (1..=k).product::<i32>() as f64;
            f[(i, j)] = dt.powi(k) / fact;
        }
    }
    f
}

/// Noise gain Γ = [Δt²/2, Δt, 1] (CA) or [Δt²/2, Δt] (CV): the effect of a unit acceleration
/// held over the step.
pub fn noise_gain<const N: usize>(dt: f64) -> SVector<f64, N> {
    let full = [0.5 * dt * dt, dt, 1.0];
    SVector::<f64, N>::from_fn(|i, _| full[i])
}

/// Process noise Q = σ_a² Γ Γᵀ over Δt (s).
pub fn process_noise<const N: usize>(dt: f64, sigma_a: f64) -> SMatrix<f64, N, N> {
    let g = noise_gain::<N>(dt);
    g * g.transpose() * (sigma_a * sigma_a)
}

impl<const N: usize> AxisFilter<N> {
    /// A filter at `x0` with covariance `p0`.
    pub fn new(x0: SVector<f64, N>, p0: SMatrix<f64, N, N>, sigma_a: f64, r: f64, formulation: Formulation) -> Self {
        Self {
            x: x0,
            p: p0,
            sigma_a,
            r,
            formulation,
            gate: f64::INFINITY,
        }
    }

    /// Observation row H = [1, 0, ...].
    fn h() -> SMatrix<f64, 1, N> {
        SMatrix::<f64, 1, N>::from_fn(|_, j| if j == 0 { 1.0 } else { 0.0 })
    }

    /// Propagates the estimate over Δt (s) without a measurement.
    pub fn predict(&mut self, dt: f64) {
        let f = transition::<N>(dt);
        self.x = f * self.x;
        self.p = f * self.p * f.transpose() + process_noise::<N>(dt, self.sigma_a);
    }

    /// Advances by Δt (s) and incorporates the position measurement `z` (m) taken at the new time.
    /// A rejected measurement leaves the filter predicted only.
    pub fn step(&mut self, dt: f64, z: f64) -> Result<(), Rejection> {
        if !z.is_finite() {
            self.predict(dt);
            return Err(Rejection::NotFinite);
        }
        let f = transition::<N>(dt);
        let q = process_noise::<N>(dt, self.sigma_a);
        let h = Self::h();
        match self.formulation {
            Formulation::Standard => {
                self.predict(dt);
                self.update(z)?;
            }
            Formulation::Augmented => {
                let h_aug = h * f;
                let r_aug = (h * q * h.transpose())[0] + self.r;
                let t_aug = q * h.transpose();
                let y = z - (h_aug * self.x)[0];
                let s = (h_aug * self.p * h_aug.transpose())[0] + r_aug;
                if let Err(e) = self.gate_check(y, s) {
                    self.predict(dt);
                    return Err(e);
                }
                let k = (f * self.p * h_aug.transpose() + t_aug) / s;
                self.x = f * self.x + k * y;
                let p = f * self.p * f.transpose() + q - k * k.transpose() * s;
                self.p = 0.5 * (p + p.transpose());
            }
            Formulation::AugmentedAsPrinted => {
                self.predict(dt);
                let h_aug = h * f;
                let r_aug = (h * q * h.transpose())[0] + self.r;
                let t_aug = q * h.transpose();
                let y = z - (h_aug * self.x)[0];
                self.gate_check(y, (h_aug * self.p * h_aug.transpose())[0] + r_aug)?;
                let k = (self.p * h_aug.transpose() + t_aug) / r_aug;
                let x = self.x + k * y;
                let p = self.p - k * h_aug * self.p;
                let p = 0.5 * (p + p.transpose());
                if !x.iter().chain(p.iter()).all(|v| v.is_finite()) || p.cholesky().is_none() {
                    return Err(Rejection::Diverged);
                }
                self.x = x;
                self.p = p;
            }
        }
        Ok(())
    }

    /// The standard measurement update with position `z` (m) at the filter's current time
    /// (Joseph form); used by [`Self::step`] for the standard formulation and by the tracker.
    pub fn update(&mut self, z: f64) -> Result<(), Rejection> {
        if !z.is_finite() {
            return Err(Rejection::NotFinite);
        }
        let h = Self::h();
        let y = z - (h * self.x)[0];
        let s = self.innovation_variance();
        self.gate_check(y, s)?;
        let k = self.p * h.transpose() / s;
        self.x += k * y;
        let ikh = SMatrix::<f64, N, N>::identity() - k * h;
        self.p = ikh * self.p * ikh.transpose() + k * k.transpose() * self.r;
        Ok(())
    }

    /// Variance of the next position measurement's innovation, H P Hᵀ + r (m²).
    pub fn innovation_variance(&self) -> f64 {
        self.p[(0, 0)] + self.r
    }

    fn gate_check(&self, y: f64, s: f64) -> Result<(), Rejection> {
        let nis = y * y / s;
        if nis > self.gate {
            Err(Rejection::Outlier { nis, gate: self.gate })
        } else {
            Ok(())
        }
    }

    /// Position (m).
    pub fn position(&self) -> f64 {
        self.x[0]
    }
    /// Velocity (m/s).
    pub fn velocity(&self) -> f64 {
        self.x[1]
    }
    /// Acceleration (m/s²) (0 for the constant-velocity filter).
    pub fn acceleration(&self) -> f64 {
        if N > 2 {
            self.x[2]
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    #[test]
    fn q_matches_the_papers_matrix() {
        let dt = 0.1;
        let q = process_noise::<3>(dt, 2.0);
        let want = Matrix3::new(
            dt.powi(4) / 4.0,
            dt.powi(3) / 2.0,
            dt * dt / 2.0,
            dt.powi(3) / 2.0,
            dt * dt,
            dt,
            dt * dt / 2.0,
            dt,
            1.0,
        ) * 4.0;
        assert!((q - want).norm() < 1e-15);
        let f = transition::<3>(dt);
        assert_eq!(f[(0, 2)], dt * dt / 2.0);
        assert_eq!(transition::<2>(dt)[(0, 1)], dt);
    }

    #[test]
    fn consistent_augmented_equals_standard() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let noise = Normal::new(0.0, 0.7).unwrap();
        let p0 = Matrix3::from_diagonal(&Vector3::new(1.0, 4.0, 4.0));
        let mut a = CaFilter::new(Vector3::zeros(), p0, 0.5, 0.49, Formulation::Standard);
        let mut b = CaFilter::new(Vector3::zeros(), p0, 0.5, 0.49, Formulation::Augmented);
        for k in 0..500 {
            let t = k as f64 * 0.1;
            let z = 2.0 * t.sin() + noise.sample(&mut rng);
            let dt = if k % 7 == 0 { 0.15 } else { 0.1 };
            a.step(dt, z).unwrap();
            b.step(dt, z).unwrap();
            assert!((a.x - b.x).norm() < 1e-9, "step {k}: {:?} vs {:?}", a.x, b.x);
            assert!((a.p - b.p).norm() < 1e-9);
        }
    }

    #[test]
    fn covariance_stays_symmetric_positive_definite() {
        let mut f = CaFilter::new(
            Vector3::zeros(),
            Matrix3::identity() * 100.0,
            0.1,
            1e-6,
            Formulation::Standard,
        );
        for k in 0..2000 {
            f.step(0.05, (k as f64 * 0.05).cos()).unwrap();
            assert!((f.p - f.p.transpose()).norm() < 1e-12);
            assert!(f.p.cholesky().is_some(), "not positive definite at step {k}");
        }
    }

    #[test]
    fn bad_measurements_are_rejected_not_absorbed() {
        let mut f = CvFilter::new(
            nalgebra::Vector2::zeros(),
            nalgebra::Matrix2::identity(),
            0.1,
            0.01,
            Formulation::Standard,
        );
        f.gate = 16.0;
        for _ in 0..50 {
            f.step(0.1, 0.0).unwrap();
        }
        let before = f.x;
        assert_eq!(f.step(0.1, f64::NAN), Err(Rejection::NotFinite));
        assert!(matches!(f.step(0.1, 50.0), Err(Rejection::Outlier { .. })));
        assert!(
            (f.x - before).norm() < 1e-9,
            "the estimate did not move towards the outlier"
        );
        assert!(f.x.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn the_printed_gain_overshoots_and_diverges() {
        // One step from a vague prior: the printed gain divides by R_aug alone, so its position
        // component is far above 1 and the covariance update leaves an indefinite matrix.
        let (dt, sigma_a, r) = (0.1, 0.5, 0.25);
        let p0 = Matrix3::identity() * 10.0;
        let f = transition::<3>(dt);
        let q = process_noise::<3>(dt, sigma_a);
        let prior = f * p0 * f.transpose() + q;
        let h_aug = nalgebra::RowVector3::new(1.0, dt, 0.5 * dt * dt);
        let r_aug = q[(0, 0)] + r;
        let k0 = ((prior * h_aug.transpose())[0] + q[(0, 0)]) / r_aug;
        assert!(k0 > 10.0, "{k0}");
        let mut printed = CaFilter::new(Vector3::zeros(), p0, sigma_a, r, Formulation::AugmentedAsPrinted);
        assert_eq!(printed.step(dt, 1.0), Err(Rejection::Diverged));
        assert!(printed.x.iter().all(|v| v.is_finite()));
        let mut g = CaFilter::new(Vector3::zeros(), p0, sigma_a, r, Formulation::Standard);
        g.step(dt, 1.0).unwrap();
        assert!(g.position() > 0.0 && g.position() < 1.0);
    }
}
