//! Closed-loop speed: each paper scenario driven at 10 Hz with the homotopy planner (5 classes),
//! simulated time over wall time (the real-time factor; the issue asks for 200x); and batch
//! throughput of 12 seeded random scenarios with 1 and with 2 worker threads (the peer in the
//! same run is the 1-thread batch). Run: `cargo bench -p navband --bench closed_loop`.

use navband::scenario::file::Scenario;
use navband::sim::batch::{run_all, Job};
use std::path::Path;
use std::time::Instant;

fn main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    println!(
        "{:<30} {:>10} {:>10} {:>12}",
        "scenario", "driven_s", "wall_s", "real_time_x"
    );
    for name in [
        "paper-static",
        "paper-constant-velocity",
        "paper-constant-acceleration",
        "paper-all",
        "test-optim",
    ] {
        let sc = Scenario::load(&dir.join(format!("{name}.toml"))).expect("shipped scenario");
        let t0 = Instant::now();
        let log = navband::sim::run(&sc, None).expect("runs");
        let wall = t0.elapsed().as_secs_f64();
        let driven = log.steps.last().map_or(0.0, |r| r.t);
        println!("{name:<30} {driven:>10.2} {wall:>10.3} {:>12.1}", driven / wall);
    }
    let jobs: Vec<Job> = (0..12).map(|i| (navband::sim::random::scenario(7, i), None)).collect();
    let mut times = Vec::new();
    for threads in [1, 2] {
        let t0 = Instant::now();
        let m = run_all(&jobs, threads, &|| {});
        let wall = t0.elapsed().as_secs_f64();
        let reached = m.iter().filter(|m| m.reached_goal).count();
        println!("batch of 12 random scenarios, {threads} thread(s): {wall:.2} s ({reached} reached the goal)");
        times.push(wall);
    }
    println!("batch speed-up 2 threads / 1 thread: {:.2}x", times[0] / times[1]);
}
