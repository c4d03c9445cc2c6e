//! The multi-object tracker with 1000 obstacles at 10 Hz: time per update (gating, clustering,
//! assignment, filter updates, births and deaths) against the 1 ms budget of one update.
//! Run: `cargo bench -p navband --bench tracker`.

use navband::geom::Vec2;
use navband::sim::sensor::CentroidSensor;
use navband::track::{Tracker, TrackerParams};
use rand::{Rng, SeedableRng};
use std::time::Instant;

fn main() {
    let n = 1000;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    // 1000 obstacles spread over 100 m x 100 m, each at its own constant velocity up to 1.5 m/s.
    let objects: Vec<(Vec2, Vec2)> = (0..n)
        .map(|_| {
            let p = Vec2::new(rng.random_range(0.0..100.0), rng.random_range(0.0..100.0));
            let a = rng.random_range(0.0..std::f64::consts::TAU);
            let s = rng.random_range(0.0..1.5);
            (p, Vec2::new(a.cos() * s, a.sin() * s))
        })
        .collect();
    let mut sensor = CentroidSensor::new(0.05, 0.05, 2);
    let mut tracker = Tracker::new(TrackerParams::default());
    let dt = 0.1;
    let mut times = Vec::new();
    for step in 0..300 {
        let t = step as f64 * dt;
        let truth: Vec<(Vec2, f64)> = objects.iter().map(|&(p, v)| (p + v * t, 0.3)).collect();
        let scan = sensor.scan(&truth);
        let t0 = Instant::now();
        tracker.update(dt, &scan);
        let us = t0.elapsed().as_secs_f64() * 1e6;
        if step >= 20 {
            times.push(us);
        }
    }
    times.sort_by(f64::total_cmp);
    let q = |p: f64| navband::stats::percentile(&times, p);
    let confirmed = tracker.confirmed().count();
    println!(
        "tracker, {n} obstacles at 10 Hz, {} timed updates, {confirmed} confirmed tracks at the end",
        times.len()
    );
    println!(
        "per update: median {:.0} us, p90 {:.0} us, p99 {:.0} us, max {:.0} us; median / 1 ms budget = {:.2}",
        q(0.5),
        q(0.9),
        q(0.99),
        times[times.len() - 1],
        q(0.5) / 1000.0
    );
}
