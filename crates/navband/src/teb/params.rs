//! Timed Elastic Band parameters: teb_local_planner's names and its `.cfg` defaults, plus
//! navband's own (trajectory density), grouped as teb's TebConfig. Their validation and the
//! reading of teb's ROS YAML are in `param_file.rs`.

use serde::{Deserialize, Serialize};

/// TEB parameters, grouped as teb_local_planner's TebConfig groups them; each group is flattened,
/// so the YAML and TOML names stay teb's flat ones (`max_vel_x`, not `robot.max_vel_x`).
/// Units: m, s, rad.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema, Default)]
#[serde(default)]
pub struct TebParams {
    /// The robot: velocity and acceleration limits, turning radius (teb's robot group).
    #[serde(flatten)]
    pub robot: RobotParams,
    /// When the goal counts as reached, and the speed there (teb's goal tolerance group).
    #[serde(flatten)]
    pub goal_tolerance: GoalToleranceParams,
    /// The band's discretisation and the controller's feasibility check (teb's trajectory group).
    #[serde(flatten)]
    pub trajectory: TrajectoryParams,
    /// Clearance from obstacles and which obstacles act on a pose (teb's obstacles group).
    #[serde(flatten)]
    pub obstacles: ObstacleParams,
    /// Iterations, the penalty margin and every weight of the cost (teb's optimization group).
    #[serde(flatten)]
    pub optim: OptimParams,
    /// The homotopy-class planner: classes, selection, exploration roadmap (teb's homotopy group).
    #[serde(flatten)]
    pub homotopy: HomotopyParams,
    /// Closed-loop recoveries (teb's recovery group).
    #[serde(flatten)]
    pub recovery: RecoveryParams,
    /// navband's own extensions: the moving-obstacle time derivative, the trajectory density and the homotopy planner's budget and memory.
    #[serde(flatten)]
    pub navband: NavbandParams,
}

/// The robot: velocity and acceleration limits, turning radius (teb's robot group).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default)]
pub struct RobotParams {
    /// Maximum forward speed (m/s).
    pub max_vel_x: f64,
    /// Maximum backward speed (m/s).
    pub max_vel_x_backwards: f64,
    /// Maximum turn rate (rad/s).
    pub max_vel_theta: f64,
    /// Maximum translational acceleration (m/s²).
    pub acc_lim_x: f64,
    /// Maximum angular acceleration (rad/s²).
    pub acc_lim_theta: f64,
    /// Minimum turning radius of a car-like robot (m) (0: differential drive).
    pub min_turning_radius: f64,
    /// Axle distance of a car-like robot (m).
    pub wheelbase: f64,
}

impl Default for RobotParams {
    fn default() -> Self {
        Self {
            max_vel_x: 0.4,
            max_vel_x_backwards: 0.2,
            max_vel_theta: 0.3,
            acc_lim_x: 0.5,
            acc_lim_theta: 0.5,
            min_turning_radius: 0.0,
            wheelbase: 1.0,
        }
    }
}

/// When the goal counts as reached, and the speed there (teb's goal tolerance group).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default)]
pub struct GoalToleranceParams {
    /// Distance to the goal accepted as arrived (m).
    pub xy_goal_tolerance: f64,
    /// Heading error accepted as arrived (rad).
    pub yaw_goal_tolerance: f64,
    /// Allow a non-zero speed at the goal.
    pub free_goal_vel: bool,
}

impl Default for GoalToleranceParams {
    fn default() -> Self {
        Self {
            xy_goal_tolerance: 0.2,
            yaw_goal_tolerance: 0.1,
            free_goal_vel: false,
        }
    }
}

/// The band's discretisation and the controller's feasibility check (teb's trajectory group).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default)]
pub struct TrajectoryParams {
    /// Reference time between poses (s).
    pub dt_ref: f64,
    /// Hysteresis of the resize around dt_ref (s).
    pub dt_hysteresis: f64,
    /// Fewest poses.
    pub min_samples: usize,
    /// Most poses.
    pub max_samples: usize,
    /// Whether the band is resized between outer iterations.
    pub teb_autosize: bool,
    /// Poses of the band's start whose clearance a controller checks before following a band
    /// that is not feasible over its whole horizon (teb's feasibility check).
    pub feasibility_check_no_poses: usize,
    /// How far along the global route the homotopy exploration looks for ways around obstacles
    /// (m): its roadmap and keypoints lie between the robot and the route point this far along,
    /// each path going on along the rest of the route (teb: the length of the global plan the
    /// local plan takes; navband's band follows the whole route).
    pub max_global_plan_lookahead_dist: f64,
    /// Spacing of the via-points the band is pulled toward along the global route (m), each with
    /// weight_viapoint; a value <= 0 takes none (teb's default -0.1). Spaced at least the band's
    /// pose spacing at the robot's speed (|v| · dt_ref) and at most max_samples of them (wider on
    /// a longer route).
    pub global_plan_viapoint_sep: f64,
}

impl Default for TrajectoryParams {
    fn default() -> Self {
        Self {
            dt_ref: 0.3,
            dt_hysteresis: 0.1,
            min_samples: 3,
            max_samples: 500,
            teb_autosize: true,
            feasibility_check_no_poses: 5,
            max_global_plan_lookahead_dist: 3.0,
            global_plan_viapoint_sep: -0.1,
        }
    }
}

/// Clearance from obstacles and which obstacles act on a pose (teb's obstacles group).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default)]
pub struct ObstacleParams {
    /// Minimum clearance from obstacles (m).
    pub min_obstacle_dist: f64,
    /// Clearance below which a small inflation penalty applies (m).
    pub inflation_dist: f64,
    /// As inflation_dist, for moving obstacles (m).
    pub dynamic_obstacle_inflation_dist: f64,
    /// Predict moving obstacles along their motion (false: freeze them at t = 0).
    pub include_dynamic_obstacles: bool,
    /// Obstacles within this multiple of min_obstacle_dist of a pose always act on it.
    pub obstacle_association_force_inclusion_factor: f64,
    /// Obstacles beyond this multiple of min_obstacle_dist of a pose never act on it.
    pub obstacle_association_cutoff_factor: f64,
}

impl Default for ObstacleParams {
    fn default() -> Self {
        Self {
            min_obstacle_dist: 0.5,
            inflation_dist: 0.6,
            dynamic_obstacle_inflation_dist: 0.6,
            include_dynamic_obstacles: true,
            obstacle_association_force_inclusion_factor: 1.5,
            obstacle_association_cutoff_factor: 5.0,
        }
    }
}

/// Iterations, the penalty margin and every weight of the cost (teb's optimization group).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default)]
pub struct OptimParams {
    /// Solver iterations per outer iteration.
    pub no_inner_iterations: usize,
    /// Outer iterations (resize, re-linearise, adapt weights).
    pub no_outer_iterations: usize,
    /// Safety margin inside the soft limits.
    pub penalty_epsilon: f64,
    /// Weight of the forward-speed limit.
    pub weight_max_vel_x: f64,
    /// Weight of the turn-rate limit.
    pub weight_max_vel_theta: f64,
    /// Weight of the translational acceleration limit.
    pub weight_acc_lim_x: f64,
    /// Weight of the angular acceleration limit.
    pub weight_acc_lim_theta: f64,
    /// Weight of the non-holonomic constraint.
    pub weight_kinematics_nh: f64,
    /// Weight of the forward-drive preference.
    pub weight_kinematics_forward_drive: f64,
    /// Weight of the turning radius limit.
    pub weight_kinematics_turning_radius: f64,
    /// Weight of the time-optimal objective.
    pub weight_optimaltime: f64,
    /// Weight of the shortest-path objective.
    pub weight_shortest_path: f64,
    /// Weight of the minimum clearance.
    pub weight_obstacle: f64,
    /// Weight of the inflation penalty.
    pub weight_inflation: f64,
    /// Weight of the clearance from moving obstacles.
    pub weight_dynamic_obstacle: f64,
    /// Weight of the inflation penalty of moving obstacles.
    pub weight_dynamic_obstacle_inflation: f64,
    /// Weight of the via-points.
    pub weight_viapoint: f64,
    /// Factor applied to weight_obstacle at each outer iteration.
    pub weight_adapt_factor: f64,
}

impl Default for OptimParams {
    fn default() -> Self {
        Self {
            no_inner_iterations: 5,
            no_outer_iterations: 4,
            penalty_epsilon: 0.1,
            weight_max_vel_x: 2.0,
            weight_max_vel_theta: 1.0,
            weight_acc_lim_x: 1.0,
            weight_acc_lim_theta: 1.0,
            weight_kinematics_nh: 1000.0,
            weight_kinematics_forward_drive: 1.0,
            weight_kinematics_turning_radius: 1.0,
            weight_optimaltime: 1.0,
            weight_shortest_path: 0.0,
            weight_obstacle: 50.0,
            weight_inflation: 0.1,
            weight_dynamic_obstacle: 50.0,
            weight_dynamic_obstacle_inflation: 0.1,
            weight_viapoint: 1.0,
            weight_adapt_factor: 2.0,
        }
    }
}

/// The homotopy-class planner: classes, selection, exploration roadmap (teb's homotopy group).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default)]
pub struct HomotopyParams {
    /// Homotopy planner: most candidate bands (classes) kept at once.
    pub max_number_classes: usize,
    /// Homotopy planner: a candidate replaces the selected one only if its cost is below this
    /// factor times the selected one's.
    pub selection_cost_hysteresis: f64,
    /// Homotopy planner: factor on the cost of the candidate in the initial plan's class.
    pub selection_prefer_initial_plan: f64,
    /// Homotopy planner: weight of the clearance shortfall in the selection cost (s/m²).
    pub selection_obst_cost_scale: f64,
    /// Homotopy planner: no switch of class within this time after the last switch (s).
    pub switching_blocking_period: f64,
    /// Homotopy planner: roadmap samples per exploration.
    pub roadmap_graph_no_samples: usize,
    /// Homotopy planner: width of the sampled area across the start-goal line (m).
    pub roadmap_graph_area_width: f64,
    /// Homotopy planner: length of the sampled area relative to the start-goal distance.
    pub roadmap_graph_area_length_scale: f64,
    /// Homotopy planner: keypoint distance beside an obstacle beyond the clearance (m).
    pub obstacle_keypoint_offset: f64,
    /// Homotopy planner: candidates slower than this factor times the best are dropped.
    pub max_ratio_detours_duration_best_duration: f64,
    /// Homotopy planner: optimise the candidates in parallel (rayon); results do not depend on it.
    pub enable_multithreading: bool,
}

impl Default for HomotopyParams {
    fn default() -> Self {
        Self {
            max_number_classes: 5,
            selection_cost_hysteresis: 1.0,
            selection_prefer_initial_plan: 0.95,
            selection_obst_cost_scale: 100.0,
            switching_blocking_period: 0.0,
            roadmap_graph_no_samples: 15,
            roadmap_graph_area_width: 6.0,
            roadmap_graph_area_length_scale: 1.0,
            obstacle_keypoint_offset: 0.1,
            max_ratio_detours_duration_best_duration: 3.0,
            enable_multithreading: true,
        }
    }
}

/// Closed-loop recoveries (teb's recovery group).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default)]
pub struct RecoveryParams {
    /// Closed loop: when no band is feasible, plan for a while to a nearer goal halfway along
    /// the band, if the way to it heads toward the goal (teb's shrink-horizon backup).
    pub shrink_horizon_backup: bool,
    /// Closed loop: how long the shrunk horizon is kept at least (s).
    pub shrink_horizon_min_duration: f64,
}

impl Default for RecoveryParams {
    fn default() -> Self {
        Self {
            shrink_horizon_backup: true,
            shrink_horizon_min_duration: 10.0,
        }
    }
}

/// navband's own extensions: the moving-obstacle time derivative, the trajectory density and the homotopy planner's budget and memory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default)]
pub struct NavbandParams {
    /// navband: differentiate the moving-obstacle clearance with respect to every ΔT before the
    /// pose (false: teb's behaviour, pose times frozen at each outer iteration).
    pub dynamic_obstacle_time_derivative: bool,
    /// navband: the paper's trajectory density (eq. 2-4); false is the plain eq. 1.
    pub trajectory_density: bool,
    /// navband: curvature gain of the density weight w_k = 1 + gain · |Δβ_k| / ‖d_k‖ (m).
    pub trajectory_density_gain: f64,
    /// navband: seed of the roadmap samples (each exploration draws from seed + cycle number).
    pub roadmap_seed: u64,
    /// navband, homotopy planner: a detour candidate infeasible this many consecutive cycles is
    /// parked — kept as its class, but re-optimised only every parked_replan_period cycles
    /// (0: never parked).
    pub park_infeasible_after_cycles: usize,
    /// navband, homotopy planner: cycles between re-optimisations of a parked candidate.
    pub parked_replan_period: usize,
    /// navband, homotopy planner: cycles during which the exploration does not propose again a
    /// class whose candidate was dropped (merged into another class, or too slow a detour).
    pub dropped_class_block_cycles: usize,
    /// navband, homotopy planner: after an exploration that finds no new class the next one
    /// waits 1, 2, 4, ... cycles, at most this many (0: explore every cycle, as teb does).
    pub max_exploration_backoff_cycles: usize,
    /// navband, homotopy planner: outer iterations per cycle for the candidates other than the
    /// selected one (warm-started every cycle, they converge over cycles; 0: no_outer_iterations).
    pub alternative_outer_iterations: usize,
    /// navband, homotopy planner: inner iterations per outer iteration for the candidates other
    /// than the selected one (0: no_inner_iterations).
    pub alternative_inner_iterations: usize,
}

impl Default for NavbandParams {
    fn default() -> Self {
        Self {
            dynamic_obstacle_time_derivative: true,
            trajectory_density: true,
            trajectory_density_gain: 1.0,
            roadmap_seed: 1,
            park_infeasible_after_cycles: 3,
            parked_replan_period: 5,
            dropped_class_block_cycles: 10,
            max_exploration_backoff_cycles: 8,
            alternative_outer_iterations: 1,
            alternative_inner_iterations: 2,
        }
    }
}
