//! Tests of the parameter files: Nav2 YAML in, the node's configuration out.

use super::*;

const NAV2: &str = r#"
controller_server:
  ros__parameters:
    controller_frequency: 10.0
    odom_topic: /robot/odom
    min_x_velocity_threshold: 0.001
    controller_plugins: ["FollowPath"]
    FollowPath:
      plugin: teb_local_planner::TebLocalPlannerROS
      max_vel_x: 0.6
      min_obstacle_dist: 0.3
      footprint_model:
        type: circular
        radius: 0.2
planner_server:
  ros__parameters:
    planner_plugins: ["GridBased"]
    GridBased:
      plugin: nav2_navfn_planner/NavfnPlanner
      use_dijkstra: true
navband_ros2:
  ros__parameters:
    odom_timeout: 0.3
    navigator:
      deadline_ms: 80.0
bt_navigator:
  ros__parameters:
    global_frame: map
"#;

#[test]
fn reads_nav2_layout_and_reports_other_servers() {
    let mut c = Config::default();
    c.apply_yaml("nav2.yaml", NAV2).unwrap();
    assert_eq!(c.node.controller_frequency, 10.0);
    assert_eq!(c.node.odom_topic, "/robot/odom");
    assert_eq!(c.teb.robot.max_vel_x, 0.6);
    assert_eq!(c.teb.obstacles.min_obstacle_dist, 0.3);
    assert_eq!(c.footprint, Footprint::Circular { radius: 0.2 });
    assert!(c.node.navigator.global.use_dijkstra);
    assert_eq!(c.node.odom_timeout, 0.3);
    assert_eq!(c.node.navigator.deadline_ms, 80.0);
    // A nested group takes a subset: the rest keep their values.
    assert_eq!(c.node.navigator.blocked_after_s, NavParams::default().blocked_after_s);
    assert!(
        c.not_used.iter().any(|k| k.ends_with("min_x_velocity_threshold")),
        "{:?}",
        c.not_used
    );
    assert!(
        c.not_used.iter().any(|k| k.ends_with("bt_navigator")),
        "{:?}",
        c.not_used
    );
}

#[test]
fn reads_teb_ros1_layout() {
    let mut c = Config::default();
    c.apply_yaml(
        "teb.yaml",
        "TebLocalPlannerROS:\n  max_vel_x: 0.3\n  min_turning_radius: 0.8\n  wheelbase: 0.4\n",
    )
    .unwrap();
    assert_eq!(c.teb.robot.max_vel_x, 0.3);
    assert!(matches!(
        c.teb.kinematics(),
        navband::vehicle::Kinematics::CarLike { .. }
    ));
}

#[test]
fn misspelt_names_are_errors_naming_file_and_key() {
    let mut c = Config::default();
    let e = c
        .apply_yaml("n.yaml", "navband_ros2:\n  ros__parameters:\n    odom_timout: 0.2\n")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("n.yaml") && e.contains("odom_timout") && e.contains("odom_timeout"),
        "{e}"
    );
    let e = c
        .apply_yaml(
            "n.yaml",
            "controller_server:\n  ros__parameters:\n    FollowPath:\n      max_vel_xx: 1.0\n",
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("max_vel_xx"), "{e}");
    let e = c
        .apply_yaml("n.yaml", "navband_ros2:\n  ros__parameters:\n    odom_timeout: -1\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("odom_timeout") && e.contains("above 0"), "{e}");
    let e = c
        .apply_yaml(
            "n.yaml",
            "navband_ros2:\n  ros__parameters:\n    cmd_vel_topic: \"bad topic\"\n",
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("cmd_vel_topic"), "{e}");
    // Nothing changed on error.
    assert_eq!(c.node, NodeParams::default());
}
