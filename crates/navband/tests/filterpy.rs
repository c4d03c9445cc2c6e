//! The Kalman filters against filterpy 2.0.0 (Python, in the CI venv): the same measurements,
//! time steps and parameters; state and covariance equal to 1e-9 at every step, for the
//! constant-acceleration and the constant-velocity filter.
//!
//! Python is `$NAVBAND_PYTHON`, else `.venv/bin/python` at the project root (made by `.ci/run`).
//! Without it the test skips, except under CI (`CI=true`), where it fails.

use nalgebra::{SMatrix, SVector};
use navband::track::{AxisFilter, Formulation};
use rand::{Rng, SeedableRng};
use serde_json::json;

mod common;

fn compare<const N: usize>(seed: u64) {
    let Some(py) = common::python() else { return };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let n = 400;
    // Variable time steps and a manoeuvring truth with large noise.
    let dt: Vec<f64> = (0..n).map(|_| rng.random_range(0.05..0.2)).collect();
    let mut t = 0.0;
    let z: Vec<f64> = dt
        .iter()
        .map(|d| {
            t += d;
            3.0 * (0.4 * t).sin() + 0.2 * t + rng.random_range(-0.8..0.8)
        })
        .collect();
    let (sigma_a, r) = (0.7, 0.3);
    let x0 = SVector::<f64, N>::from_fn(|i, _| [0.5, -0.2, 0.1][i]);
    let p0 = SMatrix::<f64, N, N>::from_fn(|i, j| if i == j { [0.3, 2.0, 4.0][i] } else { 0.05 });
    let req = json!({
        "dim": N, "x0": x0.as_slice(), "sigma_a": sigma_a, "r": r, "dt": dt, "z": z,
        "P0": (0..N).map(|i| (0..N).map(|j| p0[(i, j)]).collect::<Vec<_>>()).collect::<Vec<_>>(),
    });
    let want = common::run_reference(&py, "kf_filterpy.py", &req.to_string());
    let mut f = AxisFilter::<N>::new(x0, p0, sigma_a, r, Formulation::Standard);
    for k in 0..n {
        f.step(dt[k], z[k]).unwrap();
        for i in 0..N {
            let wx = want["x"][k][i].as_f64().unwrap();
            assert!(
                (f.x[i] - wx).abs() <= 1e-9 * wx.abs().max(1.0),
                "N={N} step {k} x[{i}]: {} vs {wx}",
                f.x[i]
            );
            for j in 0..N {
                let wp = want["P"][k][i][j].as_f64().unwrap();
                assert!(
                    (f.p[(i, j)] - wp).abs() <= 1e-9 * wp.abs().max(1.0),
                    "N={N} step {k} P[{i}][{j}]"
                );
            }
        }
    }
}

#[test]
fn constant_acceleration_matches_filterpy() {
    compare::<3>(1);
}

#[test]
fn constant_velocity_matches_filterpy() {
    compare::<2>(2);
}
