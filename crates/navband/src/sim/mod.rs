//! The closed-loop simulator: vehicle models, the ground-truth world, the planning loop with its
//! safety behaviours, and seeded random scenarios for batch runs.

pub mod batch;
mod escape;
pub mod perceive;
pub mod random;
pub mod run;
pub mod vehicle;
pub mod world;

pub use run::{run, Metrics, RunLog};
