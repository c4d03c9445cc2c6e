//! navband: motion planning for vehicles and mobile robots among moving obstacles.
//!
//! Layers, lowest first (a layer never imports a higher one):
//! - [`geom`]: points, poses and angles; [`stats`]: percentiles of measured samples.
//! - [`map`]: occupancy grids, map loaders (ROS map_server, MovingAI, PNG), costmaps with
//!   inflation, the exact Euclidean distance field.
//! - [`obstacle`]: obstacle motion models and extraction from costmaps.
//! - [`vehicle`]: kinematics, footprints and the motion model.
//! - [`global`]: the potential-field global planner of the paper (A*/Dijkstra expansion,
//!   simple/quadratic potentials, gradient and grid tracebacks) and an exact octile A*.
//! - [`teb`]: the Timed Elastic Band local planner.
//! - [`homotopy`]: homotopy signatures, candidate exploration and the parallel homotopy-class
//!   planner over TEB bands.
//! - [`nav`]: the navigation controller a robot embeds — global re-planning, local goal,
//!   local planner, recoveries, safe stops — turning odometry and obstacles into commands.
//! - [`scenario`]: scenario files and built-in maps.
//! - [`track`]: Kalman filters, the multi-object tracker, costmap perception.
//! - [`sim`]: the closed-loop simulator: the plant loop around the navigator (true obstacles,
//!   simulated perception, the vehicle model, collision checks, metrics, logs), random scenarios.
//! - [`report`]: SVG and PNG figures.
//! - [`eval`]: experiments and benchmarks — the paper's Table 2 and closed-loop runs, its filter
//!   experiments, the gradient-vs-grid comparison, MovingAI scoring, trajectory density.
//!
//! All units are SI: metres, seconds, radians.

// `!(x > 0.0)` is deliberate throughout: it rejects NaN along with the out-of-range values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod eval;
pub mod fsio;
pub mod geom;
pub mod global;
pub mod homotopy;
pub mod map;
pub mod nav;
pub mod obstacle;
pub mod report;
pub mod scenario;
pub mod sim;
pub mod stats;
pub mod teb;
pub mod track;
pub mod vehicle;
