//! The paper's global planner: an expansion (A* or Dijkstra) fills a potential field over the
//! costmap, a potential calculator (simple or quadratic) sets each cell's potential, and a
//! traceback (gradient descent or grid walk) extracts the path from goal to start — the three
//! parts of ROS global_planner, with its parameter names. Also an exact octile A* for shortest
//! 8-connected paths (the MovingAI rules).

mod bucket;
mod expander;
mod jps;
mod octile;
mod params;
pub mod path;
mod planner;
mod potential;
pub mod queries;
mod traceback;

pub use expander::{ExpandStats, Expansion, Workspace};
pub use jps::OctileJps;
pub use octile::{OctileAStar, OctileGrid, OctilePath};
pub use params::{GlobalPlannerParams, ParamError, ParamFileError};
pub use path::{OrientationMode, Smoothness};
pub use planner::{GlobalPlan, GlobalPlanner, PlanError, Traceback};
pub use potential::{PotentialCalculator, POT_HIGH};
pub use traceback::{gradient_path, grid_path, GradientFallback, TracebackError};
