//! Predictors of a person's future positions from the positions observed so far, sampled at a
//! fixed period: what the benchmark in `eval::prediction` scores and what the planner can use.
//!
//! Models ([`Predictor`]):
//! - `cvm`: the published constant-velocity baseline (Schöller et al. 2020): the last observed
//!   displacement repeated. No covariance.
//! - `kf-cv`, `kf-ca`: navband's constant-velocity and constant-acceleration Kalman filters
//!   (the paper's model), born on the first observation (velocity and acceleration 0 with the
//!   tracker's initial deviations), fed every observation, then propagated with their own model;
//!   the covariance is the filter's, propagated.
//! - `acv`, adaptive constant velocity, navband's predictor for people. Two things the plain
//!   baseline ignores:
//!   1. *Position noise.* Second differences of the observed positions have lag-1
//!      autocorrelation −2/3 under white position noise and ≥ 0 under smooth motion. The noise
//!      share ν = clamp(−3ρ/2, 0, 1) of the observed ρ blends the last displacement towards the
//!      mean of the last `smoothing_window` displacements: smooth tracks keep the last
//!      displacement, jittery ones are smoothed.
//!   2. *Heading uncertainty.* A heading that diffuses at rate σ² (rad²/s) moves a walker
//!      forward by only E[cos θ(t)] = exp(−σ² t / 2) of its speed, so the mean position falls
//!      short of the straight line. σ² is a base rate plus `heading_change_gain` times the
//!      variance of the observed heading changes per step (over displacements faster than
//!      `min_speed`), capped.
//!
//!   The prediction is [`crate::obstacle::ObstacleMotion::DiffusingHeading`], the motion the
//!   planner is given. Its covariance is isotropic: the position noise r̂ = (c₀ − 2c₁)/14 per
//!   axis (c₀, c₁: second-difference autocovariances) carried by the estimated velocity,
//!   r̂ (1 + 2h²) after h steps, plus a velocity error σ_v = `velocity_std` + `velocity_std_per_speed` × speed
//!   (σ_v² t²): prediction errors of people grow about linearly with the horizon, and faster for
//!   faster walkers.
//!
//! A prediction allocates nothing; a history of n samples costs O(n + horizon).

use crate::geom::Vec2;
use crate::track::kalman::AxisFilter;
use crate::track::Formulation;
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// A 2-D position covariance (m²).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Cov2 {
    /// Variance along x (m²).
    pub xx: f64,
    /// Covariance of x and y (m²).
    pub xy: f64,
    /// Variance along y (m²).
    pub yy: f64,
}

impl Cov2 {
    /// The squared Mahalanobis distance of the offset `e` (m); infinite when singular.
    pub fn mahalanobis2(&self, e: Vec2) -> f64 {
        let det = self.xx * self.yy - self.xy * self.xy;
        if !(det > 0.0) {
            return f64::INFINITY;
        }
        (self.yy * e.x * e.x - 2.0 * self.xy * e.x * e.y + self.xx * e.y * e.y) / det
    }
}

/// Noise settings of the Kalman filter predictors (the tracker's defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KfParams {
    /// White-acceleration standard deviation (m/s²).
    pub sigma_a: f64,
    /// Standard deviation of an observed position (m).
    pub measurement_std: f64,
    /// Standard deviation of the velocity at birth (m/s).
    pub initial_velocity_std: f64,
    /// Standard deviation of the acceleration at birth (m/s²).
    pub initial_acceleration_std: f64,
}

impl Default for KfParams {
    fn default() -> Self {
        let t = crate::track::TrackerParams::default();
        Self {
            sigma_a: t.sigma_a,
            measurement_std: t.measurement_std,
            initial_velocity_std: t.initial_velocity_std,
            initial_acceleration_std: t.initial_acceleration_std,
        }
    }
}

/// Settings of the adaptive constant-velocity predictor (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AcvParams {
    /// Displacements averaged for a noisy track (samples).
    pub smoothing_window: usize,
    /// Weight of the observed heading-change variance per step in the heading diffusion.
    pub heading_change_gain: f64,
    /// Heading diffusion every walker has (rad²/s).
    pub heading_diffusion: f64,
    /// Largest heading diffusion (rad²/s).
    pub max_heading_diffusion: f64,
    /// Displacements slower than this do not count for heading changes (m/s).
    pub min_speed: f64,
    /// Standard deviation of the velocity the covariance assumes at rest (m/s).
    pub velocity_std: f64,
    /// Its growth with the estimated speed (m/s per m/s).
    pub velocity_std_per_speed: f64,
    /// Smallest position noise assumed (m).
    pub min_measurement_std: f64,
}

impl Default for AcvParams {
    fn default() -> Self {
        Self {
            smoothing_window: 4,
            heading_change_gain: 0.1,
            heading_diffusion: 0.025,
            max_heading_diffusion: 0.5,
            min_speed: 0.05,
            velocity_std: 0.03,
            velocity_std_per_speed: 0.1,
            min_measurement_std: 0.01,
        }
    }
}

impl AcvParams {
    /// The first setting out of its domain, as (field, expected).
    pub fn invalid(&self) -> Option<(&'static str, &'static str)> {
        let nonneg = |v: f64| v >= 0.0 && v.is_finite();
        if !(1..=64).contains(&self.smoothing_window) {
            return Some(("smoothing_window", "a whole number from 1 to 64"));
        }
        for (name, v) in [
            ("heading_change_gain", self.heading_change_gain),
            ("heading_diffusion", self.heading_diffusion),
            ("max_heading_diffusion", self.max_heading_diffusion),
            ("min_speed", self.min_speed),
            ("velocity_std", self.velocity_std),
            ("velocity_std_per_speed", self.velocity_std_per_speed),
            ("min_measurement_std", self.min_measurement_std),
        ] {
            if !nonneg(v) {
                return Some((name, "a finite number >= 0"));
            }
        }
        None
    }
}

/// A prediction model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case")]
pub enum Predictor {
    /// The last observed displacement repeated (the published baseline).
    Cvm,
    /// navband's constant-velocity Kalman filter.
    KfCv(KfParams),
    /// navband's constant-acceleration Kalman filter (the paper's model).
    KfCa(KfParams),
    /// Adaptive constant velocity (navband's predictor for people).
    Acv(AcvParams),
}

impl Predictor {
    /// Every model with its default settings, in the order reports list them.
    pub fn all() -> [Predictor; 4] {
        [
            Self::Cvm,
            Self::KfCv(KfParams::default()),
            Self::KfCa(KfParams::default()),
            Self::Acv(AcvParams::default()),
        ]
    }

    /// The model's name: `cvm`, `kf-cv`, `kf-ca`, `acv`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Cvm => "cvm",
            Self::KfCv(_) => "kf-cv",
            Self::KfCa(_) => "kf-ca",
            Self::Acv(_) => "acv",
        }
    }

    /// The model named `s` with its default settings.
    pub fn named(s: &str) -> Result<Self, String> {
        let all = Self::all();
        let named: Vec<(&str, Predictor)> = all.iter().map(|p| (p.name(), *p)).collect();
        crate::fsio::parse_named(&named, s)
    }

    /// Whether [`Self::predict`] gives a covariance.
    pub fn has_covariance(&self) -> bool {
        !matches!(self, Self::Cvm)
    }

    /// Predicts `positions.len()` samples after the last of `history` (m), sampled every
    /// `period_s` (s); `covariances` (same length, or empty) receives each one's covariance
    /// (zero for `cvm`). An empty history predicts nothing; one sample stays where it is.
    pub fn predict(&self, history: &[Vec2], period_s: f64, positions: &mut [Vec2], covariances: &mut [Cov2]) {
        covariances.iter_mut().for_each(|c| *c = Cov2::default());
        let Some(&last) = history.last() else {
            return;
        };
        if history.len() == 1 {
            positions.iter_mut().for_each(|p| *p = last);
            return;
        }
        match self {
            Self::Cvm => {
                let d = last - history[history.len() - 2];
                for (h, p) in positions.iter_mut().enumerate() {
                    *p = last + d * (h + 1) as f64;
                }
            }
            Self::KfCv(k) => kalman::<2>(k, history, period_s, positions, covariances),
            Self::KfCa(k) => kalman::<3>(k, history, period_s, positions, covariances),
            Self::Acv(a) => acv(a, history, period_s, positions, covariances),
        }
    }
}

fn kalman<const N: usize>(k: &KfParams, history: &[Vec2], dt: f64, positions: &mut [Vec2], cov: &mut [Cov2]) {
    let r = k.measurement_std * k.measurement_std;
    let deviations = [k.measurement_std, k.initial_velocity_std, k.initial_acceleration_std];
    let p0 = SMatrix::<f64, N, N>::from_fn(|i, j| if i == j { deviations[i] * deviations[i] } else { 0.0 });
    let axis = |z0: f64| {
        let x0 = SVector::<f64, N>::from_fn(|i, _| if i == 0 { z0 } else { 0.0 });
        AxisFilter::<N>::new(x0, p0, k.sigma_a, r, Formulation::Standard)
    };
    let (mut fx, mut fy) = (axis(history[0].x), axis(history[0].y));
    for z in &history[1..] {
        // The gate is infinite and the observations finite: a step cannot be rejected.
        let _ = fx.step(dt, z.x);
        let _ = fy.step(dt, z.y);
    }
    for (h, p) in positions.iter_mut().enumerate() {
        fx.predict(dt);
        fy.predict(dt);
        *p = Vec2::new(fx.position(), fy.position());
        if let Some(c) = cov.get_mut(h) {
            *c = Cov2 {
                xx: fx.p[(0, 0)],
                xy: 0.0,
                yy: fy.p[(0, 0)],
            };
        }
    }
}

/// What `acv` estimates from a history: the motion it predicts and the spread about it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AcvEstimate {
    /// The last position (m).
    pub position: Vec2,
    /// Velocity (m/s).
    pub velocity: Vec2,
    /// Heading diffusion (rad²/s).
    pub diffusion: f64,
    /// Position noise per axis r̂ (m²).
    pub position_var: f64,
    /// Velocity variance per axis of the covariance, 2 r̂ / T² + σ_v² (m²/s²).
    pub velocity_var: f64,
}

impl AcvEstimate {
    /// The predicted motion from the last position.
    pub fn motion(&self) -> crate::obstacle::ObstacleMotion {
        crate::obstacle::ObstacleMotion::DiffusingHeading {
            position: self.position,
            velocity: self.velocity,
            diffusion: self.diffusion,
        }
    }
}

/// The `acv` estimate from at least two positions sampled every `dt` (s) (module doc); `None`
/// for a shorter history.
pub fn acv_estimate(a: &AcvParams, history: &[Vec2], dt: f64) -> Option<AcvEstimate> {
    let n = history.len();
    if n < 2 {
        return None;
    }
    let disp = |i: usize| history[i + 1] - history[i];
    // Second-difference autocovariances over both axes (c0 per vector, c1 per lag-1 pair).
    let (mut c0, mut c1, mut prev) = (0.0, 0.0, None::<Vec2>);
    for i in 0..n - 2 {
        let e = disp(i + 1) - disp(i);
        c0 += e.dot(e);
        if let Some(p) = prev {
            c1 += e.dot(p);
        }
        prev = Some(e);
    }
    let m = n - 2;
    let (nu, r) = if m >= 2 && c0 > 1e-18 {
        let (c0, c1) = (c0 / m as f64, c1 / (m - 1) as f64);
        let nu = (-1.5 * c1 / c0).clamp(0.0, 1.0);
        (nu, 0.5 * (c0 - 2.0 * c1) / 14.0)
    } else {
        (0.0, 0.0)
    };
    let r = r.max(a.min_measurement_std * a.min_measurement_std);
    let k = a.smoothing_window.min(n - 1);
    let mut mean = Vec2::default();
    for i in n - 1 - k..n - 1 {
        mean = mean + disp(i);
    }
    let step = disp(n - 2) * (1.0 - nu) + mean * (nu / k as f64);
    // Heading changes between consecutive displacements faster than min_speed.
    let (mut sum, mut count, mut heading) = (0.0, 0usize, None::<f64>);
    for i in 0..n - 1 {
        let d = disp(i);
        if d.norm() <= a.min_speed * dt {
            continue;
        }
        let th = d.angle();
        if let Some(h) = heading {
            let dth = crate::geom::normalize_angle(th - h);
            sum += dth * dth;
            count += 1;
        }
        heading = Some(th);
    }
    let var = if count >= 2 { sum / count as f64 } else { 0.0 };
    let diffusion = (a.heading_change_gain * var / dt + a.heading_diffusion).min(a.max_heading_diffusion);
    let velocity = step * (1.0 / dt);
    let sv = a.velocity_std + a.velocity_std_per_speed * velocity.norm();
    Some(AcvEstimate {
        position: history[n - 1],
        velocity,
        diffusion,
        position_var: r,
        velocity_var: 2.0 * r / (dt * dt) + sv * sv,
    })
}

/// The adaptive constant-velocity prediction (module doc).
fn acv(a: &AcvParams, history: &[Vec2], dt: f64, positions: &mut [Vec2], cov: &mut [Cov2]) {
    let Some(e) = acv_estimate(a, history, dt) else { return };
    let motion = e.motion();
    for (h, p) in positions.iter_mut().enumerate() {
        let t = (h + 1) as f64 * dt;
        *p = motion.position_at(t);
        if let Some(c) = cov.get_mut(h) {
            let var = e.position_var + e.velocity_var * t * t;
            *c = Cov2 {
                xx: var,
                xy: 0.0,
                yy: var,
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(n: usize, v: Vec2, noise: f64) -> Vec<Vec2> {
        // A deterministic alternating jitter: the worst case for the last displacement.
        (0..n)
            .map(|i| v * i as f64 + Vec2::new(0.0, if i % 2 == 0 { noise } else { -noise }))
            .collect()
    }

    fn run(p: &Predictor, h: &[Vec2]) -> (Vec<Vec2>, Vec<Cov2>) {
        let (mut pos, mut cov) = (vec![Vec2::default(); 12], vec![Cov2::default(); 12]);
        p.predict(h, 0.4, &mut pos, &mut cov);
        (pos, cov)
    }

    #[test]
    fn cvm_repeats_the_last_displacement() {
        let h = [Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.5, 0.5)];
        let (p, _) = run(&Predictor::Cvm, &h);
        assert_eq!(p[0], Vec2::new(2.0, 1.0));
        assert_eq!(p[11], Vec2::new(1.5 + 6.0, 0.5 + 6.0));
    }

    #[test]
    fn acv_keeps_a_smooth_line_and_smooths_jitter() {
        let v = Vec2::new(0.5, 0.0);
        let acv = Predictor::Acv(AcvParams::default());
        let (smooth, cov) = run(&acv, &line(8, v, 0.0));
        // Straight at constant speed: only the base heading diffusion shortens the reach.
        let lambda = 0.5 * 0.025;
        let reach = (1.0 - (-lambda * 4.8f64).exp()) / lambda;
        assert!((smooth[11].x - (3.5 + 1.25 * reach)).abs() < 1e-12, "{:?}", smooth[11]);
        assert!(smooth[11].y.abs() < 1e-12);
        assert!(cov.windows(2).all(|w| w[1].xx > w[0].xx && w[1].yy > w[0].yy));
        // Alternating jitter of ±5 cm: the baseline heads off at an angle, acv stays on course.
        let jit = line(8, v, 0.05);
        let (p_acv, _) = run(&acv, &jit);
        let (p_cvm, _) = run(&Predictor::Cvm, &jit);
        let truth_y = 0.0;
        assert!((p_acv[11].y - truth_y).abs() < 0.25 * (p_cvm[11].y - truth_y).abs());
    }

    #[test]
    fn kalman_models_follow_a_line_and_report_growing_variance() {
        let h = line(8, Vec2::new(0.4, 0.2), 0.0);
        for p in [
            Predictor::KfCv(KfParams::default()),
            Predictor::KfCa(KfParams::default()),
        ] {
            let (pos, cov) = run(&p, &h);
            let truth = Vec2::new(0.4, 0.2) * 19.0;
            assert!(pos[11].dist(truth) < 1.5, "{}: {:?}", p.name(), pos[11]);
            assert!(cov[11].xx > cov[0].xx && cov[0].xx > 0.0);
            assert_eq!(cov[5].mahalanobis2(Vec2::default()), 0.0);
        }
    }

    #[test]
    fn short_histories_and_names() {
        for p in Predictor::all() {
            let (pos, _) = run(&p, &[Vec2::new(1.0, 2.0)]);
            assert!(pos.iter().all(|q| *q == Vec2::new(1.0, 2.0)), "{}", p.name());
            let (pos, _) = run(&p, &[Vec2::new(0.0, 0.0), Vec2::new(0.1, 0.0)]);
            assert!(pos.iter().all(|q| q.x.is_finite() && q.y.is_finite()));
            assert_eq!(Predictor::named(p.name()).unwrap(), p);
        }
        assert!(Predictor::named("lstm").unwrap_err().contains("cvm, kf-cv, kf-ca, acv"));
        let bad = AcvParams {
            smoothing_window: 0,
            ..AcvParams::default()
        };
        assert_eq!(bad.invalid().map(|e| e.0), Some("smoothing_window"));
    }
}
