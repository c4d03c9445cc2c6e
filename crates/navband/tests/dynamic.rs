//! Moving obstacles in the optimiser: a crossing obstacle in a corridor the band can only clear
//! by timing (waiting), with navband's time derivative and with teb's frozen pose times; the
//! dense check over time on the shipped scenarios.

mod common;

use navband::scenario::file::Scenario;
use navband::teb::{Plan, Status, TebPlanner};
use std::path::Path;

/// A corridor 1.8 m wide along y = 0 from x = -5 to 5 (0.05 m cells), as map_server files.
fn corridor(dir: &Path) {
    let (w, h) = (200usize, 120usize);
    let mut pgm = format!("P5\n{w} {h}\n255\n").into_bytes();
    for row in 0..h {
        // Row 0 is the top (largest y); the origin is (-5, -3).
        let y = -3.0 + (h - 1 - row) as f64 * 0.05 + 0.025;
        for _ in 0..w {
            pgm.push(if y.abs() < 0.9 { 254 } else { 0 });
        }
    }
    std::fs::write(dir.join("corridor.pgm"), pgm).unwrap();
    std::fs::write(
        dir.join("corridor.yaml"),
        "image: corridor.pgm\nresolution: 0.05\norigin: [-5.0, -3.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap();
}

fn crossing(dir: &Path, time_derivative: bool) -> (Plan, Scenario) {
    let text = format!(
        "name = \"crossing\"\nstart = [-4.0, 0.0, 0.0]\ngoal = [4.0, 0.0, 0.0]\nmap = \"corridor.yaml\"\n\
         [[obstacles]]\nposition = [0.0, -3.24]\nvelocity = [0.0, 0.3]\n\
         [planner]\ndynamic_obstacle_time_derivative = {time_derivative}\n"
    );
    let path = dir.join("crossing.toml");
    std::fs::write(&path, text).unwrap();
    let sc = Scenario::load(&path).unwrap();
    let field = sc.distance_field(&path).unwrap();
    let obstacles = sc.predicted_obstacles();
    let req = sc.request(&obstacles, field.as_ref(), &[]);
    let mut planner = TebPlanner::new(sc.planner.clone()).unwrap();
    let mut plan = planner.plan(&req);
    for _ in 0..9 {
        plan = planner.plan(&req);
    }
    (plan, sc)
}

/// The obstacle crosses the corridor at x = 0 at t = 10.8 s, when a band at full speed would be
/// there (it is within 0.5 m of the axis from 9.1 s to 12.5 s); the corridor leaves no
/// room beside it, and 4 m in 9.1 s would need 0.44 m/s (max_vel_x 0.4): the band must wait.
#[test]
fn a_crossing_obstacle_is_cleared_by_waiting_only_with_the_time_derivative() {
    let dir = common::temp_dir("crossing");
    corridor(&dir);
    let (ours, _) = crossing(&dir, true);
    let (frozen, _) = crossing(&dir, false);
    let f = ours.figures;
    eprintln!(
        "with dT derivative: {} {:.2} s, predicted clearance {:.3} m; teb's frozen times: {} {:.2} s, {:.3} m",
        ours.status.as_str(),
        ours.band.duration(),
        f.min_predicted_clearance_m,
        frozen.status.as_str(),
        frozen.band.duration(),
        frozen.figures.min_predicted_clearance_m
    );
    assert_eq!(ours.status, Status::Ok, "{:?}", ours.status);
    assert!(
        f.min_predicted_clearance_m >= 0.99 * 0.5,
        "{}",
        f.min_predicted_clearance_m
    );
    // It waited: x = 0 is passed after the obstacle has gone by (t >= 12 s less the clearance).
    let traj = ours.trajectory();
    let at0 = traj.iter().find(|r| r[1] >= 0.0).unwrap();
    assert!(at0[0] > 10.0, "passes x = 0 at {:.2} s", at0[0]);
    assert!(
        frozen.status != Status::Ok
            || frozen.figures.min_predicted_clearance_m < f.min_predicted_clearance_m
            || frozen.band.duration() > ours.band.duration() + 0.5,
        "teb's frozen pose times did as well"
    );
}
