//! The choice of a cycle: follow the selected band when it is feasible; otherwise the cheapest
//! candidate whose first feasibility_check_no_poses poses keep the limits and the predicted
//! clearance (a conflict or an exceeded limit far ahead is re-planned in later cycles, as teb
//! does); otherwise stop — unless standing still would itself lose the clearance to an obstacle
//! coming at the robot, when it follows the candidate that stays farthest away or, if it keeps
//! more, a constant escape command rolled out through the vehicle model.

use super::escape::{escape_command, rollout, Scene, AS_CLEAR_M};
use crate::map::DistanceField;
use crate::obstacle::PredictedObstacle;
use crate::teb::clearance::dense_predicted_clearance;
use crate::teb::{open_end_limit_violation, Band, LocalPlan, Plan, Status, TebParams};
use crate::vehicle::{Footprint, Kinematics, Limits, VehicleState};

/// Samples of the dense clearance checks (s).
const CHECK_DT: f64 = 0.05;
/// A candidate that keeps the limits exceeds none by more than this (relative).
const LIMIT_TOLERANCE: f64 = 0.01;
/// Evasion and escape must gain at least this much clearance over standing still (m).
const EVADE_GAIN_M: f64 = 0.05;
/// The escape command of the previous cycle gives way only to one that keeps this much more
/// clearance (m): with a noisy prediction, turning left or right away from an obstacle behind
/// keep nearly the same clearance and would alternate from cycle to cycle.
const ESCAPE_SWITCH_GAIN_M: f64 = 0.25;
/// Escape commands are rolled out at least this long (s): long enough for turning and driving
/// off ahead to show its worth against backing off from an obstacle faster than reversing.
const ESCAPE_HORIZON_S: f64 = 3.0;

/// What the cycle does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Choice {
    /// Follow candidate `k` (an index into the plan's candidates); `feasible`: the whole band.
    Follow { k: usize, feasible: bool },
    /// Follow candidate `k`, the one that stays farthest from an oncoming obstacle.
    Evade(usize),
    /// A constant escape command (v (m/s), ω (rad/s)).
    Escape((f64, f64)),
    /// Stop.
    Stop,
}

/// What the choice looks at besides the plan.
pub(crate) struct Situation<'a> {
    /// Planner parameters.
    pub(crate) params: &'a TebParams,
    /// The robot now.
    pub(crate) state: VehicleState,
    /// Its kinematics, footprint and the limits of its motion model.
    pub(crate) kinematics: Kinematics,
    /// Footprint.
    pub(crate) footprint: &'a Footprint,
    /// Limits of the motion model the escape commands are rolled out through.
    pub(crate) limits: &'a Limits,
    /// The perceived obstacles.
    pub(crate) obstacles: &'a [PredictedObstacle],
    /// The map's walls.
    pub(crate) field: Option<&'a DistanceField>,
    /// The escape command held from an earlier cycle (v (m/s), ω (rad/s)), while it holds.
    pub(crate) held: Option<(f64, f64)>,
    /// The previous cycle's escape command, if it escaped.
    pub(crate) last_escape: Option<(f64, f64)>,
    /// The goal the cycle plans to (m).
    pub(crate) goal: crate::geom::Vec2,
}

impl Situation<'_> {
    /// Predicted clearance of a band's first feasibility_check_no_poses poses (m), the time
    /// they span (s), and whether they keep the limits (the whole band's, when it keeps them).
    fn head(&self, pl: &Plan) -> Head {
        let k = self
            .params
            .trajectory
            .feasibility_check_no_poses
            .clamp(1, pl.band.dts.len());
        let head = Band {
            poses: pl.band.poses[..=k].to_vec(),
            dts: pl.band.dts[..k].to_vec(),
        };
        let c = dense_predicted_clearance(&head, self.obstacles, self.field, self.footprint, CHECK_DT);
        let limits_ok = pl.figures.limit_violation <= LIMIT_TOLERANCE
            || open_end_limit_violation(&head, self.params, (self.state.v, self.state.omega)) <= LIMIT_TOLERANCE;
        Head {
            clearance: c,
            duration: head.duration(),
            limits_ok,
        }
    }

    /// Predicted clearance of standing still for `horizon` (s) (m).
    fn standing_clearance(&self, horizon: f64) -> f64 {
        let still = Band {
            poses: vec![self.state.pose, self.state.pose],
            dts: vec![horizon],
        };
        dense_predicted_clearance(&still, self.obstacles, self.field, self.footprint, CHECK_DT)
    }
}

/// What a band's first feasibility_check_no_poses poses keep.
#[derive(Debug, Clone, Copy)]
struct Head {
    /// Predicted clearance (m).
    clearance: f64,
    /// Time they span (s).
    duration: f64,
    /// Whether they keep the limits: a limit exceeded only farther along the band is re-planned
    /// in later cycles, as a conflict far ahead is (teb checks no limit at all).
    limits_ok: bool,
}

/// The choice of the cycle for `out` in situation `s`.
pub(crate) fn choose(out: &LocalPlan, s: &Situation) -> Choice {
    if out.best().status == Status::Ok {
        return Choice::Follow {
            k: out.selected,
            feasible: true,
        };
    }
    let needed = 0.99 * s.params.obstacles.min_obstacle_dist;
    let mut order: Vec<usize> = (0..out.candidates.len()).collect();
    order.sort_by(|&a, &b| out.candidates[a].cost.total_cmp(&out.candidates[b].cost));
    // Each candidate's head figures, computed once when first asked for.
    let mut heads: Vec<Option<Head>> = vec![None; out.candidates.len()];
    let mut head = |k: usize| *heads[k].get_or_insert_with(|| s.head(&out.candidates[k].plan));
    let head_ok = order.iter().copied().find(|&k| {
        let h = head(k);
        h.limits_ok && h.clearance >= needed
    });
    // While an escape is held, a band that is feasible only at its start does not interrupt it
    // unless it keeps more clearance: no flip-flop between the two from cycle to cycle.
    if let (Some(k), None) = (head_ok, s.held) {
        return Choice::Follow { k, feasible: false };
    }
    // Nothing keeps the clearance even at its start (or an escape is held). Standing still is
    // the safe stop unless an obstacle is coming at the robot: then the candidate that stays
    // farthest from everything over the same horizon, or an escape command when no band gets
    // away.
    let horizon = (0..out.candidates.len()).map(|k| head(k).duration).fold(0.5, f64::max);
    let stay = s.standing_clearance(horizon);
    let evade = order
        .iter()
        .copied()
        .map(|k| (k, head(k)))
        .filter(|(_, h)| h.limits_ok)
        .map(|(k, h)| (k, h.clearance))
        .max_by(|a, b| a.1.total_cmp(&b.1));
    let threat = stay < needed;
    let scene = Scene {
        kinematics: s.kinematics,
        limits: s.limits,
        obstacles: s.obstacles,
        field: s.field,
        footprint: s.footprint,
        goal: s.goal,
    };
    let long = horizon.max(ESCAPE_HORIZON_S);
    let escaping = threat || s.held.is_some();
    let stay_long = if escaping { s.standing_clearance(long) } else { stay };
    // A held escape goes on while it keeps more than standing still; a new one must gain more.
    let gain = if s.held.is_some() { 0.0 } else { EVADE_GAIN_M };
    let c_band = evade.map_or(f64::NEG_INFINITY, |e| e.1);
    let escape = escaping.then(|| {
        let (command, r) = escape_command(&s.state, long, &scene);
        match s.held.or(s.last_escape) {
            Some(h) if h != command => {
                // Below c − ESCAPE_SWITCH_GAIN_M the held command loses whatever its figure; it
                // also gives way to one that leaves the robot where standing is that much safer.
                let held = rollout(&s.state, h, long, &scene, r.clearance - ESCAPE_SWITCH_GAIN_M);
                if r.clearance > held.clearance + ESCAPE_SWITCH_GAIN_M
                    || (r.clearance > held.clearance - AS_CLEAR_M
                        && r.then_standing > held.then_standing + ESCAPE_SWITCH_GAIN_M)
                {
                    (command, r.clearance)
                } else {
                    (h, held.clearance)
                }
            }
            _ => (command, r.clearance),
        }
    });
    match (evade, escape) {
        (_, Some((command, c))) if c > c_band && c > stay_long + gain => Choice::Escape(command),
        (Some((k, c)), _) if threat && c > stay + EVADE_GAIN_M => Choice::Evade(k),
        _ => head_ok.map_or(Choice::Stop, |k| Choice::Follow { k, feasible: false }),
    }
}
