//! Obstacle tracking: Kalman filters (the paper's constant-acceleration model, its augmented
//! formulation, and constant velocity), the multi-object tracker, and costmap perception
//! (extraction + tracking), and predictors of people's motion from their observed track. The simulated sensors live in `sim`, the filter experiments in `eval`.

mod assign;
pub mod imm;
pub mod kalman;
pub mod perception;
pub mod predict;
pub mod scan;
mod tracker;
mod validate;

pub use assign::Assignment;
pub use imm::{Imm, ImmParams};
pub use kalman::{AxisFilter, CaFilter, CvFilter, Formulation, Rejection};
pub use tracker::{Detection, Track, Tracker, TrackerParams, HISTORY};
