//! The Timed Elastic Band local planner: a band of poses and time intervals optimised as a
//! sparse (banded) nonlinear least-squares problem with velocity, acceleration, non-holonomic
//! and clearance terms and a time-optimal objective weighted by the paper's trajectory density.

mod assemble;
mod band;
pub mod clearance;
pub(crate) mod init;
mod limits;
mod local;
mod optimizer;
mod param_file;
mod params;
mod penalty;
mod planner;
mod problem;
mod renew;
mod retime;
pub mod ros_names;
#[cfg(feature = "internals")]
pub mod solver;
#[cfg(not(feature = "internals"))]
mod solver;
mod terms;

pub use band::Band;
pub use limits::{open_end_limit_violation, Figures};
pub use optimizer::OptStats;

pub(crate) use local::INFEASIBLE_COST;
pub use local::{run_cycles, Budget, Candidate, LocalPlan, LocalPlanner, TimedCycles};
pub use param_file::TebParamError;
pub use params::{
    GoalToleranceParams, HomotopyParams, NavbandParams, ObstacleParams, OptimParams, RecoveryParams, RobotParams,
    TebParams, TrajectoryParams,
};
pub(crate) use planner::apply_speed_limit;
pub use planner::{Infeasibility, Plan, Request, Status, TebPlanner};
