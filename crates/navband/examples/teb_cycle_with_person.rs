//! One Timed Elastic Band cycle with a person walking across the robot's way: the obstacle is
//! predicted at constant velocity inside the optimiser, the band is re-timed within the limits
//! and checked at every instant against where the person will be.
//!
//! `cargo run --release -p navband --example teb_cycle_with_person`

use navband::geom::{Pose2, Vec2};
use navband::obstacle::{ObstacleMotion, PredictedObstacle, Shape};
use navband::teb::{Request, Status, TebParams, TebPlanner};
use navband::vehicle::{Footprint, Kinematics};

fn main() {
    // A person 3 m ahead and 2 m to the right, walking left at 0.4 m/s.
    let person = PredictedObstacle::moving(
        Shape::Circle { radius: 0.3 },
        ObstacleMotion::ConstantVelocity {
            position: Vec2::new(3.0, -2.0),
            velocity: Vec2::new(0.0, 0.4),
        },
    );
    let obstacles = [person];
    let mut planner = TebPlanner::new(TebParams::default()).expect("teb's defaults are valid");
    let req = Request::new(Pose2::new(0.0, 0.0, 0.0), Pose2::new(6.0, 0.0, 0.0))
        .with_vehicle(Kinematics::DiffDrive, Footprint::Circular { radius: 0.2 })
        .with_obstacles(&obstacles);
    // A robot plans every cycle from where it is; here the same request, warm-started.
    let mut plan = planner.plan(&req);
    for _ in 0..9 {
        plan = planner.plan(&req);
    }
    let f = plan.figures;
    println!(
        "{}: {} poses over {:.2} s, predicted clearance from the person {:.3} m (needed 0.5 m), limit excess {:.4}",
        plan.status.as_str(),
        plan.band.len(),
        plan.band.duration(),
        f.min_predicted_clearance_m,
        f.limit_violation
    );
    if let Status::Infeasible(why) = plan.status {
        println!("why: {why}");
    }
    let (v, omega, _) = plan.command(Kinematics::DiffDrive);
    println!("command now: v = {v:.3} m/s, omega = {omega:.3} rad/s");
    for [t, x, y, th] in plan.trajectory().into_iter().step_by(8) {
        let p = obstacles[0].at(t);
        println!(
            "  t {t:5.2} s  robot ({x:5.2}, {y:5.2}, {th:5.2})  person ({:5.2}, {:5.2})",
            p.x, p.y
        );
    }
}
