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
    /// Where the robot is going (m): of escapes nearly as clear as the clearest, the one that
    /// ends nearest to it.
    pub(crate) goal: crate::geom::Vec2,
}

/// Escape commands within this much of the clearest one's clearance count as as good (m); of
/// those, the one ending nearest to the goal is taken, so that an escape does not carry the
/// robot off further than it must.
const AS_CLEAR_M: f64 = 0.1;

/// The predicted clearance (m) of holding the constant command (v (m/s), ω (rad/s)) from
/// `state` for `horizon` (s), rolled out through the vehicle model: exact when at or above
/// `floor` (m), some figure below it otherwise.
pub(crate) fn rollout_clearance(
    state: &VehicleState,
    command: (f64, f64),
    horizon: f64,
    scene: &Scene,
    floor: f64,
) -> f64 {
    rollout(state, command, horizon, scene, floor).0
}

/// [`rollout_clearance`] (exact when at or above `floor` (m); some figure below it otherwise:
/// the sampling stops there), and where the roll-out ends.
fn rollout(
    state: &VehicleState,
    command: (f64, f64),
    horizon: f64,
    scene: &Scene,
    floor: f64,
) -> (f64, crate::geom::Pose2) {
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
    let c = dense_predicted_clearance_above(&band, scene.obstacles, scene.field, scene.footprint, DT, floor);
    (c, s.pose)
}

/// The constant command (v (m/s), ω (rad/s)) out of backing at max_vel_x_backwards, half and
/// full speed ahead, each straight or turning at ±max_vel_theta, whose roll-out over `horizon`
/// (s) keeps the largest predicted clearance (m) from the perceived obstacles — or, of those
/// within 0.1 m of it, ends nearest to the goal — with its clearance. The caller takes an
/// escape only if it keeps more than `needed` (m): when the clearest keeps that much, the pick
/// and its clearance are exact; otherwise the returned clearance is below `needed`.
pub(crate) fn escape_command(state: &VehicleState, horizon: f64, scene: &Scene, needed: f64) -> ((f64, f64), f64) {
    let lim = scene.limits;
    let speeds = [-lim.max_vel_x_backwards, 0.5 * lim.max_vel_x, lim.max_vel_x];
    let turns = [-lim.max_vel_theta, 0.0, lim.max_vel_theta];
    let mut outs = [((0.0, 0.0), f64::NEG_INFINITY, f64::INFINITY); 9];
    // A roll-out that falls more than AS_CLEAR_M below the clearest so far can never be taken
    // (the clearest only grows), nor one more than AS_CLEAR_M below `needed` (if the clearest
    // keeps `needed`, it is out of the pick's reach; if not, nothing is taken): its sampling
    // stops there, and the pick is the same.
    let mut clearest = f64::NEG_INFINITY;
    for (i, &v) in speeds.iter().enumerate() {
        for (j, &w) in turns.iter().enumerate() {
            let floor = clearest.max(needed) - AS_CLEAR_M;
            let (c, end) = rollout(state, (v, w), horizon, scene, floor);
            clearest = clearest.max(c);
            outs[3 * i + j] = ((v, w), c, end.pos().dist(scene.goal));
        }
    }
    let best = outs
        .iter()
        .filter(|o| o.1 >= clearest - AS_CLEAR_M)
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .copied()
        .unwrap_or(outs[0]);
    (best.0, best.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{Pose2, Vec2};
    use crate::obstacle::Shape;
    use crate::vehicle::{Footprint, Kinematics};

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
        let ahead = escape_command(&state, 3.0, &scene(&[], Vec2::new(5.0, 0.0)), f64::NEG_INFINITY).0;
        assert_eq!(ahead, (lim.max_vel_x, 0.0));
        let behind = escape_command(&state, 3.0, &scene(&[], Vec2::new(-2.0, 0.0)), f64::NEG_INFINITY).0;
        assert_eq!(behind, (-lim.max_vel_x_backwards, 0.0));
        // A person walking at the robot from ahead: the clearest escape wins over the goal ahead.
        let person: &'static [PredictedObstacle] = Box::leak(Box::new([PredictedObstacle::moving(
            Shape::Circle { radius: 0.25 },
            crate::obstacle::ObstacleMotion::ConstantVelocity {
                position: Vec2::new(1.5, 0.0),
                velocity: Vec2::new(-0.3, 0.0),
            },
        )]));
        let sc = scene(person, Vec2::new(5.0, 0.0));
        let (cmd, c) = escape_command(&state, 3.0, &sc, f64::NEG_INFINITY);
        assert!(cmd != (lim.max_vel_x, 0.0), "{cmd:?}");
        assert!(c > 0.0, "{c}");
        // The roll-outs cut short below the clearest so far change nothing: the pick and its
        // clearance are those of every roll-out sampled whole.
        let whole: Vec<((f64, f64), f64, f64)> = [-lim.max_vel_x_backwards, 0.5 * lim.max_vel_x, lim.max_vel_x]
            .iter()
            .flat_map(|&v| [-lim.max_vel_theta, 0.0, lim.max_vel_theta].map(|w| (v, w)))
            .map(|u| {
                let (c, end) = rollout(&state, u, 3.0, &sc, f64::NEG_INFINITY);
                (u, c, end.pos().dist(sc.goal))
            })
            .collect();
        let clearest = whole.iter().map(|o| o.1).fold(f64::NEG_INFINITY, f64::max);
        let pick = whole
            .iter()
            .filter(|o| o.1 >= clearest - AS_CLEAR_M)
            .min_by(|a, b| a.2.total_cmp(&b.2))
            .unwrap();
        assert_eq!((pick.0, pick.1), (cmd, c));
        // Asked for less than the pick keeps, the pick is the same; asked for more than any
        // keeps, the clearance returned is below what was asked.
        assert_eq!(escape_command(&state, 3.0, &sc, c - 0.05), (cmd, c));
        let (_, short) = escape_command(&state, 3.0, &sc, clearest + 0.5);
        assert!(short < clearest + 0.5, "{short}");
    }
}
