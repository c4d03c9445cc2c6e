//! Vehicle motion models: the unicycle (differential drive) and the kinematic bicycle (car-like,
//! with steering-angle and steering-rate limits), integrated exactly over a step with the
//! commanded speeds reached within the acceleration limits. The model enforces its limits:
//! whatever is commanded, the vehicle never exceeds them. The simulator's plant steps it with the
//! plant's limits; the navigator rolls escape commands out through it with the planner's.

use super::Kinematics;
use crate::geom::{normalize_angle, Pose2};
use serde::{Deserialize, Serialize};

/// The vehicle's state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VehicleState {
    /// Pose (m, rad).
    pub pose: Pose2,
    /// Forward speed (m/s).
    pub v: f64,
    /// Turn rate (rad/s).
    pub omega: f64,
    /// Steering angle (bicycle) (rad).
    pub steer: f64,
}

/// Limits the model enforces (teb's names).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// max_vel_x (m/s).
    pub max_vel_x: f64,
    /// max_vel_x_backwards (m/s).
    pub max_vel_x_backwards: f64,
    /// max_vel_theta (rad/s).
    pub max_vel_theta: f64,
    /// acc_lim_x (m/s²).
    pub acc_lim_x: f64,
    /// acc_lim_theta (rad/s²).
    pub acc_lim_theta: f64,
    /// Largest steering angle (rad) (bicycle).
    pub max_steer: f64,
    /// Largest steering rate (rad/s) (bicycle).
    pub max_steer_rate: f64,
}

impl Limits {
    /// The limits with the steering angle of `kin`: atan(wheelbase / min_turning_radius) for a
    /// car-like vehicle (steering rate 1 rad/s), π/2 for differential drive.
    pub fn new(
        max_vel_x: f64,
        max_vel_x_backwards: f64,
        max_vel_theta: f64,
        acc_lim: (f64, f64),
        kin: Kinematics,
    ) -> Self {
        let max_steer = match kin {
            Kinematics::CarLike {
                min_turning_radius,
                wheelbase,
            } => (wheelbase / min_turning_radius).atan(),
            Kinematics::DiffDrive => std::f64::consts::FRAC_PI_2,
        };
        Self {
            max_vel_x,
            max_vel_x_backwards,
            max_vel_theta,
            acc_lim_x: acc_lim.0,
            acc_lim_theta: acc_lim.1,
            max_steer,
            max_steer_rate: 1.0,
        }
    }
}

fn toward(x: f64, target: f64, max_step: f64) -> f64 {
    x + (target - x).clamp(-max_step, max_step)
}

/// Advances `s` by `dt` (s) under the command (v (m/s), ω (rad/s)); for a bicycle the turn rate
/// is realised through a rate-limited steering angle.
pub fn step(s: &VehicleState, cmd: (f64, f64), dt: f64, kin: Kinematics, lim: &Limits) -> VehicleState {
    let v_cmd = cmd.0.clamp(-lim.max_vel_x_backwards, lim.max_vel_x);
    let v = toward(s.v, v_cmd, lim.acc_lim_x * dt);
    let (omega, steer) = match kin {
        Kinematics::DiffDrive => {
            let w_cmd = cmd.1.clamp(-lim.max_vel_theta, lim.max_vel_theta);
            (toward(s.omega, w_cmd, lim.acc_lim_theta * dt), 0.0)
        }
        Kinematics::CarLike { wheelbase, .. } => {
            let target = if cmd.0.abs() > 1e-6 {
                (wheelbase * cmd.1 / cmd.0).atan()
            } else {
                s.steer
            };
            let target = target.clamp(-lim.max_steer, lim.max_steer);
            let steer = toward(s.steer, target, lim.max_steer_rate * dt);
            // The turn rate follows the steering angle, within the turn-rate and angular
            // acceleration limits; the steering angle is then the one that gives it.
            let w = (v * steer.tan() / wheelbase).clamp(-lim.max_vel_theta, lim.max_vel_theta);
            let w = toward(s.omega, w, lim.acc_lim_theta * dt);
            let steer = if v.abs() > 1e-6 {
                (w * wheelbase / v).atan()
            } else {
                steer
            };
            (w, steer)
        }
    };
    // Exact integration of the arc with the new (v, ω) held over the step.
    let th = s.pose.theta;
    let (x, y) = if omega.abs() < 1e-9 {
        (s.pose.x + v * dt * th.cos(), s.pose.y + v * dt * th.sin())
    } else {
        let r = v / omega;
        let th1 = th + omega * dt;
        (
            s.pose.x + r * (th1.sin() - th.sin()),
            s.pose.y - r * (th1.cos() - th.cos()),
        )
    };
    VehicleState {
        pose: Pose2::new(x, y, normalize_angle(th + omega * dt)),
        v,
        omega,
        steer,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_are_enforced_and_a_circle_closes() {
        let lim = Limits::new(0.4, 0.2, 0.3, (0.5, 0.5), Kinematics::DiffDrive);
        let mut s = VehicleState::default();
        for _ in 0..10 {
            s = step(&s, (5.0, 5.0), 0.1, Kinematics::DiffDrive, &lim);
        }
        assert!((s.v - 0.4).abs() < 1e-12 && (s.omega - 0.3).abs() < 1e-12, "{s:?}");
        // A full circle at v = 0.4, ω = 0.3 returns to where it started it.
        let start = s.pose;
        let n = (std::f64::consts::TAU / 0.3 / 0.01).round() as usize;
        for _ in 0..n {
            s = step(&s, (0.4, 0.3), 0.01, Kinematics::DiffDrive, &lim);
        }
        assert!(s.pose.pos().dist(start.pos()) < 0.01, "{:?} vs {start:?}", s.pose);
        // The bicycle's turn rate follows its steering angle, limited in rate.
        let kin = Kinematics::CarLike {
            min_turning_radius: 1.5,
            wheelbase: 0.5,
        };
        let lim = Limits::new(0.4, 0.2, 0.3, (0.5, 0.5), kin);
        let b = step(
            &VehicleState {
                v: 0.4,
                ..Default::default()
            },
            (0.4, 0.3),
            0.1,
            kin,
            &lim,
        );
        // The steering rate (1 rad/s) would allow 0.1 rad and ω = 0.4 tan(0.1) / 0.5 = 0.080
        // rad/s; the angular acceleration limit (0.5 rad/s² over 0.1 s) holds ω to 0.05 rad/s,
        // and the steering angle is the one that gives it.
        assert!(0.4 * 0.1f64.tan() / 0.5 > 0.05);
        assert!((b.omega - 0.05).abs() < 1e-12, "{}", b.omega);
        assert!((b.steer - (0.05f64 * 0.5 / 0.4).atan()).abs() < 1e-12, "{}", b.steer);
        assert!(b.steer <= 0.1);
    }
}
