//! Obstacle tracking: Kalman filters (the paper's constant-acceleration model, its augmented
//! formulation, and constant velocity), a multi-object tracker, simulated sensors, and the
//! paper's filter experiments.

mod assign;
pub mod experiment;
pub mod kalman;
pub mod perception;
pub mod sensor;
mod tracker;
pub mod truth;

pub use assign::Assignment;
pub use kalman::{AxisFilter, CaFilter, CvFilter, Formulation, Rejection};
pub use tracker::{Detection, Track, Tracker, TrackerParams};
