//! The closed-loop simulator: the plant loop around the navigator (true obstacles, simulated
//! perception, the vehicle model with the plant's limits, collision checks), its logs and
//! outcomes, seeded random scenarios for batch runs, and robots among recorded crowds.

pub mod batch;
pub mod commonroad;
pub mod crowd;
mod log;
mod outcome;
pub mod patterns;
pub mod perceive;
mod plant;
pub mod random;
mod run;
pub mod sensor;
pub mod world;

pub use log::{CycleSnap, Metrics, RunLimits, RunLog, StepRow};
pub use outcome::{Outcome, RunStop, SimError};
pub use run::{nav_params, run, run_observed};
