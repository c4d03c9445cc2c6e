//! Homotopy-class planning: several bands, each in its own class among the (moving) obstacles,
//! optimised in parallel; the cheapest is selected (teb_local_planner's HomotopyClassPlanner).

pub mod explore;
mod planner;
pub mod signature;

pub use planner::HomotopyPlanner;
pub use signature::Signature;
