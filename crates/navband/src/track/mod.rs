//! Obstacle tracking: Kalman filters (the paper's constant-acceleration model, its augmented
//! formulation, and constant velocity), the multi-object tracker, and costmap perception
//! (extraction + tracking). The simulated sensors live in `sim`, the filter experiments in `eval`.

mod assign;
pub mod kalman;
pub mod perception;
mod tracker;

pub use assign::Assignment;
pub use kalman::{AxisFilter, CaFilter, CvFilter, Formulation, Rejection};
pub use tracker::{Detection, Track, Tracker, TrackerParams};
