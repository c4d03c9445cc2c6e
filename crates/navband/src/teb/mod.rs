//! The Timed Elastic Band local planner: a band of poses and time intervals optimised as a
//! sparse (banded) nonlinear least-squares problem with velocity, acceleration, non-holonomic
//! and clearance terms and a time-optimal objective weighted by the paper's trajectory density.

mod assemble;
mod band;
pub mod check;
pub mod init;
pub mod optimizer;
mod params;
mod penalty;
mod planner;
pub mod solver;
pub mod terms;

pub use band::Band;
pub use optimizer::TebObstacle;
pub use params::{TebParamError, TebParams};
pub use planner::{Plan, Request, Status, TebPlanner};
