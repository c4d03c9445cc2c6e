# navband-ros2 in Nav2's parameter layout: the controller_server and planner_server sections a
# Nav2 user already has (teb's names under the controller plugin, global_planner's under the
# planner plugin) and navband_ros2's own. Keys navband does not use are reported at start-up.
controller_server:
  ros__parameters:
    controller_frequency: 20.0
    odom_topic: /odom
    enable_stamped_cmd_vel: false
    controller_plugins: ["FollowPath"]
    FollowPath:
      plugin: teb_local_planner::TebLocalPlannerROS
      max_vel_x: 0.26
      max_vel_x_backwards: 0.1
      max_vel_theta: 1.0
      acc_lim_x: 2.5
      acc_lim_theta: 3.2
      min_obstacle_dist: 0.2
      xy_goal_tolerance: 0.2
      yaw_goal_tolerance: 0.3
      footprint_model:
        type: circular
        radius: 0.22
planner_server:
  ros__parameters:
    planner_plugins: ["GridBased"]
    GridBased:
      plugin: global_planner/GlobalPlanner
      use_dijkstra: false
      use_grid_path: false
navband_ros2:
  ros__parameters:
    obstacle_source: scan
    odom_timeout: 0.5
    obstacles_timeout: 1.0
    global_frame: map
    odom_frame: odom
    robot_base_frame: base_link
    map_to_odom: [0.0, 0.0, 0.0]
    base_to_laser: [-0.064, 0.0, 0.0]
    navigator:
      deadline_ms: 50.0
      local_planner: homotopy
    costmap:
      robot_radius: 0.22
