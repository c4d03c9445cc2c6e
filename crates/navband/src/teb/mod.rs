//! The Timed Elastic Band local planner: a band of poses and time intervals optimised as a
//! sparse (banded) nonlinear least-squares problem with velocity, acceleration, non-holonomic
//! and clearance terms and a time-optimal objective weighted by the paper's trajectory density.

mod assemble;
mod band;
pub mod check;
pub mod init;
pub mod optimizer;
mod local;
mod params;
mod penalty;
mod planner;
mod problem;
pub mod solver;
pub mod terms;

pub use band::Band;

pub use params::{TebParamError, TebParams};
pub(crate) use local::INFEASIBLE_COST;
pub use local::{run_cycles, Budget, Candidate, LocalPlan, LocalPlanner, TimedCycles};
pub use planner::{Infeasibility, Plan, Request, Status, TebPlanner};
