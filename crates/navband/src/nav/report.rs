//! What the navigator reports besides its commands: why it cannot be built or take a goal
//! (naming the field), its counters, and what the last cycle planned and chose.

use crate::teb::{LocalPlan, TebParamError};

/// Why a navigator cannot be built or a goal cannot be taken, naming the field.
#[derive(Debug, thiserror::Error)]
pub enum NavError {
    /// Bad planner parameters.
    #[error("planner: {0}")]
    Planner(#[from] TebParamError),
    /// Bad navigator or global planner parameters.
    #[error("navigator: {0}")]
    Params(String),
    /// The goal lies inside a wall of the map.
    #[error("goal: the goal ({x:.2}, {y:.2}) is inside a wall of the map")]
    GoalInWall {
        /// Goal x (m).
        x: f64,
        /// Goal y (m).
        y: f64,
    },
    /// The goal lies outside the map.
    #[error("goal: the goal ({x:.2}, {y:.2}) is outside the map")]
    GoalOffMap {
        /// Goal x (m).
        x: f64,
        /// Goal y (m).
        y: f64,
    },
    /// The goal lies in space the map marks unknown.
    #[error("goal: the goal ({x:.2}, {y:.2}) is in unknown space of the map")]
    GoalInUnknown {
        /// Goal x (m).
        x: f64,
        /// Goal y (m).
        y: f64,
    },
    /// No global path from the robot to the goal on the map.
    #[error("goal: no global path from ({x:.2}, {y:.2}) to the goal on the map")]
    NoGlobalPath {
        /// Start x (m).
        x: f64,
        /// Start y (m).
        y: f64,
    },
    /// A route was asked for before a goal was set.
    #[error("goal: no goal set")]
    NoGoal,
}

/// Counters over the navigator's life.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct NavStats {
    /// Planning cycles.
    pub cycles: usize,
    /// Cycles whose planning ran past deadline_ms.
    pub deadline_misses: usize,
    /// Cycles in which the deadline cut an optimisation short.
    pub deadline_stops: usize,
    /// Times the robot entered a safe stop (or an escape).
    pub safe_stops: usize,
    /// Times the oscillation recovery reset the candidates.
    pub oscillation_recoveries: usize,
    /// Times the shrink-horizon backup set a nearer goal.
    pub shrink_horizon_backups: usize,
    /// Cycles in which the braking guard slowed or stopped the command.
    pub braking_guard_cycles: usize,
    /// Times the stall reset made the local planner start afresh.
    pub stall_resets: usize,
}

/// What the last cycle planned and chose.
#[derive(Debug, Clone)]
pub struct Cycle {
    /// The local planner's candidates.
    pub plan: LocalPlan,
    /// Index of the followed candidate in `plan.candidates`, when a band is followed.
    pub followed: Option<usize>,
    /// Wall time of the cycle's planning (ms).
    pub compute_ms: f64,
}
