//! A closed loop written against `navband::nav::Navigator`: the code a robot integrator copies.
//! The "robot" here is navband's unicycle model and a person walking across; on a real robot
//! the odometry comes from the wheels and the obstacles from the tracker, and the command goes
//! to the motor controller.
//!
//! `cargo run --release -p navband --example navigator_loop`

use navband::geom::{Pose2, Vec2};
use navband::nav::{Mode, NavParams, Navigator, Odometry};
use navband::obstacle::{ObstacleMotion, PredictedObstacle, Shape};
use navband::teb::TebParams;
use navband::vehicle::model::{step, VehicleState};
use navband::vehicle::{Footprint, Kinematics};
use std::process::ExitCode;

fn main() -> ExitCode {
    let (kin, footprint) = (Kinematics::DiffDrive, Footprint::Circular { radius: 0.2 });
    let params = TebParams::default();
    let limits = params.limits(kin);
    let mut nav = match Navigator::new(params, NavParams::default(), kin, footprint, None) {
        Ok(n) => n,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    if let Err(e) = nav.set_goal(Pose2::new(6.0, 0.0, 0.0)) {
        eprintln!("{e}");
        return ExitCode::from(2);
    }
    let mut robot = VehicleState::default();
    let person = |t: f64| Vec2::new(3.0, -2.0 + 0.4 * t);
    let control_dt = 0.1; // 10 Hz
    for k in 0..600 {
        let now = k as f64 * control_dt;
        // What the robot knows: its odometry, and the person tracked with a velocity.
        let odom = Odometry {
            pose: robot.pose,
            v: robot.v,
            omega: robot.omega,
        };
        let seen = [PredictedObstacle::moving(
            Shape::Circle { radius: 0.3 },
            ObstacleMotion::ConstantVelocity {
                position: person(now),
                velocity: Vec2::new(0.0, 0.4),
            },
        )];
        let cmd = nav.update(now, &odom, &seen);
        if k % 10 == 0 || cmd.is_final() {
            println!(
                "t {now:5.1} s  pose ({:5.2}, {:5.2}, {:5.2})  cmd v {:5.2} omega {:5.2}  {}",
                robot.pose.x,
                robot.pose.y,
                robot.pose.theta,
                cmd.v,
                cmd.omega,
                cmd.mode.name()
            );
        }
        match cmd.mode {
            Mode::Reached => {
                println!("goal reached at {now:.1} s; {:?}", nav.stats());
                return ExitCode::SUCCESS;
            }
            Mode::SafeStop(reason) if cmd.is_final() => {
                println!("stopped: {reason}");
                return ExitCode::from(1);
            }
            _ => {}
        }
        // The motor controller holds the command for the control period.
        for _ in 0..5 {
            robot = step(&robot, (cmd.v, cmd.omega), control_dt / 5.0, kin, &limits);
        }
    }
    println!("not there after 60 s");
    ExitCode::from(1)
}
