//! The escape command: when standing still would lose the clearance to an obstacle coming at
//! the robot and no band gets away, a constant command rolled out through the vehicle model may
//! (backing off, turning away, or turning and driving off ahead when the threat is faster than
//! the robot backs).

use crate::map::DistanceField;
use crate::obstacle::PredictedObstacle;
use crate::teb::clearance::dense_predicted_clearance;
use crate::vehicle::model::{self as vehicle, Limits, VehicleState};

/// Step of the roll-out (s).
const DT: f64 = 0.05;

/// What an escape roll-out is checked against.
pub(crate) struct Scene<'a> {
    /// The robot's kinematics.
    pub(crate) kinematics: crate::vehicle::Kinematics,
    /// Limits of its motion model.
    pub(crate) limits: &'a Limits,
    /// The perceived obstacles.
    pub(crate) obstacles: &'a [PredictedObstacle],
    /// The map's walls.
    pub(crate) field: Option<&'a DistanceField>,
    /// The footprint.
    pub(crate) footprint: &'a crate::vehicle::Footprint,
}

/// The predicted clearance (m) of holding the constant command (v (m/s), ω (rad/s)) from
/// `state` for `horizon` (s), rolled out through the vehicle model.
pub(crate) fn rollout_clearance(state: &VehicleState, command: (f64, f64), horizon: f64, scene: &Scene) -> f64 {
    let steps = ((horizon / DT).ceil() as usize).clamp(2, 200);
    let mut s = *state;
    let mut poses = Vec::with_capacity(steps + 1);
    poses.push(s.pose);
    for _ in 0..steps {
        s = vehicle::step(&s, command, DT, scene.kinematics, scene.limits);
        poses.push(s.pose);
    }
    let band = crate::teb::Band {
        poses,
        dts: vec![DT; steps],
    };
    dense_predicted_clearance(&band, scene.obstacles, scene.field, scene.footprint, DT)
}

/// The constant command (v (m/s), ω (rad/s)) out of backing at max_vel_x_backwards, half and
/// full speed ahead, each straight or turning at ±max_vel_theta, whose roll-out over `horizon`
/// (s) keeps the largest predicted clearance (m) from the perceived obstacles, with that
/// clearance.
pub(crate) fn escape_command(state: &VehicleState, horizon: f64, scene: &Scene) -> ((f64, f64), f64) {
    let lim = scene.limits;
    let speeds = [-lim.max_vel_x_backwards, 0.5 * lim.max_vel_x, lim.max_vel_x];
    let turns = [-lim.max_vel_theta, 0.0, lim.max_vel_theta];
    let mut best = ((0.0, 0.0), f64::NEG_INFINITY);
    for &v in &speeds {
        for &w in &turns {
            let c = rollout_clearance(state, (v, w), horizon, scene);
            if c > best.1 {
                best = ((v, w), c);
            }
        }
    }
    best
}
