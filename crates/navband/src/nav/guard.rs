//! The braking guard, the last check on every moving command: the robot must be able to stop
//! short of every perceived obstacle where it is now. The command's arc (its curvature held) is
//! swept from the robot's pose; the free length is how far the footprint gets before it comes
//! within braking_guard_margin_m of an obstacle's current outline (or, already that close, before
//! it closes in on it). The command is scaled down, speed and turn rate together so that the arc
//! stays the same, until the distance driven over one control period plus the braking distance
//! at acc_lim_x fits in the free length. Moving obstacles are checked a second time along their
//! predicted motion: over the command and the braking that follows it, the robot must not come
//! within the margin of where a person is predicted to be, closer than it would be standing still
//! where it is. A person who walks into a robot that stopped is their doing; a robot that drives
//! into someone is not.

use crate::geom::Pose2;
use crate::obstacle::PredictedObstacle;
use crate::vehicle::Footprint;

/// Arc-length step of the sweep (m).
const SWEEP_DS: f64 = 0.02;
/// Already within the margin, the sweep is blocked where it has lost clearance faster than this
/// share of the length driven (an approach steeper than about 6°): sliding past an obstacle is
/// not driving into it, and no series of short moves closes in by more than this share.
const INSIDE_SLOPE: f64 = 0.1;
/// ... or where it comes this close (m).
const INSIDE_FLOOR_M: f64 = 0.01;
/// Bisection steps on the speed scale.
const BISECTION_STEPS: usize = 16;
/// Time step of the check against predicted motion (s).
const PREDICTED_DT: f64 = 0.05;

/// What the guard checks a command against.
pub(crate) struct Guard<'a> {
    /// The robot's footprint.
    pub(crate) footprint: &'a Footprint,
    /// The perceived obstacles; only their current positions count.
    pub(crate) obstacles: &'a [PredictedObstacle],
    /// Clearance kept at rest from an obstacle's outline (m).
    pub(crate) margin_m: f64,
    /// Deceleration the robot brakes with (m/s²): acc_lim_x.
    pub(crate) decel: f64,
    /// Time until the next command (s).
    pub(crate) period_s: f64,
}

/// The pose after holding (v (m/s), ω (rad/s)) for `t` (s) from `p`.
fn arc(p: Pose2, v: f64, w: f64, t: f64) -> Pose2 {
    let th = p.theta + w * t;
    if w.abs() < 1e-9 {
        Pose2::new(p.x + v * t * p.theta.cos(), p.y + v * t * p.theta.sin(), th)
    } else {
        let r = v / w;
        Pose2::new(
            p.x + r * (th.sin() - p.theta.sin()),
            p.y - r * (th.cos() - p.theta.cos()),
            th,
        )
    }
}

/// The speed profile of a command: from `u0` (m/s) told `u` (m/s) for `period` (s), reached at
/// `a` (m/s²), then braking at `a` to rest.
#[derive(Debug, Clone, Copy)]
struct Profile {
    u0: f64,
    a: f64,
    period: f64,
    /// +1 speeding up, -1 slowing down.
    sign: f64,
    /// End of the ramp toward `u` (s).
    t1: f64,
    /// Speed held from `t1` to `period` (m/s).
    held: f64,
}

impl Profile {
    fn new(u0: f64, u: f64, a: f64, period: f64) -> Self {
        let t1 = ((u - u0).abs() / a).min(period);
        let sign = if u >= u0 { 1.0 } else { -1.0 };
        let held = u0 + sign * a * t1;
        Self {
            u0,
            a,
            period,
            sign,
            t1,
            held,
        }
    }

    /// When the robot is at rest (s).
    fn rest_s(&self) -> f64 {
        self.period + self.held / self.a
    }

    /// Arc length covered after `t` (s) (m).
    fn travelled(&self, t: f64) -> f64 {
        let ramp = |t: f64| self.u0 * t + self.sign * 0.5 * self.a * t * t;
        if t <= self.t1 {
            return ramp(t);
        }
        let held = ramp(self.t1) + self.held * (t.min(self.period) - self.t1);
        let tb = (t - self.period).clamp(0.0, self.held / self.a);
        held + self.held * tb - 0.5 * self.a * tb * tb
    }
}

/// Distance (m) the robot covers, in the command's direction, from speed `u0` (m/s) when told
/// `u` (m/s) for `period` (s) and then to stop, braking at `a` (m/s²).
fn stopping_distance(u0: f64, u: f64, a: f64, period: f64) -> f64 {
    let p = Profile::new(u0, u, a, period);
    p.travelled(p.rest_s())
}

impl Guard<'_> {
    /// The smallest clearance (m) of the footprint at `pose` from the obstacles where they are.
    fn clearance(&self, pose: Pose2) -> f64 {
        self.obstacles
            .iter()
            .map(|o| self.footprint.clearance(pose, &o.shape, o.position).0)
            .fold(f64::INFINITY, f64::min)
    }

    /// How far (m) along the arc of (v, ω) from `pose` the footprint gets before it is blocked,
    /// looked for up to `reach` (m).
    fn free_length(&self, pose: Pose2, (v, w): (f64, f64), reach: f64) -> f64 {
        let c0 = self.clearance(pose);
        let blocked = |s: f64, c: f64| {
            if c0 >= self.margin_m {
                c < self.margin_m
            } else {
                c < c0 - INSIDE_SLOPE * s || c < INSIDE_FLOOR_M
            }
        };
        let speed = v.abs();
        let steps = (reach / SWEEP_DS).ceil() as usize;
        for k in 1..=steps {
            let s = k as f64 * SWEEP_DS;
            if blocked(s, self.clearance(arc(pose, v, w, s / speed))) {
                return (s - SWEEP_DS).max(0.0);
            }
        }
        f64::INFINITY
    }

    /// Whether told speed `u` (m/s, along the arc of `command`) from `u0` (m/s) and braking after
    /// one period, the robot keeps the margin from every moving obstacle's predicted position, or
    /// at least keeps what standing still at `pose` would keep.
    fn clear_of_predicted(&self, pose: Pose2, (v, w): (f64, f64), u0: f64, u: f64) -> bool {
        if !self.obstacles.iter().any(PredictedObstacle::is_dynamic) {
            return true;
        }
        let (dir, curv) = (v.signum(), w / v.abs());
        let profile = Profile::new(u0, u, self.decel, self.period_s);
        let end = profile.rest_s();
        let steps = (end / PREDICTED_DT).ceil() as usize;
        for k in 1..=steps {
            let t = (k as f64 * PREDICTED_DT).min(end);
            let s = profile.travelled(t);
            let at = arc(pose, dir, curv, s);
            for o in self.obstacles.iter().filter(|o| o.is_dynamic()) {
                let p = o.at(t);
                let c = self.footprint.clearance(at, &o.shape, p).0;
                if c < self.margin_m && c < self.footprint.clearance(pose, &o.shape, p).0 - 1e-3 {
                    return false;
                }
            }
        }
        true
    }

    /// The command (v (m/s), ω (rad/s)) for the robot at `pose` moving at `v0` (m/s), scaled so
    /// that it can stop within the free length of its arc, and the scale (1: unchanged).
    pub(crate) fn limit(&self, pose: Pose2, v0: f64, command: (f64, f64)) -> ((f64, f64), f64) {
        let (v, w) = command;
        if v.abs() < 1e-6 || self.obstacles.is_empty() || self.decel <= 0.0 {
            return (command, 1.0);
        }
        // Speed toward the command's direction now (a robot moving the other way first stops).
        let u0 = (v0 * v.signum()).max(0.0);
        let needed = |u: f64| stopping_distance(u0, u, self.decel, self.period_s);
        let reach = needed(v.abs()) + SWEEP_DS;
        let free = self.free_length(pose, command, reach);
        let ok = |u: f64| needed(u) <= free && self.clear_of_predicted(pose, command, u0, u);
        if ok(v.abs()) {
            return (command, 1.0);
        }
        if needed(0.0) >= free || !ok(0.0) {
            return ((0.0, 0.0), 0.0);
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..BISECTION_STEPS {
            let mid = 0.5 * (lo + hi);
            if ok(mid * v.abs()) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        ((lo * v, lo * w), lo)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Vec2;
    use crate::obstacle::Shape;

    fn person(x: f64, y: f64) -> PredictedObstacle {
        PredictedObstacle::fixed(Shape::Circle { radius: 0.25 }, Vec2::new(x, y))
    }

    fn guard<'a>(fp: &'a Footprint, obs: &'a [PredictedObstacle]) -> Guard<'a> {
        Guard {
            footprint: fp,
            obstacles: obs,
            margin_m: 0.1,
            decel: 1.0,
            period_s: 0.1,
        }
    }

    #[test]
    fn the_speed_profile_integrates_to_the_distance_travelled() {
        // Against a fine Euler integration of the commanded speed, then braking.
        for (u0, u) in [(1.0, 1.0), (1.0, 0.0), (0.2, 1.0), (0.0, 0.0), (0.5, 0.45)] {
            let p = Profile::new(u0, u, 1.0, 0.1);
            let (dt, mut speed, mut s) = (1e-5, u0, 0.0);
            for n in 1..=300_000 {
                let t = f64::from(n) * dt;
                let target = if t <= 0.1 { u } else { 0.0 };
                speed += (target - speed).clamp(-dt, dt);
                s += speed * dt;
                if n == 5_000 || n == 30_000 {
                    assert!((p.travelled(t) - s).abs() < 1e-4, "{u0} {u} at {t}");
                }
            }
            assert!((p.travelled(10.0) - s).abs() < 1e-4, "{u0} {u}");
            assert!((stopping_distance(u0, u, 1.0, 0.1) - s).abs() < 1e-4, "{u0} {u}");
        }
    }

    #[test]
    fn a_person_coming_head_on_stops_the_robot_but_not_one_walking_away_behind() {
        let fp = Footprint::Circular { radius: 0.3 };
        let at = Pose2::new(0.0, 0.0, 0.0);
        let walker = |x: f64, vx: f64| {
            PredictedObstacle::moving(
                Shape::Circle { radius: 0.25 },
                crate::obstacle::ObstacleMotion::ConstantVelocity {
                    position: Vec2::new(x, 0.0),
                    velocity: Vec2::new(vx, 0.0),
                },
            )
        };
        // 1.5 m ahead (0.95 m to the outline), coming at 1.2 m/s: where it is now the robot at
        // 1 m/s could stop (0.6 m), but not before the two meet while it still moves.
        let head_on = [walker(1.5, -1.2)];
        let (_, scale) = guard(&fp, &head_on).limit(at, 1.0, (1.0, 0.0));
        assert_eq!(scale, 0.0);
        // Walking away ahead at 1.2 m/s: unchanged.
        let leaving = [walker(1.5, 1.2)];
        assert_eq!(guard(&fp, &leaving).limit(at, 1.0, (1.0, 0.0)).1, 1.0);
        // Closing from behind on a robot that drives away: unchanged (standing still is worse).
        let behind = [walker(-1.0, 1.5)];
        assert_eq!(guard(&fp, &behind).limit(at, 0.5, (1.0, 0.0)).1, 1.0);
    }

    #[test]
    fn stopping_distance_matches_kinematics() {
        // Holding 1 m/s for 0.1 s, then braking at 1 m/s²: 0.1 + 0.5 m.
        assert!((stopping_distance(1.0, 1.0, 1.0, 0.1) - 0.6).abs() < 1e-12);
        // Told to stop: 0.1 s of braking (0.095 m), then 0.9²/2 = 0.405 m.
        assert!((stopping_distance(1.0, 0.0, 1.0, 0.1) - 0.5).abs() < 1e-12);
        assert!(stopping_distance(0.0, 0.0, 1.0, 0.1) == 0.0);
    }

    #[test]
    fn brakes_for_a_person_ahead_and_not_for_one_beside() {
        let fp = Footprint::Circular { radius: 0.3 };
        let at = Pose2::new(0.0, 0.0, 0.0);
        // Far ahead: unchanged.
        let far = [person(3.0, 0.0)];
        assert_eq!(guard(&fp, &far).limit(at, 1.0, (1.0, 0.2)).1, 1.0);
        // 0.9 m ahead centre to centre: 0.35 m to the outline, less 0.1 m margin = 0.25 m free,
        // too short for 1 m/s (0.6 m), long enough for a slower command.
        let near = [person(0.9, 0.0)];
        let ((v, w), scale) = guard(&fp, &near).limit(at, 0.6, (1.0, 0.2));
        assert!(scale > 0.0 && scale < 1.0, "{scale}");
        assert!((w / v - 0.2).abs() < 1e-9, "the arc is kept");
        assert!(stopping_distance(0.6, v, 1.0, 0.1) <= 0.25);
        // Already too fast to stop in time: full braking.
        assert_eq!(guard(&fp, &near).limit(at, 1.0, (1.0, 0.0)).1, 0.0);
        // Beside the path, 0.7 m to the side: unchanged.
        let beside = [person(0.5, 0.9)];
        assert_eq!(guard(&fp, &beside).limit(at, 1.0, (1.0, 0.0)).1, 1.0);
        // Behind a robot that drives away: unchanged; backing into it: stopped.
        let behind = [person(-0.7, 0.0)];
        assert_eq!(guard(&fp, &behind).limit(at, 0.0, (1.0, 0.0)).1, 1.0);
        assert_eq!(guard(&fp, &behind).limit(at, -0.3, (-0.3, 0.0)).1, 0.0);
    }

    #[test]
    fn inside_the_margin_it_may_leave_but_not_close_in() {
        let fp = Footprint::Circular { radius: 0.3 };
        let at = Pose2::new(0.0, 0.0, 0.0);
        // 0.05 m from the outline ahead: driving on is stopped, turning in place and backing
        // off pass, and so does driving past it.
        let obs = [person(0.6, 0.0)];
        assert_eq!(guard(&fp, &obs).limit(at, 0.0, (0.5, 0.0)).1, 0.0);
        assert_eq!(guard(&fp, &obs).limit(at, 0.0, (0.0, 1.0)).1, 1.0);
        assert_eq!(guard(&fp, &obs).limit(at, 0.0, (-0.3, 0.0)).1, 1.0);
        let side = [person(0.0, 0.6)];
        assert_eq!(guard(&fp, &side).limit(at, 0.3, (0.3, 0.0)).1, 1.0);
    }
}
