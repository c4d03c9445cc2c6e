# The wire check with obstacles from /scan: navband's own extraction and Kalman tracker.
navband_ros2:
  ros__parameters:
    enable_stamped_cmd_vel: true
    obstacle_source: scan
