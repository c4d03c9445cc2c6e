//! Obstacle tracking: Kalman filters (the paper's constant-acceleration model, its augmented
//! formulation, and constant velocity) and the paper's filter experiments.

pub mod experiment;
pub mod kalman;
pub mod truth;

pub use kalman::{AxisFilter, CaFilter, CvFilter, Formulation, Rejection};
