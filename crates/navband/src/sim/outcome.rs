//! How a run ends and why a scenario cannot run: typed, serialised to stable snake_case names.

use crate::nav::{NavError, StopReason};
use serde::{Deserialize, Serialize};

/// How a run ended (`metrics.json` field `outcome`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Within xy_goal_tolerance and yaw_goal_tolerance of the goal.
    Reached,
    /// The footprint touched an obstacle or a wall (ground-truth clearance ≤ 0).
    Collision,
    /// The vehicle was brought to rest: the navigator gave up, or the time limit.
    SafeStop,
    /// The simulator refused the scenario (batch runs only).
    Rejected,
}

impl Outcome {
    /// The stable name: `reached`, `collision`, `safe_stop`, `rejected`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Reached => "reached",
            Self::Collision => "collision",
            Self::SafeStop => "safe_stop",
            Self::Rejected => "rejected",
        }
    }
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.as_str())
    }
}

/// Why a run that did not reach the goal stopped (`metrics.json` field `stop`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum RunStop {
    /// sim.max_time_s passed.
    TimeLimit {
        /// The limit (s).
        limit_s: f64,
        /// Distance from the goal then (m).
        from_goal_m: f64,
    },
    /// The navigator gave up, at `at_s`.
    Navigator {
        /// When (s).
        at_s: f64,
        /// Why.
        reason: StopReason,
    },
}

impl std::fmt::Display for RunStop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::TimeLimit { limit_s, from_goal_m } => write!(
                f,
                "time limit {limit_s:.0} s (sim.max_time_s) reached {from_goal_m:.2} m from the goal"
            ),
            Self::Navigator { at_s, reason } => write!(f, "{reason}, stopped at {at_s:.2} s"),
        }
    }
}

/// A scenario the simulator cannot run; [`SimError::field`] names the offending field.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The footprint at the start overlaps an obstacle or a wall.
    #[error("start: the footprint at the start overlaps an obstacle or a wall")]
    StartBlocked,
    /// The navigator refused the set-up or the goal.
    #[error("{0}")]
    Navigator(#[from] NavError),
    /// The costmap perception would cover more cells than it may.
    #[error(
        "sim.perception: the costmap perception covers start, goal and every obstacle with a 6 m margin: {width} x {height} cells at 0.05 m, above the limit of {limit} cells; keep the obstacles within a few hundred metres, use perception = \"centroids\", or raise the limit with --limit perception-cells=N"
    )]
    PerceptionTooLarge {
        /// Cells across.
        width: usize,
        /// Cells up.
        height: usize,
        /// The limit (cells).
        limit: u64,
    },
}

impl SimError {
    /// The scenario field at fault: `start`, `goal`, `planner` or `navigator`.
    pub fn field(&self) -> &'static str {
        match self {
            Self::StartBlocked => "start",
            Self::PerceptionTooLarge { .. } => "sim.perception",
            Self::Navigator(NavError::Planner(_)) => "planner",
            Self::Navigator(NavError::Params(_)) => "navigator",
            Self::Navigator(_) => "goal",
        }
    }
}
