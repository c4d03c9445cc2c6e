# navband-ros2 in the wire check (crates/navband-ros2/tests/wire.rs, the main job's ROS 2 row):
# commands stamped with the odometry they answer, so the peer can time the round trip.
navband_ros2:
  ros__parameters:
    enable_stamped_cmd_vel: true
