//! The closed loop on the paper's scenarios: the goal is reached without collision, the driven
//! motion keeps every limit, the ground-truth clearance holds; the same scenario gives the same
//! log; tracked noisy centroids work too; bad scenarios are refused naming the field.

use navband::scenario::file::{PerceptionKind, Scenario};
use navband::sim::run;
use std::path::Path;

fn scenario(name: &str) -> Scenario {
    Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(name)).unwrap()
}

#[test]
fn the_paper_scenarios_are_driven_to_the_goal_within_every_limit() {
    for name in [
        "paper-static.toml",
        "paper-constant-velocity.toml",
        "paper-constant-acceleration.toml",
        "paper-all.toml",
        "test-optim.toml",
        "car-like.toml",
    ] {
        let log = run(&scenario(name), None).unwrap();
        let m = &log.metrics;
        eprintln!(
            "{name}: {} at {:?} s, clearance {:.3} m, path {:.2} m, violation {:.4}, safe stops {}",
            m.outcome, m.time_to_goal_s, m.min_clearance_m, m.path_length_m, m.limit_violation, m.safe_stops
        );
        assert!(m.reached_goal, "{name}: {} ({})", m.outcome, m.reason);
        assert!(!m.collision, "{name}");
        assert!(
            m.min_clearance_m >= 0.49,
            "{name}: ground-truth clearance {}",
            m.min_clearance_m
        );
        assert!(m.limit_violation <= 0.01, "{name}: {}", m.limit_violation);
        // The goal within tolerance at the end.
        let last = log.steps.last().unwrap().state.pose;
        let sc = scenario(name);
        assert!(last.pos().dist(sc.goal_pose().pos()) <= sc.planner.goal_tolerance.xy_goal_tolerance + 0.05);
    }
}

#[test]
fn the_same_scenario_gives_the_same_log() {
    // A compute deadline that cannot bind (an hour per cycle): a run is then a function of the
    // scenario alone, and two runs must agree to the byte.
    let mut sc = scenario("paper-all.toml");
    sc.sim.deadline_ms = 3.6e6;
    let (a, b) = (run(&sc, None).unwrap(), run(&sc, None).unwrap());
    assert_eq!(a.metrics.deadline_stops, 0);
    assert!(a.steps.len() > 100, "{} steps", a.steps.len());
    assert_eq!(a.csv(), b.csv());
    assert_eq!(
        serde_json::to_string(&a.metrics.stop).unwrap(),
        serde_json::to_string(&b.metrics.stop).unwrap()
    );
}

#[test]
fn the_paper_suite_gives_the_same_logs_with_a_loaded_core() {
    // Every paper scenario, ground truth and noisy centroids, once on a quiet machine and once
    // while two threads spin: with a deadline that cannot bind the logs agree to the byte.
    let suite: Vec<Scenario> = [
        "paper-static.toml",
        "paper-constant-velocity.toml",
        "paper-constant-acceleration.toml",
        "paper-all.toml",
    ]
    .iter()
    .flat_map(|name| {
        let mut sc = scenario(name);
        sc.sim.deadline_ms = 1e7;
        let mut noisy = sc.clone();
        noisy.sim.perception = PerceptionKind::Centroids;
        [sc, noisy]
    })
    .collect();
    let logs = |sc: &[Scenario]| -> Vec<String> { sc.iter().map(|s| run(s, None).unwrap().csv()).collect() };
    let quiet = logs(&suite);
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let load: Vec<_> = (0..2)
        .map(|_| {
            let stop = stop.clone();
            std::thread::spawn(move || {
                let mut x = 0u64;
                while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                    x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
                }
                x
            })
        })
        .collect();
    let loaded = logs(&suite);
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    for t in load {
        t.join().unwrap();
    }
    for (k, (a, b)) in quiet.iter().zip(&loaded).enumerate() {
        assert!(a.lines().count() > 100, "{}", suite[k].name);
        assert!(
            a == b,
            "{} ({:?}): the log differs under load",
            suite[k].name,
            suite[k].sim.perception
        );
    }
}

#[test]
fn noisy_centroids_through_the_tracker_reach_the_goal() {
    for name in ["paper-all.toml", "test-optim.toml"] {
        let mut sc = scenario(name);
        sc.sim.perception = PerceptionKind::Centroids;
        sc.sim.noise_std_m = 0.05;
        let m = run(&sc, None).unwrap().metrics;
        eprintln!(
            "{name} (centroids): {} ({}), clearance {:.3} m",
            m.outcome, m.reason, m.min_clearance_m
        );
        assert!(m.reached_goal && !m.collision, "{name}: {} ({})", m.outcome, m.reason);
        // Tracks are born after a few scans and predicted at constant velocity from noisy
        // estimates: the margin shrinks (measured 0.27 m on paper-all) but never closes.
        assert!(m.min_clearance_m > 0.2, "{name}: {}", m.min_clearance_m);
    }
}

#[test]
fn a_noisy_costmap_through_extraction_and_the_tracker_reaches_the_goal() {
    for name in ["paper-static.toml", "test-optim.toml"] {
        let mut sc = scenario(name);
        sc.sim.perception = PerceptionKind::Costmap;
        sc.sim.dropout = 0.1;
        let m = run(&sc, None).unwrap().metrics;
        eprintln!(
            "{name} (costmap): {} ({}), clearance {:.3} m",
            m.outcome, m.reason, m.min_clearance_m
        );
        assert!(m.reached_goal && !m.collision, "{name}: {} ({})", m.outcome, m.reason);
        assert!(m.min_clearance_m > 0.2, "{name}: {}", m.min_clearance_m);
    }
}

#[test]
fn a_blocked_start_and_bad_sim_settings_are_refused_by_name() {
    let base = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-static.toml"))
        .unwrap();
    let blocked = base.replace(
        "position = [-2.0, 0.0]",
        "position = [-4.0, 0.0]\nshape = { type = \"circle\", radius = 0.3 }",
    );
    let sc = Scenario::parse(Path::new("blocked.toml"), &blocked).unwrap();
    match run(&sc, None) {
        Err(e) => assert_eq!(e.field(), "start", "{e}"),
        Ok(log) => panic!("a blocked start ran: {}", log.metrics.outcome),
    }
    let bad = format!("{base}\n[sim]\ncontrol_rate = -1.0\n");
    let e = Scenario::parse(Path::new("bad.toml"), &bad).unwrap_err().to_string();
    assert!(e.contains("sim.control_rate"), "{e}");
    let bad = format!("{base}\n[planner]\nmax_vel_x = -0.4\n");
    let e = Scenario::parse(Path::new("bad.toml"), &bad).unwrap_err().to_string();
    assert!(e.contains("max_vel_x"), "{e}");
}

#[test]
fn a_replay_takes_at_most_1_5_mb_per_simulated_minute_with_five_obstacles() {
    // 20 m at 0.4 m/s among five moving people: about a minute of simulated time.
    let text = r#"
name = "five"
start = [-10.0, 0.0, 0.0]
goal = [10.0, 0.0, 0.0]
[sim]
max_time_s = 90.0
[[obstacles]]
position = [-6.0, 3.0]
velocity = [0.0, -0.3]
[[obstacles]]
position = [-2.0, -3.0]
velocity = [0.0, 0.3]
[[obstacles]]
position = [2.0, 3.0]
velocity = [0.1, -0.3]
[[obstacles]]
position = [6.0, -3.0]
velocity = [-0.1, 0.3]
[[obstacles]]
position = [9.0, 2.0]
velocity = [-0.3, 0.0]
"#;
    let sc = Scenario::parse(Path::new("five.toml"), text).unwrap();
    let log = run(&sc, None).unwrap();
    let html = navband::report::replay::replay_html(&log, &[], 0.0, sc.planner.obstacles.min_obstacle_dist);
    let t = log.steps.last().unwrap().t;
    let per_minute = html.len() as f64 / (t / 60.0);
    eprintln!(
        "replay: {} bytes for {t:.1} s simulated: {:.2} MB per simulated minute",
        html.len(),
        per_minute / 1e6
    );
    assert!(t > 40.0, "the run is too short to measure: {t} s");
    assert!(per_minute <= 1.5e6, "{per_minute} bytes per simulated minute");
    // Coordinates in the frames are written to the millimetre, not to 17 digits.
    let frames = html
        .split("\"frames\":")
        .nth(1)
        .and_then(|r| r.split("\"labels\":").next())
        .unwrap();
    let longest = frames
        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .filter_map(|n| n.split_once('.').map(|(_, d)| d.len()))
        .max()
        .unwrap_or(0);
    assert!(longest <= 3, "a frame number with {longest} decimals");
}
