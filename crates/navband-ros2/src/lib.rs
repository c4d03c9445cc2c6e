//! navband's ROS 2 node: the [`navband::nav::Navigator`] on the topics Nav2 users already have,
//! over pure-Rust DDS (ros2-client on RustDDS, ROS 2 Jazzy's wire format), built by cargo alone.
//! The messages ([`msg`]) are defined once with their ROS 2 names; [`convert`] checks and turns
//! them into library types; [`bridge::Bridge`] holds the latest of each and runs the control
//! cycle; [`node`] is the wire. No planning happens here: the Navigator makes every decision.

pub mod bridge;
pub mod check;
pub mod convert;
pub mod markers;
pub mod msg;
pub mod node;
pub mod params;
