//! The simulated plant: the vehicle under the motion model with the plant's limits, the true
//! obstacles moving by their own motion, and what is measured of them every step (ground-truth
//! clearance of the footprint from obstacles and walls, path length, limit excess, the log rows).

use super::log::StepRow;
use super::outcome::SimError;
use super::world::{self, TrueObstacle};
use crate::map::{Costmap, DistanceField};
use crate::nav::{Mode, Odometry};
use crate::scenario::file::Scenario;
use crate::teb::TebParams;
use crate::vehicle::model::{self as vehicle, Limits, VehicleState};
use crate::vehicle::{Footprint, Kinematics};

/// Ground-truth clearance of the footprint at `pose` from the obstacles and walls (m).
fn clearance(fp: &Footprint, pose: crate::geom::Pose2, obs: &[TrueObstacle], field: Option<&DistanceField>) -> f64 {
    let mut c = f64::INFINITY;
    for o in obs.iter().filter(|o| o.present) {
        c = c.min(fp.clearance(pose, &o.shape, o.position).0);
    }
    if let Some(f) = field {
        c = c.min(fp.field_clearance(pose, f).0);
    }
    c
}

/// The simulated world: the vehicle, the true obstacles, and what the run measures of them.
pub(crate) struct Plant<'a> {
    pub(crate) kinematics: Kinematics,
    pub(crate) footprint: &'a Footprint,
    /// The limits the vehicle model enforces (the plant's, which may differ from the planner's).
    pub(crate) limits: Limits,
    /// The planner's limits, against which the driven motion is measured.
    pub(crate) promised: &'a TebParams,
    pub(crate) field: Option<DistanceField>,
    pub(crate) state: VehicleState,
    pub(crate) truth: Vec<TrueObstacle>,
    /// How people give way to the robot, if they do.
    social: Option<crate::scenario::file::SocialForce>,
    pub(crate) dt: f64,
    pub(crate) i: usize,
    pub(crate) steps: Vec<StepRow>,
    pub(crate) min_clear: f64,
    pub(crate) path_len: f64,
    pub(crate) violation: f64,
    /// Time with ground-truth clearance below [`CLOSE_M`] (s).
    pub(crate) close_s: f64,
    /// Which obstacles the footprint touches after the last step (empty: none).
    touching: Vec<bool>,
    /// ... and after the step before.
    touching_before: Vec<bool>,
}

/// Clearance below which the vehicle is too close to an obstacle for comfort, e.g. inside a
/// person's personal space (m).
pub const CLOSE_M: f64 = 0.5;

impl<'a> Plant<'a> {
    /// The world of `sc` at its start, with the walls of `costmap`; refused when the footprint
    /// starts in contact.
    pub(crate) fn new(sc: &'a Scenario, costmap: Option<&Costmap>) -> Result<Self, SimError> {
        let kin = sc.vehicle.kinematics;
        let start = sc.start_pose();
        let mut plant = Plant {
            kinematics: kin,
            footprint: &sc.vehicle.footprint,
            limits: sc.vehicle.plant_limits.unwrap_or_else(|| sc.planner.limits(kin)),
            promised: &sc.planner,
            field: costmap.map(|cm| DistanceField::from_costmap(cm, true)),
            state: VehicleState {
                pose: start,
                v: sc.start_velocity[0],
                omega: sc.start_velocity[1],
                steer: 0.0,
            },
            truth: world::obstacles(sc),
            social: sc.sim.social_force,
            dt: sc.sim.step_s,
            i: 0,
            steps: Vec::new(),
            min_clear: f64::INFINITY,
            path_len: 0.0,
            violation: 0.0,
            close_s: 0.0,
            touching: Vec::new(),
            touching_before: Vec::new(),
        };
        plant.min_clear = clearance(plant.footprint, start, &plant.truth, plant.field.as_ref());
        if plant.min_clear <= 0.0 {
            return Err(SimError::StartBlocked);
        }
        Ok(plant)
    }

    /// Steps the vehicle under `cmd` and the obstacles by dt; the clearance after the step (m).
    pub(crate) fn step(&mut self, cmd: (f64, f64), mode: Mode) -> f64 {
        let t = self.i as f64 * self.dt;
        let next = vehicle::step(&self.state, cmd, self.dt, self.kinematics, &self.limits);
        let p = self.promised;
        let acc = ((next.v - self.state.v) / self.dt).abs();
        let alpha = ((next.omega - self.state.omega) / self.dt).abs();
        let ex = |v: f64, l: f64| if l > 0.0 { (v / l - 1.0).max(0.0) } else { 0.0 };
        self.violation = self
            .violation
            .max(ex(next.v, p.robot.max_vel_x))
            .max(ex(-next.v, p.robot.max_vel_x_backwards))
            .max(ex(next.omega.abs(), p.robot.max_vel_theta))
            .max(ex(acc, p.robot.acc_lim_x))
            .max(ex(alpha, p.robot.acc_lim_theta));
        self.path_len += next.pose.pos().dist(self.state.pose.pos());
        self.state = next;
        let around = world::Surroundings {
            robot: Some((self.state.pose.pos(), self.footprint.bounding_radius())),
            field: self.field.as_ref(),
            social: self.social.as_ref(),
        };
        world::step(&mut self.truth, t, self.dt, &around);
        self.i += 1;
        let c = clearance(self.footprint, self.state.pose, &self.truth, self.field.as_ref());
        let now = if c <= 0.0 {
            let pose = self.state.pose;
            let fp = self.footprint;
            self.truth
                .iter()
                .map(|o| o.present && fp.clearance(pose, &o.shape, o.position).0 <= 0.0)
                .collect()
        } else {
            Vec::new()
        };
        self.touching_before = std::mem::replace(&mut self.touching, now);
        self.steps.push(StepRow {
            t: self.i as f64 * self.dt,
            state: self.state,
            cmd,
            obstacles: self.truth.iter().map(|o| o.position).collect(),
            present: self.truth.iter().map(|o| o.present).collect(),
            mode,
            clearance: c,
        });
        self.min_clear = self.min_clear.min(c);
        if c < CLOSE_M {
            self.close_s += self.dt;
        }
        c
    }

    /// Whether a contact now is the vehicle's doing: it touches a wall, or an obstacle that it
    /// closes on faster than 0.05 m/s and at least as fast as the obstacle closes on it, that
    /// has been in the scene for longer than the vehicle needs to stop (v / acc_lim_x + 0.1 s),
    /// and that appeared no closer than the vehicle, at its speed then, needed to stop in
    /// (v² / (2 acc_lim_x) + 0.1 s · v). A contact is judged when it begins: a replayed person
    /// who walked into the vehicle walks on through it, and the geometry of that overlap says
    /// nothing of fault. A vehicle that stands still, gives way, is run into, or meets a person
    /// appearing next to it or within its braking distance is not at fault.
    pub(crate) fn at_fault(&self) -> bool {
        let pose = self.state.pose;
        if let Some(f) = &self.field {
            if self.footprint.field_clearance(pose, f).0 <= 0.0 {
                return true;
            }
        }
        let now = self.i as f64 * self.dt;
        let stop_s = self.state.v.abs() / self.limits.acc_lim_x.max(1e-9) + 0.1;
        let heading = crate::geom::Vec2::new(pose.theta.cos(), pose.theta.sin());
        let mine = heading * self.state.v;
        self.truth
            .iter()
            .enumerate()
            .filter(|(k, _)| {
                self.touching.get(*k).copied().unwrap_or(false)
                    && !self.touching_before.get(*k).copied().unwrap_or(false)
            })
            .any(|(k, o)| {
                let to = o.position - pose.pos();
                let n = to.norm();
                if !(n > 0.0) || now - o.appeared_s < stop_s || self.appeared_within_braking(k, o) {
                    return false;
                }
                let (closing, theirs) = (mine.dot(to) / n, -o.velocity.dot(to) / n);
                closing > 0.05 && closing >= theirs
            })
    }

    /// Whether obstacle `k` appeared (after the start) closer to the vehicle than it needed, at
    /// its speed then, to stop: v² / (2 acc_lim_x) + 0.1 s · v.
    fn appeared_within_braking(&self, k: usize, o: &TrueObstacle) -> bool {
        // The row of the step after which it was first present (row j is at time (j + 1) dt).
        let j = (o.appeared_s / self.dt).round() as usize;
        let Some(row) = j.checked_sub(1).and_then(|j| self.steps.get(j)) else {
            return false;
        };
        let (Some(&at), Some(true)) = (row.obstacles.get(k), row.present.get(k).copied()) else {
            return false;
        };
        let v = row.state.v.abs();
        let braking = v * v / (2.0 * self.limits.acc_lim_x.max(1e-9)) + 0.1 * v;
        self.footprint.clearance(row.state.pose, &o.shape, at).0 < braking
    }

    pub(crate) fn odometry(&self) -> Odometry {
        Odometry {
            pose: self.state.pose,
            v: self.state.v,
            omega: self.state.omega,
        }
    }

    /// Brings the vehicle to rest within its limits; the time of a collision meanwhile (s)
    /// (with `only_at_fault`, a contact it is not at fault for is no collision).
    pub(crate) fn stop(&mut self, mode: Mode, only_at_fault: bool) -> Option<f64> {
        let mut n = 0;
        while (self.state.v.abs() > 1e-6 || self.state.omega.abs() > 1e-6) && n < 10_000 {
            n += 1;
            if self.step((0.0, 0.0), mode) <= 0.0 && (!only_at_fault || self.at_fault()) {
                return Some(self.i as f64 * self.dt);
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obstacle::Shape;
    use crate::scenario::file::{ObstacleSpec, TruthMotion};
    use std::path::Path;

    /// A robot (radius 0.3 m, 1 m/s, acc_lim_x 1 m/s²) and a person (0.25 m) standing at x who
    /// appears at 0.5 s, when the robot is at 0.5 m.
    fn appearing_at(x: f64) -> Scenario {
        let text = r#"
name = "appears"
start = [0.0, 0.0, 0.0]
goal = [8.0, 0.0, 0.0]
start_velocity = [1.0, 0.0]
[vehicle]
footprint = { type = "circular", radius = 0.3 }
[planner]
max_vel_x = 1.0
acc_lim_x = 1.0
"#;
        let mut sc = Scenario::parse(Path::new("appears.toml"), text).unwrap();
        sc.obstacles.push(ObstacleSpec {
            shape: Shape::Circle { radius: 0.25 },
            position: [x, 0.0],
            velocity: None,
            acceleration: None,
            truth: Some(TruthMotion::Recorded {
                samples: vec![[0.5, x, 0.0], [9.0, x, 0.0]],
            }),
            label: None,
        });
        sc
    }

    /// Drives on at `v` until the footprint touches the person, braking at acc_lim_x from
    /// `brake_at_s` on; whether the contact is the robot's fault.
    fn contact_blamed(sc: &Scenario, brake_at_s: f64) -> bool {
        let mut plant = Plant::new(sc, None).unwrap();
        for _ in 0..1000 {
            let t = plant.i as f64 * plant.dt;
            let v = if t < brake_at_s { 1.0 } else { 0.0 };
            if plant.step((v, 0.0), Mode::Escape) <= 0.0 {
                return plant.at_fault();
            }
        }
        panic!("no contact");
    }

    #[test]
    fn a_person_appearing_within_the_braking_distance_is_not_the_robots_fault() {
        // 1.0 m between centres: 0.45 m to the person's outline, less than the 0.6 m the robot
        // needs to stop from 1 m/s (0.5 m braking + 0.1 s); braking at once, it still touches,
        // at 0.32 m/s 0.68 s later (longer than that speed needs to stop).
        assert!(!contact_blamed(&appearing_at(1.5), 0.5));
        // 2.5 m ahead there was room to stop: driving on into the person is the robot's doing.
        assert!(contact_blamed(&appearing_at(3.0), f64::INFINITY));
    }
}
