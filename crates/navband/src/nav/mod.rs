//! The navigation controller a robot embeds: [`Navigator`] turns odometry and predicted
//! obstacles into a velocity [`Command`] every control cycle. It owns the global re-planning on
//! the map and the rest of the path that seeds the local band, the local goal (teb's shrink-horizon
//! backup), the local planner ([`crate::teb::LocalPlanner`]: the single band or the homotopy-class
//! planner), the choice between following a band, evading, an escape command and a safe stop, the
//! oscillation recovery, the detection of a robot that makes no progress, the turn on the spot to
//! the goal's heading on arrival, and the goal check.
//! Every moving command then passes the braking guard: it is slowed until the robot can stop,
//! braking at acc_lim_x, short of every perceived obstacle where it is now
//! (braking_guard_margin_m from its outline).
//!
//! It knows nothing of the simulator: `sim::run` is one plant loop around it; a ROS node or a
//! Python binding is another.

mod align;
mod command;
mod escape;
mod guard;
mod navigator;
mod params;
mod progress;
mod report;
mod route;
mod select;

pub use command::{Blockage, Command, Mode, Odometry, StopReason};
pub use navigator::Navigator;
pub use params::{LocalPlannerKind, NavParams};
pub use report::{Cycle, NavError, NavStats};
