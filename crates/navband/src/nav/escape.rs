//! The escape command: when standing still would lose the clearance to an obstacle coming at
//! the robot and no band gets away, a constant command rolled out through the vehicle model may
//! (backing off, turning away, or turning and driving off ahead when the threat is faster than
//! the robot backs).

use crate::map::DistanceField;
use crate::obstacle::PredictedObstacle;
use crate::teb::clearance::dense_predicted_clearance_above;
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
    /// Where the robot is going (m): of escapes nearly as clear as the clearest (and nearly as
    /// safe standing after), the one that ends nearest to it.
    pub(crate) goal: crate::geom::Vec2,
}

/// Escape commands within this much of the clearest one's clearance count as as good (m), and
/// so do those within this much of the safest standing after them; of those, the one ending
/// nearest to the goal is taken, so that an escape does not carry the robot off further than it
/// must.
pub(crate) const AS_CLEAR_M: f64 = 0.1;

/// An escape is also judged by braking and standing this long after its roll-out (s): of those
/// about as clear over the roll-out, the ones that leave the robot where standing is about as
/// safe as the safest are preferred. Driving on ahead of a person who walks faster along the
/// same line keeps about as much clearance over the roll-out as turning off that line, but
/// only the second ends where standing is safe.
const THEN_STAND_S: f64 = 3.0;

/// What a roll-out keeps.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rollout {
    /// Predicted clearance over the roll-out (m).
    pub(crate) clearance: f64,
    /// Predicted clearance over the roll-out and the braking and standing after it (m).
    pub(crate) then_standing: f64,
    /// Where the roll-out ends.
    end: crate::geom::Pose2,
}

/// What holding the constant command (v (m/s), ω (rad/s)) from `state` for `horizon` (s),
/// rolled out through the vehicle model and then braking to a stand for THEN_STAND_S, keeps:
/// exact when the roll-out's clearance is at or above `floor` (m); below it some figure below
/// it (the sampling stops there) for both.
pub(crate) fn rollout(state: &VehicleState, command: (f64, f64), horizon: f64, scene: &Scene, floor: f64) -> Rollout {
    let steps = ((horizon / DT).ceil() as usize).clamp(2, 200);
    let after = (THEN_STAND_S / DT).ceil() as usize;
    let mut s = *state;
    let mut poses = Vec::with_capacity(steps + after + 1);
    poses.push(s.pose);
    for _ in 0..steps {
        s = vehicle::step(&s, command, DT, scene.kinematics, scene.limits);
        poses.push(s.pose);
    }
    let end = s.pose;
    let mut band = crate::teb::Band {
        poses,
        dts: vec![DT; steps],
    };
    let clearance = dense_predicted_clearance_above(&band, scene.obstacles, scene.field, scene.footprint, DT, floor);
    if clearance < floor {
        return Rollout {
            clearance,
            then_standing: clearance,
            end,
        };
    }
    for _ in 0..after {
        s = vehicle::step(&s, (0.0, 0.0), DT, scene.kinematics, scene.limits);
        band.poses.push(s.pose);
        band.dts.push(DT);
    }
    let whole = dense_predicted_clearance_above(
        &band,
        scene.obstacles,
        scene.field,
        scene.footprint,
        DT,
        f64::NEG_INFINITY,
    );
    Rollout {
        clearance,
        then_standing: whole.min(clearance),
        end,
    }
}

/// The constant command (v (m/s), ω (rad/s)) out of backing at max_vel_x_backwards, half and
/// full speed ahead, each straight or turning at ±max_vel_theta, whose roll-out over `horizon`
/// (s) keeps the largest predicted clearance (m) from the perceived obstacles — or, of those
/// within 0.1 m of it, of those again within 0.1 m of the best clearance braking to a stand
/// after the roll-out, the one that ends nearest to the goal — with what it keeps (exact).
pub(crate) fn escape_command(state: &VehicleState, horizon: f64, scene: &Scene) -> ((f64, f64), Rollout) {
    let lim = scene.limits;
    let speeds = [-lim.max_vel_x_backwards, 0.5 * lim.max_vel_x, lim.max_vel_x];
    let turns = [-lim.max_vel_theta, 0.0, lim.max_vel_theta];
    let none = Rollout {
        clearance: f64::NEG_INFINITY,
        then_standing: f64::NEG_INFINITY,
        end: state.pose,
    };
    let mut outs = [((0.0, 0.0), none, f64::INFINITY); 9];
    // A roll-out that falls more than AS_CLEAR_M below the clearest so far can never be taken
    // (the clearest only grows): its sampling stops there, and the pick is the same.
    let mut clearest = f64::NEG_INFINITY;
    for (i, &v) in speeds.iter().enumerate() {
        for (j, &w) in turns.iter().enumerate() {
            let r = rollout(state, (v, w), horizon, scene, clearest - AS_CLEAR_M);
            clearest = clearest.max(r.clearance);
            outs[3 * i + j] = ((v, w), r, r.end.pos().dist(scene.goal));
        }
    }
    let clear = |o: &&((f64, f64), Rollout, f64)| o.1.clearance >= clearest - AS_CLEAR_M;
    let safest = outs
        .iter()
        .filter(clear)
        .map(|o| o.1.then_standing)
        .fold(f64::NEG_INFINITY, f64::max);
    let best = outs
        .iter()
        .filter(clear)
        .filter(|o| o.1.then_standing >= safest - AS_CLEAR_M)
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .copied()
        .unwrap_or(outs[0]);
    (best.0, best.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{Pose2, Vec2};
    use crate::obstacle::{ObstacleMotion, Shape};
    use crate::vehicle::{Footprint, Kinematics};

    fn walker(x: f64, y: f64, vx: f64, vy: f64) -> PredictedObstacle {
        PredictedObstacle::moving(
            Shape::Circle { radius: 0.25 },
            ObstacleMotion::ConstantVelocity {
                position: Vec2::new(x, y),
                velocity: Vec2::new(vx, vy),
            },
        )
    }

    #[test]
    fn of_escapes_as_clear_as_the_clearest_the_one_toward_the_goal_is_taken() {
        let limits = crate::teb::TebParams::default().limits(Kinematics::DiffDrive);
        let fp = Footprint::Circular { radius: 0.2 };
        let state = VehicleState {
            pose: Pose2::new(0.0, 0.0, 0.0),
            ..VehicleState::default()
        };
        let scene = |obstacles: &'static [PredictedObstacle], goal: Vec2| Scene {
            kinematics: Kinematics::DiffDrive,
            limits: &limits,
            obstacles,
            field: None,
            footprint: &fp,
            goal,
        };
        let lim = &limits;
        // Nothing near: every escape is as clear; ahead or behind, the goal decides.
        let ahead = escape_command(&state, 3.0, &scene(&[], Vec2::new(5.0, 0.0))).0;
        assert_eq!(ahead, (lim.max_vel_x, 0.0));
        let behind = escape_command(&state, 3.0, &scene(&[], Vec2::new(-2.0, 0.0))).0;
        assert_eq!(behind, (-lim.max_vel_x_backwards, 0.0));
        // A person walking at the robot from ahead: the clearest escape wins over the goal ahead.
        let person: &'static [PredictedObstacle] = Box::leak(Box::new([walker(1.5, 0.0, -0.3, 0.0)]));
        let sc = scene(person, Vec2::new(5.0, 0.0));
        let (cmd, r) = escape_command(&state, 3.0, &sc);
        assert!(cmd != (lim.max_vel_x, 0.0), "{cmd:?}");
        assert!(r.clearance > 0.0 && r.clearance >= r.then_standing, "{r:?}");
        // The roll-outs cut short below the clearest so far change nothing: the pick and its
        // figures are those of every roll-out sampled whole.
        let whole: Vec<((f64, f64), Rollout)> = [-lim.max_vel_x_backwards, 0.5 * lim.max_vel_x, lim.max_vel_x]
            .iter()
            .flat_map(|&v| [-lim.max_vel_theta, 0.0, lim.max_vel_theta].map(|w| (v, w)))
            .map(|u| (u, rollout(&state, u, 3.0, &sc, f64::NEG_INFINITY)))
            .collect();
        let clearest = whole.iter().map(|o| o.1.clearance).fold(f64::NEG_INFINITY, f64::max);
        let clear: Vec<_> = whole
            .iter()
            .filter(|o| o.1.clearance >= clearest - AS_CLEAR_M)
            .collect();
        let safest = clear
            .iter()
            .map(|o| o.1.then_standing)
            .fold(f64::NEG_INFINITY, f64::max);
        let pick = clear
            .iter()
            .filter(|o| o.1.then_standing >= safest - AS_CLEAR_M)
            .min_by(|a, b| a.1.end.pos().dist(sc.goal).total_cmp(&b.1.end.pos().dist(sc.goal)))
            .unwrap();
        assert_eq!(pick.0, cmd);
        assert_eq!((pick.1.clearance, pick.1.then_standing), (r.clearance, r.then_standing));
    }

    #[test]
    fn overtaken_on_its_line_by_a_faster_person_the_robot_turns_off_the_line() {
        // The robot drives along x at its 0.4 m/s toward a goal ahead; a person 1.3 m behind
        // walks the same line at 0.6 m/s. Over a 3 s roll-out driving straight on keeps about
        // as much clearance as turning (the person closes 0.2 m/s either way), but it ends
        // on the person's line, where standing is a collision; the escape taken turns off it.
        let p = crate::teb::TebParams::default();
        let mut limits = p.limits(Kinematics::DiffDrive);
        limits.max_vel_x = 0.4;
        limits.max_vel_x_backwards = 0.2;
        limits.max_vel_theta = 0.3;
        let fp = Footprint::Circular { radius: 0.2 };
        let state = VehicleState {
            pose: Pose2::new(0.0, 0.0, 0.0),
            v: 0.4,
            ..VehicleState::default()
        };
        let person = [walker(-1.3, 0.0, 0.6, 0.0)];
        let scene = Scene {
            kinematics: Kinematics::DiffDrive,
            limits: &limits,
            obstacles: &person,
            field: None,
            footprint: &fp,
            goal: Vec2::new(8.0, 0.0),
        };
        let straight = rollout(&state, (0.4, 0.0), 3.0, &scene, f64::NEG_INFINITY);
        let turn = rollout(&state, (0.4, 0.3), 3.0, &scene, f64::NEG_INFINITY);
        assert!(
            (straight.clearance - turn.clearance).abs() < AS_CLEAR_M,
            "{straight:?} {turn:?}"
        );
        assert!(straight.then_standing < 0.0, "{straight:?}");
        let (cmd, r) = escape_command(&state, 3.0, &scene);
        assert!(cmd.1 != 0.0, "{cmd:?}");
        assert!(r.then_standing > straight.then_standing + AS_CLEAR_M, "{r:?}");
    }
}
