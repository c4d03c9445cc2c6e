//! teb_local_planner's ROS parameter names that navband reads but does not use, so that a real
//! teb YAML loads with those reported as ignored while a misspelt name is an error.
//!
//! Taken from rst-tu-dortmund/teb_local_planner (noetic-devel): the names read in
//! src/teb_config.cpp and src/teb_local_planner_ros.cpp, the dynamic_reconfigure file
//! cfg/TebLocalPlannerReconfigure.cfg, the fields of include/teb_local_planner/teb_config.h, and the
//! deprecated names teb_config.cpp still recognises.
//! `footprint_model` is mapped onto navband's footprint ([`super::TebParams::footprint_model`]).

/// teb names navband does not use (sorted).
pub const IGNORED: &[&str] = &[
    "acc_lim_y",
    "allow_init_with_backwards_motion",
    "alternative_time_cost",
    "cmd_angle_instead_rotvel",
    "complete_global_plan",
    "control_look_ahead_poses",
    "controller_frequency",
    "costmap_converter",
    "costmap_converter_plugin",
    "costmap_converter_rate",
    "costmap_converter_spin_thread",
    "costmap_emergency_stop_dist",
    "costmap_obstacles_behind_robot_dist",
    "costmap_obstacles_front_only",
    "delete_detours_backwards",
    "detours_orientation_tolerance",
    "divergence_detection",
    "divergence_detection_enable",
    "divergence_detection_max_chi_squared",
    "enable_homotopy_class_planning",
    "exact_arc_length",
    "feasibility_check_lookahead_distance",
    "footprint_model",
    "force_reinit_new_goal_angular",
    "force_reinit_new_goal_dist",
    "global_plan_overwrite_orientation",
    "global_plan_prune_distance",
    "global_plan_via_point_sep",
    "h_signature_prescaler",
    "h_signature_threshold",
    "include_costmap_obstacles",
    "is_footprint_dynamic",
    "legacy_obstacle_association",
    "length_start_orientation_vector",
    "line_obstacle_poses_affected",
    "map_frame",
    "max_number_plans_in_current_class",
    "max_vel_trans",
    "max_vel_y",
    "min_resolution_collision_check_angular",
    "obstacle_cost_exponent",
    "obstacle_heading_threshold",
    "obstacle_poses_affected",
    "obstacle_proximity_lower_bound",
    "obstacle_proximity_ratio_max_vel",
    "obstacle_proximity_upper_bound",
    "odom_topic",
    "optimization_activate",
    "optimization_verbose",
    "oscillation_filter_duration",
    "oscillation_omega_eps",
    "oscillation_recovery",
    "oscillation_recovery_min_duration",
    "oscillation_v_eps",
    "polygon_obstacle_poses_affected",
    "prevent_look_ahead_poses_near_goal",
    "publish_feedback",
    "roadmap_graph_samples",
    "selection_alternative_time_cost",
    "selection_dropping_probability",
    "selection_viapoint_cost_scale",
    "simple_exploration",
    "theta_stopped_vel",
    "trans_stopped_vel",
    "transform_tolerance",
    "use_proportional_saturation",
    "via_points_ordered",
    "viapoints_all_candidates",
    "visualize_hc_graph",
    "visualize_with_time_as_z_axis_scale",
    "weight_acc_lim_y",
    "weight_line_obstacle",
    "weight_max_vel_y",
    "weight_point_obstacle",
    "weight_poly_obstacle",
    "weight_prefer_rotdir",
    "weight_velocity_obstacle_ratio",
];

/// The closest of `candidates` to `name`, when close enough to be a likely misspelling.
pub fn suggestion<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    candidates
        .into_iter()
        .map(|c| (strsim::normalized_damerau_levenshtein(name, c), c))
        .filter(|(score, _)| *score >= 0.7)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_list_is_sorted_and_misspellings_find_their_name() {
        assert!(IGNORED.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(
            suggestion("min_obstacle_dst", ["min_obstacle_dist", "inflation_dist"]),
            Some("min_obstacle_dist")
        );
        assert_eq!(suggestion("zzz", ["min_obstacle_dist"]), None);
    }
}
