//! The vehicles of the CommonRoad benchmark and their kinematic single-track model (KS), as the
//! official checker (commonroad-drivability-checker) judges a solution by.
//!
//! The figures are those of the commonroad-vehicle-models package (PyPI
//! `commonroad-vehicle-models` 3.0.2, `vehiclemodels/parameters/parameters_vehicle{1,2,3}.yaml`):
//! length `l`, width `w`, the centre of gravity's distances to the front and rear axle `a`, `b`,
//! `steering.{max, v_max}`, `longitudinal.{a_max, v_max, v_min, v_switch}`. The KS state's
//! position is the rear axle's; a solution's position is the centre of gravity, `b` ahead of it
//! (the checker's `KinematicSingleTrackDynamics` converts so), and the vehicle's rectangle is
//! centred there. The inputs (steering rate, acceleration) are constrained inside the
//! dynamics as the package's `steering_constraints` and `acceleration_constraints` do, and the
//! checker also rejects an input outside the friction circle, a² + (v ψ̇)² > a_max².

use crate::geom::Vec2;

/// A CommonRoad vehicle type's parameters (m, rad, s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrVehicle {
    /// CommonRoad's vehicle type id (1, 2, 3).
    pub id: u8,
    /// Its name (`FORD_ESCORT`, `BMW_320i`, `VW_VANAGON`).
    pub name: &'static str,
    /// Length (m).
    pub length: f64,
    /// Width (m).
    pub width: f64,
    /// Centre of gravity to the front axle (m).
    pub a: f64,
    /// Centre of gravity to the rear axle (m).
    pub b: f64,
    /// Largest steering angle, either way (rad).
    pub steer_max: f64,
    /// Largest steering rate, either way (rad/s).
    pub steer_rate_max: f64,
    /// Largest acceleration magnitude (m/s²).
    pub a_max: f64,
    /// Largest speed (m/s).
    pub v_max: f64,
    /// Smallest speed (m/s, negative: reversing).
    pub v_min: f64,
    /// Above this speed the positive acceleration falls off as a_max v_switch / v (m/s).
    pub v_switch: f64,
}

/// FORD_ESCORT, BMW_320i, VW_VANAGON (parameters_vehicle1/2/3.yaml).
pub const VEHICLES: [CrVehicle; 3] = [
    CrVehicle {
        id: 1,
        name: "FORD_ESCORT",
        length: 4.298,
        width: 1.674,
        a: 0.88392,
        b: 1.50876,
        steer_max: 0.91,
        steer_rate_max: 0.4,
        a_max: 11.5,
        v_max: 45.8,
        v_min: -13.9,
        v_switch: 4.755,
    },
    CrVehicle {
        id: 2,
        name: "BMW_320i",
        length: 4.508,
        width: 1.61,
        a: 1.1561957064,
        b: 1.4227170936,
        steer_max: 1.066,
        steer_rate_max: 0.4,
        a_max: 11.5,
        v_max: 50.8,
        v_min: -13.9,
        v_switch: 7.319,
    },
    CrVehicle {
        id: 3,
        name: "VW_VANAGON",
        length: 4.569,
        width: 1.844,
        a: 1.1507916024,
        b: 1.3211363976,
        steer_max: 1.023,
        steer_rate_max: 0.4,
        a_max: 11.5,
        v_max: 41.7,
        v_min: -11.2,
        v_switch: 7.824,
    },
];

/// The vehicle of type `id` (1, 2 or 3).
pub fn vehicle(id: u8) -> Option<CrVehicle> {
    VEHICLES.iter().copied().find(|v| v.id == id)
}

/// A KS state: rear axle position (m), steering angle δ (rad), speed v (m/s), heading ψ (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct KsState {
    /// Rear axle x (m).
    pub x: f64,
    /// Rear axle y (m).
    pub y: f64,
    /// Steering angle (rad).
    pub steer: f64,
    /// Speed (m/s).
    pub v: f64,
    /// Heading (rad).
    pub psi: f64,
}

/// Substeps of the fourth-order Runge-Kutta integration per input step.
const RK4_SUBSTEPS: usize = 20;
/// Share of a_max the friction circle may use (the rest is room for the checker's rounding).
const FRICTION_SHARE: f64 = 0.98;

impl CrVehicle {
    /// Wheelbase (m).
    pub fn wheelbase(&self) -> f64 {
        self.a + self.b
    }

    /// The KS state of a vehicle whose centre is at `center` (m), heading `psi` (rad).
    pub fn from_center(&self, center: Vec2, psi: f64, v: f64, steer: f64) -> KsState {
        KsState {
            x: center.x - self.b * psi.cos(),
            y: center.y - self.b * psi.sin(),
            steer,
            v,
            psi,
        }
    }

    /// The corners (m) of the vehicle's rectangle about its centre `center` (m), heading
    /// `orientation` (rad).
    pub fn outline(&self, center: Vec2, orientation: f64) -> Vec<Vec2> {
        super::CrShape::Rectangle {
            length: self.length,
            width: self.width,
            center: Vec2::default(),
            orientation: 0.0,
        }
        .placed(center, orientation, 0.0)
    }

    /// The centre (m) of the vehicle in state `s`.
    pub fn center(&self, s: &KsState) -> Vec2 {
        Vec2::new(s.x + self.b * s.psi.cos(), s.y + self.b * s.psi.sin())
    }

    /// The positive acceleration limit at speed `v` (m/s²).
    pub fn accel_limit(&self, v: f64) -> f64 {
        if v > self.v_switch {
            self.a_max * self.v_switch / v
        } else {
            self.a_max
        }
    }

    /// The KS right-hand side with the model's own input constraints.
    fn rhs(&self, s: &[f64; 5], u: (f64, f64)) -> [f64; 5] {
        let (steer, v, psi) = (s[2], s[3], s[4]);
        let max = self.steer_max;
        let sr = if (steer <= -max && u.0 <= 0.0) || (steer >= max && u.0 >= 0.0) {
            0.0
        } else {
            u.0.clamp(-self.steer_rate_max, self.steer_rate_max)
        };
        let acc = if (v <= self.v_min && u.1 <= 0.0) || (v >= self.v_max && u.1 >= 0.0) {
            0.0
        } else {
            u.1.clamp(-self.a_max, self.accel_limit(v))
        };
        [
            v * psi.cos(),
            v * psi.sin(),
            sr,
            acc,
            v / self.wheelbase() * steer.tan(),
        ]
    }

    /// The state after `dt` (s) under the inputs (steering rate (rad/s), acceleration (m/s²))
    /// held over the step, integrated by RK4.
    pub fn step(&self, s: &KsState, u: (f64, f64), dt: f64) -> KsState {
        let mut x = [s.x, s.y, s.steer, s.v, s.psi];
        let h = dt / RK4_SUBSTEPS as f64;
        let add = |a: &[f64; 5], k: &[f64; 5], f: f64| std::array::from_fn::<f64, 5, _>(|i| a[i] + f * k[i]);
        for _ in 0..RK4_SUBSTEPS {
            let k1 = self.rhs(&x, u);
            let k2 = self.rhs(&add(&x, &k1, 0.5 * h), u);
            let k3 = self.rhs(&add(&x, &k2, 0.5 * h), u);
            let k4 = self.rhs(&add(&x, &k3, h), u);
            x = std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        }
        KsState {
            x: x[0],
            y: x[1],
            steer: x[2],
            v: x[3],
            psi: x[4],
        }
    }

    /// The largest steering angle magnitude (rad) at speed `v` that keeps the lateral
    /// acceleration v² tan δ / l within the friction circle's share.
    pub fn steer_limit_at(&self, v: f64) -> f64 {
        let v2 = v * v;
        if v2 < 1e-9 {
            return self.steer_max;
        }
        (FRICTION_SHARE * self.a_max * self.wheelbase() / v2)
            .atan()
            .min(self.steer_max)
    }

    /// The inputs that move `s` toward the steering angle `steer` (rad) and the speed `v`
    /// (m/s) over `dt` (s), within the input bounds, the positive acceleration limit over the
    /// step and the friction circle (the longitudinal share is cut first).
    pub fn inputs_toward(&self, s: &KsState, steer: f64, v: f64, dt: f64) -> (f64, f64) {
        let limit = self.steer_limit_at(s.v.abs().max(v.abs()));
        let steer = steer.clamp(-limit, limit);
        let sr = ((steer - s.steer) / dt).clamp(-self.steer_rate_max, self.steer_rate_max);
        let v_target = v.clamp(self.v_min.max(0.0), self.v_max);
        let top = self
            .accel_limit(s.v.max(v_target))
            .min(self.accel_limit(s.v + self.a_max * dt));
        let mut acc = ((v_target - s.v) / dt).clamp(-self.a_max, top);
        let lat = s.v * s.v / self.wheelbase() * s.steer.tan();
        let room = (FRICTION_SHARE * self.a_max).powi(2) - lat * lat;
        let room = room.max(0.0).sqrt();
        acc = acc.clamp(-room, room);
        (sr, acc)
    }

    /// Whether the inputs `u` at `s` lie within the input bounds and the friction circle (the
    /// checker's test).
    pub fn inputs_feasible(&self, s: &KsState, u: (f64, f64)) -> bool {
        let lat = s.v * s.v / self.wheelbase() * s.steer.tan();
        u.0.abs() <= self.steer_rate_max && u.1.abs() <= self.a_max && u.1 * u.1 + lat * lat <= self.a_max * self.a_max
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_integration_matches_the_closed_form_circle_and_straight_line() {
        let v = vehicle(2).unwrap();
        // Constant steering, constant speed: a circle of radius l / tan δ about the rear axle.
        let s0 = KsState {
            steer: 0.2,
            v: 5.0,
            ..Default::default()
        };
        let mut s = s0;
        for _ in 0..10 {
            s = v.step(&s, (0.0, 0.0), 0.1);
        }
        let r = v.wheelbase() / 0.2f64.tan();
        let psi = 5.0 * 1.0 / r;
        assert!((s.psi - psi).abs() < 1e-9, "{} vs {psi}", s.psi);
        assert!(
            (s.x - r * psi.sin()).abs() < 1e-8 && (s.y - r * (1.0 - psi.cos())).abs() < 1e-8,
            "{s:?}"
        );
        // Above v_switch the acceleration falls off as a_max v_switch / v.
        let fast = KsState {
            v: 20.0,
            ..Default::default()
        };
        let f = v.step(&fast, (0.0, 11.5), 0.01);
        assert!((f.v - 20.0 - 0.01 * 11.5 * 7.319 / 20.0).abs() < 1e-4, "{}", f.v);
        // The steering angle stops at its limit (within the one substep in which it crosses it;
        // without the limit it would reach 1.6 rad).
        let mut s = KsState::default();
        for _ in 0..40 {
            s = v.step(&s, (0.4, 0.0), 0.1);
        }
        assert!(
            (s.steer - 1.066).abs() <= 0.4 * 0.1 / RK4_SUBSTEPS as f64 + 1e-12,
            "{}",
            s.steer
        );
    }

    #[test]
    fn chosen_inputs_respect_the_bounds_and_the_friction_circle() {
        let v = vehicle(1).unwrap();
        let s = KsState {
            v: 25.0,
            steer: 0.01,
            ..Default::default()
        };
        let u = v.inputs_toward(&s, 0.5, 40.0, 0.1);
        assert!(v.inputs_feasible(&s, u), "{u:?}");
        assert!(u.0 <= 0.4 + 1e-12);
        // Braking hard in a turn: the longitudinal share is cut to the circle.
        let u = v.inputs_toward(&s, 0.01, 0.0, 0.1);
        assert!(v.inputs_feasible(&s, u) && u.1 < -5.0, "{u:?}");
        // The centre is b ahead of the rear axle.
        let c = v.center(&v.from_center(Vec2::new(3.0, 4.0), 1.0, 0.0, 0.0));
        assert!(c.dist(Vec2::new(3.0, 4.0)) < 1e-12);
    }
}
