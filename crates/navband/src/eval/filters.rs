//! The paper's Kalman filter experiments: an obstacle whose truth follows a seeded motion
//! (random velocity reversing at bounds, or triangular velocity modulation), measured with large
//! position noise, estimated per axis by a chosen filter; RMSE of the measurement and of the
//! estimated position, velocity and acceleration.
//!
//! Scenario files are TOML (`scenarios/kf-*.toml`, documented in docs/tracking.md).

use super::truth::measure;
pub use super::truth::Motion;
use crate::track::kalman::{CaFilter, CvFilter, Formulation};
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A filter experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Experiment {
    /// Name used in reports.
    pub name: String,
    /// One sentence for people.
    #[serde(default)]
    pub description: String,
    /// Sampling period (s).
    pub dt: f64,
    /// Number of measurements.
    pub steps: usize,
    /// Seed of the truth and of the measurement noise.
    pub seed: u64,
    /// Initial position (m).
    pub start: [f64; 2],
    /// Standard deviation of the position measurement noise (m).
    pub measurement_std: f64,
    /// Filter process noise: white acceleration standard deviation (m/s²).
    pub sigma_a: f64,
    /// Process noise of the constant-velocity filter (m/s²), which models every manoeuvre as
    /// noise and needs more; `sigma_a` when absent.
    #[serde(default)]
    pub sigma_a_cv: Option<f64>,
    /// The truth's motion.
    pub motion: Motion,
}

/// Why an experiment file is unusable.
pub type ExperimentError = crate::fsio::FileError;

impl Experiment {
    /// The truth of the experiment (see [`Motion::simulate`]).
    pub fn truth(&self) -> Vec<[f64; 6]> {
        self.motion.simulate(self.start, self.dt, self.steps, self.seed)
    }

    /// Its seeded noisy position measurements of `truth` (m).
    pub fn measurements(&self, truth: &[[f64; 6]]) -> Vec<[f64; 2]> {
        measure(truth, self.measurement_std, self.seed)
    }

    /// Reads and validates an experiment file.
    pub fn load(path: &Path) -> Result<Self, ExperimentError> {
        let e: Experiment = crate::fsio::parse_toml(path, &crate::fsio::read_text(path)?)?;
        e.validate(path)?;
        Ok(e)
    }

    /// Checks every value against its domain; `path` names the source in errors.
    pub fn validate(&self, path: &Path) -> Result<(), ExperimentError> {
        let bad = |field: &str, expected: &str| Err(ExperimentError::field(path, field, expected));
        let pos = |v: f64| v.is_finite() && v > 0.0;
        if !pos(self.dt) {
            return bad("dt", "a positive number [s]");
        }
        if self.steps < 2 || self.steps > 10_000_000 {
            return bad("steps", "2..=10000000");
        }
        if !pos(self.measurement_std) {
            return bad("measurement_std", "a positive number [m]");
        }
        if !pos(self.sigma_a) {
            return bad("sigma_a", "a positive number [m/s²]");
        }
        if self.sigma_a_cv.is_some_and(|v| !pos(v)) {
            return bad("sigma_a_cv", "a positive number [m/s²]");
        }
        if !self.start.iter().all(|v| v.is_finite()) {
            return bad("start", "two finite numbers [m]");
        }
        match &self.motion {
            Motion::RandomVelocity {
                axis,
                bounds,
                max_speed,
                max_acc,
                hold,
            } => {
                if axis != "x" && axis != "y" {
                    return bad("motion.axis", "\"x\" or \"y\"");
                }
                if !(bounds[0].is_finite() && bounds[1].is_finite() && bounds[0] < bounds[1]) {
                    return bad("motion.bounds", "[lower, upper] with lower < upper [m]");
                }
                if !pos(*max_speed) || !pos(*max_acc) {
                    return bad("motion.max_speed", "positive max_speed [m/s] and max_acc [m/s²]");
                }
                if !(pos(hold[0]) && hold[1] >= hold[0] && hold[1].is_finite()) {
                    return bad("motion.hold", "[min, max] with 0 < min <= max [s]");
                }
            }
            Motion::Triangular {
                amplitude,
                period,
                phase,
            } => {
                if !amplitude.iter().chain(phase).all(|v| v.is_finite()) || !period.iter().all(|&p| pos(p)) {
                    return bad("motion.period", "finite amplitude and phase, positive period [s]");
                }
            }
        }
        Ok(())
    }
}

/// The paper's three experiments as shipped in `scenarios/` (built into the library so that the
/// main job runs from any folder): `kf-vertical`, `kf-horizontal`, `kf-accelerating`.
pub fn builtin() -> Vec<Experiment> {
    [
        ("kf-vertical.toml", include_str!("../../scenarios/kf-vertical.toml")),
        ("kf-horizontal.toml", include_str!("../../scenarios/kf-horizontal.toml")),
        (
            "kf-accelerating.toml",
            include_str!("../../scenarios/kf-accelerating.toml"),
        ),
    ]
    .into_iter()
    .map(|(name, text)| {
        // The shipped files are checked by the tests; a broken one is a build defect.
        let e: Experiment = toml::from_str(text).unwrap_or_else(|err| panic!("scenarios/{name}: {err}"));
        debug_assert!(e.validate(Path::new(name)).is_ok());
        e
    })
    .collect()
}

/// Which filter an experiment runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FilterKind {
    /// Constant acceleration with a formulation.
    Ca(Formulation),
    /// Constant velocity.
    Cv,
}

/// One sample of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// px, py (m), vx, vy (m/s), ax, ay (m/s²).
    pub truth: [f64; 6],
    /// Measured px, py (m).
    pub measured: [f64; 2],
    /// Estimated px, py, vx, vy, ax, ay.
    pub estimate: [f64; 6],
}

/// Root-mean-square errors per axis [x, y].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rmse {
    /// Of the raw measurement (m).
    pub measured_pos: [f64; 2],
    /// Of the estimated position (m).
    pub pos: [f64; 2],
    /// Of the estimated velocity (m/s).
    pub vel: [f64; 2],
    /// Of the estimated acceleration (m/s²).
    pub acc: [f64; 2],
}

/// A run's figures and series.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunReport {
    /// Measurements processed.
    pub steps: usize,
    /// Sampling period (s).
    pub dt: f64,
    /// Filter process noise (m/s²) (standard deviation).
    pub sigma_a: f64,
    /// Measurement variance (m²).
    pub r: f64,
    /// Errors, over all steps but the first second (the filter's start-up).
    pub rmse: Rmse,
    /// Measurements rejected as outliers or non-finite.
    pub rejected: usize,
    /// Time of the first update the filter refused because it would diverge (s) (the
    /// as-printed equations only); from then on that axis only predicts.
    pub diverged_at_s: Option<f64>,
    /// Every step.
    pub series: Vec<Sample>,
}

enum Pair {
    Ca(CaFilter, CaFilter),
    Cv(CvFilter, CvFilter),
}

/// Runs `filter` over the experiment's seeded truth and measurements.
pub fn run(e: &Experiment, filter: FilterKind) -> RunReport {
    let truth = e.truth();
    let meas = e.measurements(&truth);
    let r = e.measurement_std * e.measurement_std;
    let sigma_a = match filter {
        FilterKind::Cv => e.sigma_a_cv.unwrap_or(e.sigma_a),
        FilterKind::Ca(_) => e.sigma_a,
    };
    // Start at the first measurement with a vague velocity/acceleration prior.
    let mut pair = match filter {
        FilterKind::Ca(f) => {
            let mk = |z: f64| {
                CaFilter::new(
                    Vector3::new(z, 0.0, 0.0),
                    Matrix3::from_diagonal(&Vector3::new(r, 4.0, 4.0)),
                    e.sigma_a,
                    r,
                    f,
                )
            };
            Pair::Ca(mk(meas[0][0]), mk(meas[0][1]))
        }
        FilterKind::Cv => {
            let mk = |z: f64| {
                let sa = e.sigma_a_cv.unwrap_or(e.sigma_a);
                CvFilter::new(
                    Vector2::new(z, 0.0),
                    Matrix2::from_diagonal(&Vector2::new(r, 4.0)),
                    sa,
                    r,
                    Formulation::Standard,
                )
            };
            Pair::Cv(mk(meas[0][0]), mk(meas[0][1]))
        }
    };
    let mut series = Vec::with_capacity(e.steps);
    let mut rejected = 0;
    let mut diverged_at_s = None;
    for k in 0..e.steps {
        if k > 0 {
            let z = meas[k];
            let res = match &mut pair {
                Pair::Ca(a, b) => [a.step(e.dt, z[0]), b.step(e.dt, z[1])],
                Pair::Cv(a, b) => [a.step(e.dt, z[0]), b.step(e.dt, z[1])],
            };
            for r in res {
                match r {
                    Ok(()) => {}
                    Err(crate::track::Rejection::Diverged) => {
                        diverged_at_s.get_or_insert(k as f64 * e.dt);
                    }
                    Err(_) => rejected += 1,
                }
            }
        }
        let est = match &pair {
            Pair::Ca(a, b) => [
                a.position(),
                b.position(),
                a.velocity(),
                b.velocity(),
                a.acceleration(),
                b.acceleration(),
            ],
            Pair::Cv(a, b) => [a.position(), b.position(), a.velocity(), b.velocity(), 0.0, 0.0],
        };
        series.push(Sample {
            t: k as f64 * e.dt,
            truth: truth[k],
            measured: meas[k],
            estimate: est,
        });
    }
    let rmse = rmse_of(&series, ((1.0 / e.dt).ceil() as usize).min(e.steps - 1));
    RunReport {
        steps: e.steps,
        dt: e.dt,
        sigma_a,
        r,
        rmse,
        rejected,
        diverged_at_s,
        series,
    }
}

/// RMSE of the measurement and of the estimates over `series` after its first `skip` samples.
fn rmse_of(series: &[Sample], skip: usize) -> Rmse {
    let rms = |f: &dyn Fn(&Sample) -> f64| -> f64 {
        let v: Vec<f64> = series[skip..].iter().map(f).collect();
        (v.iter().map(|d| d * d).sum::<f64>() / v.len() as f64).sqrt()
    };
    Rmse {
        measured_pos: [
            rms(&|s| s.measured[0] - s.truth[0]),
            rms(&|s| s.measured[1] - s.truth[1]),
        ],
        pos: [
            rms(&|s| s.estimate[0] - s.truth[0]),
            rms(&|s| s.estimate[1] - s.truth[1]),
        ],
        vel: [
            rms(&|s| s.estimate[2] - s.truth[2]),
            rms(&|s| s.estimate[3] - s.truth[3]),
        ],
        acc: [
            rms(&|s| s.estimate[4] - s.truth[4]),
            rms(&|s| s.estimate[5] - s.truth[5]),
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario(name: &str) -> Experiment {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(name);
        Experiment::load(&p).unwrap()
    }

    #[test]
    fn paper_experiments_reduce_position_error_below_0_6_of_the_measurement() {
        for name in ["kf-vertical.toml", "kf-horizontal.toml", "kf-accelerating.toml"] {
            let e = scenario(name);
            for f in [
                FilterKind::Ca(Formulation::Standard),
                FilterKind::Ca(Formulation::Augmented),
                FilterKind::Cv,
            ] {
                let r = run(&e, f);
                for axis in 0..2 {
                    let ratio = r.rmse.pos[axis] / r.rmse.measured_pos[axis];
                    assert!(ratio <= 0.6, "{name} {f:?} axis {axis}: ratio {ratio:.3}");
                }
                assert_eq!(r.rejected, 0);
                assert!(r.diverged_at_s.is_none());
            }
            // The printed equations diverge; the run reports it instead of producing NaN.
            let r = run(&e, FilterKind::Ca(Formulation::AugmentedAsPrinted));
            assert!(r.diverged_at_s.is_some(), "{name}");
            assert!(r.series.iter().all(|s| s.estimate.iter().all(|v| v.is_finite())));
        }
    }

    #[test]
    fn builtin_experiments_are_the_shipped_files() {
        let b = builtin();
        assert_eq!(b.len(), 3);
        assert_eq!(b[0], scenario("kf-vertical.toml"));
        assert_eq!(b[2], scenario("kf-accelerating.toml"));
    }

    #[test]
    fn truth_respects_bounds_and_runs_repeat() {
        let e = scenario("kf-vertical.toml");
        let t = e.truth();
        assert!(
            t.iter().all(|s| (-3.05..=3.05).contains(&s[1]) && s[0] == 4.0),
            "bounds"
        );
        assert!(t.iter().all(|s| s[5].abs() <= 0.8 + 1e-12));
        assert_eq!(run(&e, FilterKind::Cv), run(&e, FilterKind::Cv));
        let a = scenario("kf-accelerating.toml").truth();
        // Triangular velocity: acceleration is piecewise constant at ±4 A / T.
        assert!(a.iter().skip(1).all(|s| (s[4].abs() - 0.4).abs() < 1e-12));
    }

    #[test]
    fn invalid_files_name_the_field() {
        let d = std::env::temp_dir().join(format!("navband-kf-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let base =
            std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/kf-vertical.toml"))
                .unwrap();
        for (from, to, needle) in [
            ("dt = 0.1", "dt = -0.1", "`dt`"),
            ("measurement_std = 0.5", "measurement_std = nan", "`measurement_std`"),
            ("axis = \"y\"", "axis = \"z\"", "motion.axis"),
            ("seed = 1", "seed = 1\nspeed = 3", "speed"),
        ] {
            let f = d.join("bad.toml");
            std::fs::write(&f, base.replace(from, to)).unwrap();
            let e = Experiment::load(&f).unwrap_err().to_string();
            assert!(e.contains("bad.toml") && e.contains(needle), "{e}");
        }
        std::fs::remove_dir_all(&d).unwrap();
    }
}
