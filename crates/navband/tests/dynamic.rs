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

/// Plans 10 warm cycles on the corridor with a point obstacle crossing it from (0, `y0`) at
/// 0.3 m/s; the band starts on the corridor's axis (what a global plan gives), so both variants
/// start alike and only the handling of the pose times differs.
fn crossing(dir: &Path, time_derivative: bool, y0: f64) -> Plan {
    let text = format!(
        "name = \"crossing\"\nstart = [-4.0, 0.0, 0.0]\ngoal = [4.0, 0.0, 0.0]\nmap = \"corridor.yaml\"\n\
         [[obstacles]]\nposition = [0.0, {y0}]\nvelocity = [0.0, 0.3]\n\
         [planner]\ndynamic_obstacle_time_derivative = {time_derivative}\n"
    );
    let path = dir.join("crossing.toml");
    std::fs::write(&path, text).unwrap();
    let sc = Scenario::load(&path).unwrap();
    let field = sc.distance_field(&path).unwrap();
    let obstacles = sc.predicted_obstacles();
    let mut req = sc.request(&obstacles, field.as_ref(), &[]);
    let axis = [req.start.pos(), req.goal.pos()];
    req.initial_path = Some(&axis);
    let mut planner = TebPlanner::new(sc.planner.clone()).unwrap();
    let mut plan = planner.plan(&req);
    for _ in 0..9 {
        plan = planner.plan(&req);
    }
    plan
}

/// From y0 = -3 the obstacle crosses x = 0 at t = 10 s, when a band at full speed would be
/// there (it is within 0.5 m of the axis from 8.3 s to 11.7 s, and 4 m in 8.3 s would need
/// 0.48 m/s against max_vel_x 0.4): the band must wait. With the derivative of the clearance with
/// respect to every interval it does; with teb's frozen pose times it does not. Two neighbouring
/// phases are reported beside it (from y0 = -3.5 both variants try to hurry and fail).
#[test]
fn a_crossing_obstacle_is_cleared_by_waiting_only_with_the_time_derivative() {
    let dir = common::temp_dir("crossing");
    corridor(&dir);
    let mut ours_only = 0;
    for y0 in [-2.5, -3.0, -3.5] {
        let ours = crossing(&dir, true, y0);
        let frozen = crossing(&dir, false, y0);
        let ok = |p: &Plan| p.status == Status::Ok;
        eprintln!(
            "y0 {y0}: with dT derivative: {} {:.2} s, predicted clearance {:.3} m; teb's frozen times: {} {:.2} s, {:.3} m",
            ours.status.as_str(),
            ours.band.duration(),
            ours.figures.min_predicted_clearance_m,
            frozen.status.as_str(),
            frozen.band.duration(),
            frozen.figures.min_predicted_clearance_m
        );
        assert!(
            ok(&ours) || !ok(&frozen),
            "y0 {y0}: teb's frozen times found a band, ours did not"
        );
        if ok(&ours) && !ok(&frozen) {
            ours_only += 1;
        }
        if y0 == -3.0 {
            assert_eq!(ours.status, Status::Ok, "{:?}", ours.status);
            assert!(ours.figures.min_predicted_clearance_m >= 0.99 * 0.5);
            // It waited: x = 0 is passed after the obstacle has gone by (11.7 s less the clearance).
            let traj = ours.trajectory();
            let at0 = traj.iter().find(|r| r[1] >= 0.0).unwrap();
            assert!(at0[0] > 10.0, "passes x = 0 at {:.2} s", at0[0]);
        }
    }
    assert!(ours_only >= 1, "teb's frozen pose times did as well on every phase");
}
