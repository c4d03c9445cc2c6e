//! The Navigator's command turned into the KS model's inputs: toward its steering angle and
//! speed within the vehicle's bounds, and while a band is followed, within the band's own
//! acceleration limit and rise.

use crate::nav::{Command, Mode};
use crate::scenario::commonroad::vehicle::{CrVehicle, KsState};
use crate::teb::TebParams;

/// The KS inputs (steering rate (rad/s), acceleration (m/s²)) for the Navigator's command `cmd`
/// with the speed `v_cmd` (m/s) it is held to, from `ks`, the acceleration applied the step
/// before being `previous` (m/s²): toward the command's steering angle and speed within the
/// vehicle's bounds, and while a band is followed as [`track_acceleration`] has it.
pub(super) fn ks_inputs(
    v: &CrVehicle,
    ks: &KsState,
    (cmd, v_cmd): (&Command, f64),
    previous: f64,
    p: &TebParams,
    dt: f64,
) -> (f64, f64) {
    let steer = cmd.steering.unwrap_or_else(|| {
        if cmd.v.abs() > 1e-3 {
            (v.wheelbase() * cmd.omega / cmd.v).atan()
        } else {
            ks.steer
        }
    });
    let mut u = v.inputs_toward(ks, steer, v_cmd.max(0.0), dt);
    if matches!(cmd.mode, Mode::Follow { .. } | Mode::Evade { .. }) {
        u.1 = track_acceleration(u.1, previous, p, dt);
    }
    u
}

/// The acceleration (m/s²) applied over a step of `dt` (s) while a band is followed, from the
/// acceleration `wanted` that reaches the commanded speed within the step and the one applied
/// the step before, `previous`: within the band's own limit acc_lim_x, and rising by at most
/// acc_lim_x per band interval (dt_ref) — the band was planned so, and a car that jumps to each
/// cycle's first-interval speed is jerky (the checker's jerk term was 92% of the US101
/// solution's cost). It never brakes harder than `wanted` nor turns a wish to speed up into braking, so it
/// cannot reverse; braking harder than the limit is the safe stop's, which applies the
/// vehicle's full deceleration at once.
fn track_acceleration(wanted: f64, previous: f64, p: &TebParams, dt: f64) -> f64 {
    let lim = p.robot.acc_lim_x;
    let rise = lim / p.trajectory.dt_ref * dt;
    wanted
        .clamp(-lim, lim)
        .min(previous.clamp(-lim, lim) + rise)
        .max(wanted.min(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_followed_band_is_tracked_within_its_acceleration_limit_and_rise() {
        let v = crate::scenario::commonroad::vehicle::vehicle(2).unwrap();
        let p = super::super::car_params(&v, 30.0);
        let (lim, dt) = (p.robot.acc_lim_x, 0.1);
        let rise = lim / p.trajectory.dt_ref * dt;
        // Speeding up from rest: the acceleration rises by `rise` a step up to the limit.
        let mut a = 0.0;
        for k in 1..=10 {
            a = track_acceleration(11.5, a, &p, dt);
            assert!((a - (k as f64 * rise).min(lim)).abs() < 1e-12, "step {k}: {a}");
        }
        // Asked to brake, it brakes at once (up to the limit), never harder than asked.
        assert_eq!(track_acceleration(-2.0, lim, &p, dt), -2.0);
        assert_eq!(track_acceleration(-11.0, lim, &p, dt), -lim);
        // After a full-deceleration safe stop (-11 m/s²), a wish to speed up is not braking.
        assert_eq!(track_acceleration(3.0, -11.0, &p, dt), 0.0);
        assert!((track_acceleration(3.0, -1.0, &p, dt) - 0.0).abs() < 1e-12);
        assert!((track_acceleration(3.0, 0.5, &p, dt) - (0.5 + rise)).abs() < 1e-12);
    }
}
