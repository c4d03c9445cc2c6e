//! navband: motion planning for vehicles and mobile robots among moving obstacles.
//!
//! Layers, lowest first (a layer never imports a higher one):
//! - [`geom`]: points, poses and angles; [`stats`]: percentiles of measured samples;
//!   [`limits`]: the resource limits every reader checks, raisable per process.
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
//!
//! # A global path and a band on a map, in code
//!
//! A 10 m × 6 m room with a wall across the middle that leaves a 2 m gap: the potential-field
//! planner finds the way through the gap, and a Timed Elastic Band is optimised along it.
//!
//! ```
//! use navband::geom::{Pose2, Vec2};
//! use navband::global::{GlobalPlanner, GlobalPlannerParams};
//! use navband::map::{Costmap, CostmapParams, DistanceField, GridInfo, OccupancyGrid};
//! use navband::teb::{Request, Status, TebParams, TebPlanner};
//! use navband::vehicle::{Footprint, Kinematics};
//!
//! // 0.1 m cells; a wall at x = 5 m from y = 0 to 4 m (the gap is y = 4 .. 6 m).
//! let info = GridInfo { width: 100, height: 60, resolution: 0.1, origin: Vec2::new(0.0, 0.0), origin_yaw: 0.0 };
//! let mut data = vec![0i8; info.len()];
//! for y in 0..40 {
//!     data[info.index(50, y)] = 100;
//! }
//! let grid = OccupancyGrid { info, data };
//! let costmap = Costmap::from_occupancy(&grid, &CostmapParams { robot_radius: 0.2, ..CostmapParams::default() });
//!
//! // Global plan: A* fills the potential, gradient descent reads the path.
//! let mut global = GlobalPlanner::new(GlobalPlannerParams::default()).unwrap();
//! let (start, goal) = (Pose2::new(1.0, 1.0, 0.0), Pose2::new(9.0, 1.0, 0.0));
//! let plan = global.plan(&costmap, start, goal).unwrap();
//! assert!(plan.poses.iter().any(|p| p.y > 4.0), "the path goes through the gap");
//!
//! // Local plan: a band seeded with the global path, clear of the walls.
//! let walls = DistanceField::from_costmap(&costmap, true);
//! let path = plan.points();
//! let mut params = TebParams::default();
//! params.obstacles.min_obstacle_dist = 0.3;
//! let mut teb = TebPlanner::new(params).unwrap();
//! let req = Request::new(start, goal)
//!     .with_vehicle(Kinematics::DiffDrive, Footprint::Circular { radius: 0.2 })
//!     .with_initial_path(Some(&path))
//!     .with_field(Some(&walls));
//! let band = teb.plan(&req);
//! assert_eq!(band.status, Status::Ok, "{:?}", band.status);
//! assert!(band.figures.min_clearance_m >= 0.99 * 0.3);
//! let (v, omega, _) = band.command(Kinematics::DiffDrive);
//! assert!(v <= 0.4 + 1e-9 && omega.abs() <= 0.3 + 1e-9);
//! ```

#![warn(missing_docs)]
#![warn(clippy::too_many_lines)]
// `!(x > 0.0)` is deliberate throughout: it rejects NaN along with the out-of-range values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod eval;
pub mod fsio;
pub mod geom;
pub mod global;
pub mod homotopy;
pub mod limits;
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
