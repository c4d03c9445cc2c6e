//! What the navigator is told (odometry) and what it answers (a command with its mode): typed
//! outcomes with their figures, never sentinel numbers.

use crate::geom::{Pose2, Vec2};
use crate::teb::Infeasibility;
use serde::{Deserialize, Serialize};

/// The robot's measured state: pose (m, rad), forward speed v (m/s) and turn rate ω (rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Odometry {
    /// Pose in the map frame (m, rad).
    pub pose: Pose2,
    /// Forward speed (m/s).
    pub v: f64,
    /// Turn rate (rad/s).
    pub omega: f64,
}

/// What blocks a robot that makes no progress, when it can be known.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Blockage {
    /// The passage ahead on the path is narrower than the band needs: 2 × (min_obstacle_dist +
    /// the footprint's radius).
    NarrowPassage {
        /// Where on the path the passage is narrowest (m).
        at: [f64; 2],
        /// Its width there: from the nearest wall or static obstacle across to the next (m).
        width_m: f64,
        /// The width the band needs (m).
        needed_m: f64,
    },
    /// The selected band is infeasible, for this reason.
    Infeasible(Infeasibility),
    /// Nothing found on the path ahead: the band is feasible but the robot does not move on.
    Unknown,
}

impl std::fmt::Display for Blockage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NarrowPassage { at, width_m, needed_m } => write!(
                f,
                "the passage at ({:.2}, {:.2}) is {width_m:.2} m wide, narrower than the {needed_m:.2} m \
                 the band needs (2 x (min_obstacle_dist + footprint radius))",
                at[0], at[1]
            ),
            Self::Infeasible(i) => write!(f, "the band is infeasible: {i}"),
            Self::Unknown => write!(f, "no blockage found on the path ahead"),
        }
    }
}

/// Why the navigator commands a stop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum StopReason {
    /// No goal has been set.
    NoGoal,
    /// No candidate band keeps the limits and the clearance even at its start: the robot
    /// decelerates within its limits and the navigator keeps planning (a transient stop).
    NoFeasibleBand {
        /// The selected band's reason, if it had one.
        infeasibility: Option<Infeasibility>,
    },
    /// The robot makes no progress and the navigator gives up: no feasible band for
    /// blocked_after_s with the robot at rest, or it moved less than no_progress_distance_m (and
    /// turned less than no_progress_angle_rad) over no_progress_window_s with no moving obstacle
    /// near that it could be waiting for.
    NoProgress {
        /// Where the robot is (m).
        at: [f64; 2],
        /// How long it made no progress (s).
        for_s: f64,
        /// What blocks it, when it can be known.
        reason: Blockage,
    },
    /// The global planner finds no path from the robot to the goal on the map.
    NoGlobalPath,
    /// The caller cancelled the goal (a time limit, an operator).
    Cancelled,
}

impl StopReason {
    /// Whether the navigator has given up (it keeps commanding a stop until a new goal is set).
    pub fn is_final(&self) -> bool {
        !matches!(self, Self::NoFeasibleBand { .. })
    }
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let why = |i: &Option<Infeasibility>| i.map_or(String::new(), |i| i.to_string());
        match self {
            Self::NoGoal => write!(f, "no goal set"),
            Self::NoFeasibleBand { infeasibility } => write!(f, "no feasible band: {}", why(infeasibility)),
            Self::NoProgress { at, for_s, reason } => {
                write!(
                    f,
                    "no progress for {for_s:.1} s at ({:.2}, {:.2}): {reason}",
                    at[0], at[1]
                )
            }
            Self::NoGlobalPath => write!(f, "no global path to the goal on the map"),
            Self::Cancelled => write!(f, "the goal was cancelled"),
        }
    }
}

/// How the navigator chose the command.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "mode", rename_all = "snake_case")]
pub enum Mode {
    /// Following a band: the selected one when feasible (`feasible` true), otherwise the
    /// cheapest one whose first feasibility_check_no_poses poses keep the limits and the clearance.
    Follow {
        /// The candidate's id (its homotopy class while it lives).
        class: u64,
        /// Whether the whole band is feasible.
        feasible: bool,
    },
    /// An obstacle comes at the stopped robot: following the candidate that stays farthest away.
    Evade {
        /// The candidate's id.
        class: u64,
    },
    /// An obstacle comes at the robot and no band gets away: a constant command rolled out
    /// through the vehicle model (backing off, turning away).
    Escape,
    /// Within xy_goal_tolerance of the goal, not at its heading: braking and turning on the
    /// spot to it (`rotate_to_goal`).
    Align,
    /// Decelerating to rest, or at rest.
    SafeStop(StopReason),
    /// The goal is reached within xy_goal_tolerance and yaw_goal_tolerance.
    Reached,
}

impl Mode {
    /// The followed candidate's id, when a band is followed.
    pub fn class(&self) -> Option<u64> {
        match self {
            Self::Follow { class, .. } | Self::Evade { class } => Some(*class),
            _ => None,
        }
    }

    /// A short stable name: `follow`, `evade`, `escape`, `align`, `safe_stop`, `reached`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Follow { .. } => "follow",
            Self::Evade { .. } => "evade",
            Self::Escape => "escape",
            Self::Align => "align",
            Self::SafeStop(_) => "safe_stop",
            Self::Reached => "reached",
        }
    }
}

impl std::fmt::Display for Mode {
    /// The mode in words, e.g. `following class 3`, `safe stop: no feasible band: ...`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Follow { class, feasible: true } => write!(f, "following class {class}"),
            Self::Follow { class, feasible: false } => {
                write!(f, "following class {class} (feasible only at its start)")
            }
            Self::Evade { class } => write!(f, "evading along class {class}"),
            Self::Escape => write!(f, "escaping (backing off / turning away)"),
            Self::Align => write!(f, "turning on the spot to the goal's heading"),
            Self::SafeStop(r) => write!(f, "safe stop: {r}"),
            Self::Reached => write!(f, "goal reached"),
        }
    }
}

/// The command of a cycle: forward speed v (m/s) and turn rate ω (rad/s), for a car-like robot
/// also the steering angle (rad), and how it was chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Command {
    /// Forward speed (m/s).
    pub v: f64,
    /// Turn rate (rad/s).
    pub omega: f64,
    /// Steering angle atan(wheelbase · ω / v) of a car-like robot (rad); None for differential drive.
    pub steering: Option<f64>,
    /// How it was chosen.
    pub mode: Mode,
}

impl Command {
    /// Zero speeds in `mode`.
    pub fn stop(mode: Mode) -> Self {
        Self {
            v: 0.0,
            omega: 0.0,
            steering: None,
            mode,
        }
    }

    /// Whether the navigator has finished: the goal is reached, or it gave up.
    pub fn is_final(&self) -> bool {
        match self.mode {
            Mode::Reached => true,
            Mode::SafeStop(r) => r.is_final(),
            _ => false,
        }
    }
}

/// A point as an array (m).
pub(crate) fn xy(p: Vec2) -> [f64; 2] {
    [p.x, p.y]
}
