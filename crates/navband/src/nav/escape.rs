//! The escape command: when standing still would lose the clearance to an obstacle coming at
//! the robot and no band gets away, a constant command rolled out through the vehicle model may
//! (backing off, turning away).

use crate::map::DistanceField;
use crate::obstacle::PredictedObstacle;
use crate::teb::clearance::dense_predicted_clearance;
use crate::vehicle::model::{self as vehicle, Limits, VehicleState};

/// The constant command (v (m/s), ω (rad/s)) out of backing at max_vel_x_backwards, half and
/// full speed ahead, each straight or turning at ±max_vel_theta, whose roll-out through the
/// vehicle model over `horizon` (s) keeps the largest predicted clearance (m) from the perceived
/// obstacles, with that clearance.
pub(crate) fn escape_command(
    state: &VehicleState,
    horizon: f64,
    kin: crate::vehicle::Kinematics,
    lim: &Limits,
    obstacles: &[PredictedObstacle],
    field: Option<&DistanceField>,
    fp: &crate::vehicle::Footprint,
) -> ((f64, f64), f64) {
    const DT: f64 = 0.05;
    let steps = ((horizon / DT).ceil() as usize).clamp(2, 200);
    let speeds = [-lim.max_vel_x_backwards, 0.5 * lim.max_vel_x, lim.max_vel_x];
    let turns = [-lim.max_vel_theta, 0.0, lim.max_vel_theta];
    let mut best = ((0.0, 0.0), f64::NEG_INFINITY);
    for &v in &speeds {
        for &w in &turns {
            let mut s = *state;
            let mut poses = Vec::with_capacity(steps + 1);
            poses.push(s.pose);
            for _ in 0..steps {
                s = vehicle::step(&s, (v, w), DT, kin, lim);
                poses.push(s.pose);
            }
            let band = crate::teb::Band {
                poses,
                dts: vec![DT; steps],
            };
            let c = dense_predicted_clearance(&band, obstacles, field, fp, DT);
            if c > best.1 {
                best = ((v, w), c);
            }
        }
    }
    best
}
