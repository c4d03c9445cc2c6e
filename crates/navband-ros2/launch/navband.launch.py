"""Starts navband-ros2 beside Nav2's map_server (ROS 2 launch; navband-ros2 is a plain binary,
so it runs as a process, not a ROS package node). Usage:
    ros2 launch navband.launch.py params_file:=/path/to/nav2_params.yaml
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess
from launch.substitutions import LaunchConfiguration


def generate_launch_description():
    params = LaunchConfiguration("params_file")
    return LaunchDescription([
        DeclareLaunchArgument("params_file", description="Nav2-layout parameter YAML"),
        DeclareLaunchArgument("navband_ros2", default_value="navband-ros2",
                              description="path of the navband-ros2 binary"),
        ExecuteProcess(
            cmd=[LaunchConfiguration("navband_ros2"), "--params-file", params],
            output="screen",
        ),
    ])
