//! The ground truth: obstacles moving by their scenario motion (velocity, acceleration) or by a
//! motion the planner does not assume (bouncing in a box, seeded random velocity changes, a
//! recorded track replayed, a walk through waypoints), integrated at the simulation step (the
//! recorded and walking ones in closed form). A recorded obstacle is present only between its
//! first and last sample.

use crate::geom::Vec2;
use crate::map::DistanceField;
use crate::obstacle::Shape;
use crate::scenario::file::{Scenario, SocialForce, TruthMotion, WalkRepeat};
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

/// One true obstacle.
#[derive(Debug, Clone)]
pub struct TrueObstacle {
    /// Shape about the position.
    pub shape: Shape,
    /// Position (m).
    pub position: Vec2,
    /// Velocity (m/s).
    pub velocity: Vec2,
    /// Acceleration (m/s²).
    pub acceleration: Vec2,
    /// Whether it is in the scene now (a recorded person before or after their track is not).
    pub present: bool,
    /// When it last came into the scene (s; 0 for one present from the start).
    pub appeared_s: f64,
    truth: Option<TruthMotion>,
    rng: Option<rand_chacha::ChaCha8Rng>,
    next_change: f64,
    /// A walking obstacle's path (m); empty for the other motions.
    walk: Vec<Vec2>,
}

impl TrueObstacle {
    /// Bounding radius of the shape (m).
    pub fn radius(&self) -> f64 {
        self.shape.extent()
    }

    /// Whether it moves now.
    pub fn moving(&self) -> bool {
        self.velocity.norm() > 1e-9 || self.acceleration.norm() > 1e-9 || self.truth.is_some()
    }

    /// Puts a walking obstacle where its walk has it at `t` (s).
    fn advance_walk(&mut self, t: f64) {
        if let Some(TruthMotion::Walk {
            speed, repeat, start_s, ..
        }) = &self.truth
        {
            (self.position, self.velocity) = walk_at(&self.walk, *speed, *repeat, *start_s, t);
            self.acceleration = Vec2::default();
        }
    }

    /// A recorded obstacle's position, velocity and presence at `t` (s).
    fn replay(samples: &[[f64; 3]], t: f64) -> (Vec2, Vec2, bool) {
        let at = |k: usize| Vec2::new(samples[k][1], samples[k][2]);
        let n = samples.len();
        if n == 0 {
            return (Vec2::default(), Vec2::default(), false);
        }
        let k = samples.partition_point(|s| s[0] <= t);
        if k == 0 {
            return (at(0), Vec2::default(), false);
        }
        if k == n {
            return (at(n - 1), Vec2::default(), t <= samples[n - 1][0]);
        }
        let (t0, t1) = (samples[k - 1][0], samples[k][0]);
        let v = (at(k) - at(k - 1)) * (1.0 / (t1 - t0));
        (at(k - 1) + v * (t - t0), v, true)
    }
}

/// A walk's position and velocity at `t` (s): standing at `path[0]` until `start_s`, then at
/// `speed` (m/s) along `path` (m), repeated as `repeat` says (a loop's path ends where it began).
fn walk_at(path: &[Vec2], speed: f64, repeat: WalkRepeat, start_s: f64, t: f64) -> (Vec2, Vec2) {
    let length: f64 = path.windows(2).map(|w| w[0].dist(w[1])).sum();
    let Some(&first) = path.first() else {
        return (Vec2::default(), Vec2::default());
    };
    if t <= start_s || !(length > 1e-12) || !(speed > 0.0) {
        return (first, Vec2::default());
    }
    let s = speed * (t - start_s);
    let (mut u, sign) = match repeat {
        WalkRepeat::Once if s >= length => return (path[path.len() - 1], Vec2::default()),
        WalkRepeat::Once => (s, 1.0),
        WalkRepeat::Loop => (s % length, 1.0),
        WalkRepeat::BackAndForth => {
            let u = s % (2.0 * length);
            if u <= length {
                (u, 1.0)
            } else {
                (2.0 * length - u, -1.0)
            }
        }
    };
    for w in path.windows(2) {
        let l = w[0].dist(w[1]);
        if u <= l && l > 0.0 {
            let dir = (w[1] - w[0]) * (1.0 / l);
            return (w[0] + dir * u, dir * (sign * speed));
        }
        u -= l;
    }
    (path[path.len() - 1], Vec2::default())
}

/// The obstacles of a scenario at t = 0.
pub fn obstacles(sc: &Scenario) -> Vec<TrueObstacle> {
    sc.obstacles
        .iter()
        .map(|o| {
            let v = o.velocity.map_or(Vec2::default(), |v| Vec2::new(v[0], v[1]));
            let a = o.acceleration.map_or(Vec2::default(), |a| Vec2::new(a[0], a[1]));
            let rng = match &o.truth {
                Some(TruthMotion::RandomVelocity { seed, .. }) => Some(rand_chacha::ChaCha8Rng::seed_from_u64(*seed)),
                _ => None,
            };
            let next_change = match &o.truth {
                Some(TruthMotion::RandomVelocity { period, .. }) => *period,
                _ => f64::INFINITY,
            };
            let mut ob = TrueObstacle {
                shape: o.shape.clone(),
                position: Vec2::new(o.position[0], o.position[1]),
                velocity: v,
                acceleration: a,
                present: true,
                appeared_s: 0.0,
                truth: o.truth.clone(),
                rng,
                next_change,
                walk: Vec::new(),
            };
            if let Some(TruthMotion::Recorded { samples }) = &o.truth {
                (ob.position, ob.velocity, ob.present) = TrueObstacle::replay(samples, 0.0);
                ob.acceleration = Vec2::default();
            }
            if let Some(path) = o.truth.as_ref().and_then(|m| m.walk_path(o.position)) {
                ob.walk = path;
                ob.advance_walk(0.0);
            }
            ob
        })
        .collect()
}

/// What the people who give way react to.
#[derive(Clone, Copy, Default)]
pub struct Surroundings<'a> {
    /// The robot's position (m) and bounding radius (m).
    pub robot: Option<(Vec2, f64)>,
    /// The walls.
    pub field: Option<&'a DistanceField>,
    /// The social force; None: nobody gives way.
    pub social: Option<&'a SocialForce>,
}

impl TrueObstacle {
    /// Where a walking or recorded obstacle's path has it at `t` (s): position (m), velocity (m/s),
    /// presence; None for the other motions.
    fn intended(&self, t: f64) -> Option<(Vec2, Vec2, bool)> {
        match &self.truth {
            Some(TruthMotion::Recorded { samples }) => Some(Self::replay(samples, t)),
            Some(TruthMotion::Walk {
                speed, repeat, start_s, ..
            }) => {
                let (p, v) = walk_at(&self.walk, *speed, *repeat, *start_s, t);
                Some((p, v, true))
            }
            _ => None,
        }
    }

    /// One social-force step of `dt` (s) toward the path's point `q` moving at `qv` (m/s).
    fn give_way(&mut self, (q, qv): (Vec2, Vec2), dt: f64, around: &Surroundings, f: &SocialForce) {
        // Someone whose path is faster than `max_speed` may keep up with it (Helbing's 1.3).
        let top = f.max_speed.max(1.3 * qv.norm());
        let cap = |v: Vec2| {
            let n = v.norm();
            if n > top {
                v * (top / n)
            } else {
                v
            }
        };
        let desired = cap(qv + (q - self.position) * (1.0 / f.relaxation_s));
        let mut a = (desired - self.velocity) * (1.0 / f.relaxation_s);
        let r = self.radius();
        if let Some((robot, rr)) = around.robot {
            let away = self.position - robot;
            let d = away.norm();
            if d > 1e-9 {
                let n = away * (1.0 / d);
                let heading = if self.velocity.norm() > 1e-6 { self.velocity } else { qv };
                let h = heading.norm();
                // cos of the angle between the heading and the direction to the robot.
                let ahead = if h > 1e-9 { -(heading.dot(n)) / h } else { 1.0 };
                let w = f.anisotropy + (1.0 - f.anisotropy) * 0.5 * (1.0 + ahead);
                a = a + n * (w * f.strength * ((r + rr - d) / f.range).min(50.0).exp());
            }
        }
        if let Some(field) = around.field {
            let (dw, g) = field.query(self.position);
            let gn = g.norm();
            if gn > 1e-9 {
                a = a + g * (f.strength * ((r - dw) / f.range).min(50.0).exp() / gn);
            }
        }
        self.velocity = cap(self.velocity + a * dt);
        self.position = self.position + self.velocity * dt;
        self.acceleration = Vec2::default();
    }
}

/// Advances every obstacle from time `t` (s) by `dt` (s); walking and recorded ones give way
/// by `around.social` when it is set.
pub fn step(obs: &mut [TrueObstacle], t: f64, dt: f64, around: &Surroundings) {
    for o in obs {
        if let (Some(f), Some((q, qv, present))) = (around.social, o.intended(t + dt)) {
            if !present || !o.present {
                // Out of the scene, or just come in: where the path has them.
                if present && !o.present {
                    o.appeared_s = t + dt;
                }
                (o.position, o.velocity, o.present) = (q, qv, present);
            } else {
                o.give_way((q, qv), dt, around, f);
            }
            continue;
        }
        if !o.walk.is_empty() {
            o.advance_walk(t + dt);
            continue;
        }
        if let Some(TruthMotion::Recorded { samples }) = &o.truth {
            let was = o.present;
            (o.position, o.velocity, o.present) = TrueObstacle::replay(samples, t + dt);
            if o.present && !was {
                o.appeared_s = t + dt;
            }
            continue;
        }
        o.position = o.position + o.velocity * dt + o.acceleration * (0.5 * dt * dt);
        o.velocity = o.velocity + o.acceleration * dt;
        match &o.truth {
            Some(TruthMotion::Bounce { min, max }) => {
                let (lo, hi) = (Vec2::new(min[0], min[1]), Vec2::new(max[0], max[1]));
                if (o.position.x < lo.x && o.velocity.x < 0.0) || (o.position.x > hi.x && o.velocity.x > 0.0) {
                    o.velocity.x = -o.velocity.x;
                    o.acceleration.x = -o.acceleration.x;
                }
                if (o.position.y < lo.y && o.velocity.y < 0.0) || (o.position.y > hi.y && o.velocity.y > 0.0) {
                    o.velocity.y = -o.velocity.y;
                    o.acceleration.y = -o.acceleration.y;
                }
            }
            Some(TruthMotion::RandomVelocity {
                period,
                sigma,
                max_speed,
                ..
            }) if t + dt >= o.next_change => {
                o.next_change += period;
                if let (Some(rng), Ok(n)) = (o.rng.as_mut(), Normal::new(0.0, sigma.max(0.0))) {
                    let mut v = o.velocity + Vec2::new(n.sample(rng), n.sample(rng));
                    let s = v.norm();
                    if s > *max_speed && s > 0.0 {
                        v = v * (max_speed / s);
                    }
                    o.velocity = v;
                }
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_recorded_obstacle_is_interpolated_and_present_only_along_its_track() {
        let samples = [[1.0, 0.0, 0.0], [1.4, 0.4, 0.0], [1.8, 0.4, 0.8]];
        let (p, v, present) = TrueObstacle::replay(&samples, 0.5);
        assert!(!present && p == Vec2::new(0.0, 0.0) && v == Vec2::default());
        let (p, v, present) = TrueObstacle::replay(&samples, 1.2);
        assert!(present && (p - Vec2::new(0.2, 0.0)).norm() < 1e-12 && (v - Vec2::new(1.0, 0.0)).norm() < 1e-12);
        let (p, _, present) = TrueObstacle::replay(&samples, 1.8);
        assert!(present && p == Vec2::new(0.4, 0.8));
        assert!(!TrueObstacle::replay(&samples, 1.81).2);
    }

    /// A person walking along y = 0.1 from x = -4 to x = 4 at 1 m/s, past a robot standing at the
    /// origin, with or without giving way; the smallest distance between the centres (m) and
    /// the person's distance from their path at the end (m).
    fn walk_past(social: Option<&SocialForce>) -> (f64, f64) {
        let walk = TruthMotion::Walk {
            points: vec![[4.0, 0.1]],
            speed: 1.0,
            repeat: WalkRepeat::Once,
            start_s: 0.0,
        };
        let mut o = TrueObstacle {
            shape: Shape::Circle { radius: 0.25 },
            position: Vec2::new(-4.0, 0.1),
            velocity: Vec2::default(),
            acceleration: Vec2::default(),
            present: true,
            appeared_s: 0.0,
            walk: walk.walk_path([-4.0, 0.1]).unwrap(),
            truth: Some(walk),
            rng: None,
            next_change: f64::INFINITY,
        };
        let around = Surroundings {
            robot: Some((Vec2::new(0.0, 0.0), 0.3)),
            field: None,
            social,
        };
        let mut nearest = f64::INFINITY;
        let dt = 0.02;
        for i in 0..600 {
            step(std::slice::from_mut(&mut o), i as f64 * dt, dt, &around);
            nearest = nearest.min(o.position.norm());
        }
        (nearest, (o.position.y - 0.1).abs())
    }

    #[test]
    fn a_person_who_gives_way_walks_round_a_standing_robot_and_back_onto_their_path() {
        // Replayed, they walk through the robot (0.1 m between the centres, contact at 0.55 m).
        let (nearest, _) = walk_past(None);
        assert!((nearest - 0.1).abs() < 1e-9, "{nearest}");
        // Giving way (the defaults), they keep 0.15 m off the robot's footprint and end on their
        // path again.
        let f = SocialForce::default();
        let (nearest, off_path) = walk_past(Some(&f));
        assert!(nearest > 0.55 + 0.15, "{nearest}");
        assert!(off_path < 0.05, "{off_path}");
    }

    #[test]
    fn a_walk_stands_then_follows_its_waypoints_and_repeats_as_asked() {
        let path = [Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0), Vec2::new(2.0, 1.0)];
        let close = |a: (Vec2, Vec2), p: Vec2, v: Vec2| (a.0 - p).norm() < 1e-9 && (a.1 - v).norm() < 1e-9;
        // Standing until start_s, then 1 m/s along the first leg.
        assert!(close(
            walk_at(&path, 1.0, WalkRepeat::Once, 1.0, 0.5),
            path[0],
            Vec2::default()
        ));
        assert!(close(
            walk_at(&path, 1.0, WalkRepeat::Once, 1.0, 2.5),
            Vec2::new(1.5, 0.0),
            Vec2::new(1.0, 0.0)
        ));
        // Second leg, then standing at the end.
        assert!(close(
            walk_at(&path, 1.0, WalkRepeat::Once, 0.0, 2.5),
            Vec2::new(2.0, 0.5),
            Vec2::new(0.0, 1.0)
        ));
        assert!(close(
            walk_at(&path, 1.0, WalkRepeat::Once, 0.0, 9.0),
            path[2],
            Vec2::default()
        ));
        // Back and forth: 3 m out, on the way back at 3.5 m.
        let back = walk_at(&path, 1.0, WalkRepeat::BackAndForth, 0.0, 3.5);
        assert!(close(back, Vec2::new(2.0, 0.5), Vec2::new(0.0, -1.0)), "{back:?}");
        assert!(close(
            walk_at(&path, 1.0, WalkRepeat::BackAndForth, 0.0, 7.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 0.0)
        ));
        // A loop closes on its start (the path given with the start appended).
        let ring = [path[0], path[1], path[2], path[0]];
        let l = 3.0 + 5f64.sqrt();
        let p = walk_at(&ring, 0.5, WalkRepeat::Loop, 0.0, 2.0 * (l + 1.0));
        assert!(close(p, Vec2::new(1.0, 0.0), Vec2::new(0.5, 0.0)), "{p:?}");
    }
}
