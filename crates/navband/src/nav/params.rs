//! The navigator's own settings (the planners keep teb's and global_planner's names).

use crate::global::GlobalPlannerParams;
use serde::{Deserialize, Serialize};

/// Which local planner the navigator drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum LocalPlannerKind {
    /// One Timed Elastic Band.
    Teb,
    /// Up to max_number_classes bands in distinct homotopy classes, the cheapest selected.
    #[default]
    Homotopy,
}

/// Navigator settings. Units: s, m, rad, Hz, ms. Read by name (`deadline_ms`, `global_rate`, ...;
/// the global planner's under `global`), unknown names refused.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NavParams {
    /// The local planner.
    pub local_planner: LocalPlannerKind,
    /// The global planner on the map (ROS global_planner's names).
    pub global: GlobalPlannerParams,
    /// Global re-planning rate (Hz); 0: once per goal.
    pub global_rate: f64,
    /// Compute budget of a cycle (ms): the optimisation stops at 80% of it, the checks take the rest.
    pub deadline_ms: f64,
    /// No feasible band for this long with the robot at rest ends in `Blocked` (s).
    pub blocked_after_s: f64,
    /// Oscillation recovery: the candidates are reset when the distance to the goal fell by less
    /// than oscillation_distance_m over this window (s) while driving.
    pub oscillation_window_s: f64,
    /// Progress toward the goal that counts against the oscillation recovery (m).
    pub oscillation_distance_m: f64,
    /// No progress: the window over which the robot must move or turn (s); 0 disables it.
    pub no_progress_window_s: f64,
    /// No progress: the robot moved less than this from where the window began (m) ...
    pub no_progress_distance_m: f64,
    /// ... and its heading changed by less than this (rad) ...
    pub no_progress_angle_rad: f64,
    /// ... with no moving obstacle within this range (m), which it may be waiting for.
    pub no_progress_dynamic_range_m: f64,
    /// How far along the path the cause of no progress is looked for (m).
    pub no_progress_lookahead_m: f64,
    /// An escape command is held this long from the cycle that started it (s): meanwhile a stop
    /// or a band feasible only at its start does not interrupt it (unless that band keeps more
    /// clearance); 0 disables the hold. (An escape command, held or not, gives way to another
    /// only when that keeps 0.25 m more clearance.)
    pub escape_hold_s: f64,
    /// The braking guard on every moving command: the robot must be able to stop, braking at
    /// acc_lim_x, short of every perceived obstacle where it is now (module docs of `nav`).
    pub braking_guard: bool,
    /// Clearance from an obstacle's outline the braking guard stops short of (m).
    pub braking_guard_margin_m: f64,
    /// Arrival of a robot that turns on the spot (differential drive): within
    /// xy_goal_tolerance of the goal but not at its heading, it brakes and turns to the heading
    /// in place (`Mode::Align`) while no obstacle comes at it, instead of following the band.
    pub rotate_to_goal: bool,
    /// base_local_planner's latch: once within xy_goal_tolerance, the position counts as
    /// reached until the next goal (the turn may drift it out), unless an evasion or escape
    /// moves the robot or it ends more than twice xy_goal_tolerance away.
    pub latch_xy_goal_tolerance: bool,
    /// Stall reset: feasible bands that keep the robot in place this long (it moves less than 5%
    /// of what max_vel_x covers in the time, turns less than 5% of what max_vel_theta turns),
    /// with no moving obstacle within no_progress_dynamic_range_m, are forgotten and the local
    /// planner starts afresh (s); 0 disables it.
    pub stall_reset_s: f64,
}

impl Default for NavParams {
    fn default() -> Self {
        Self {
            local_planner: LocalPlannerKind::Homotopy,
            global: GlobalPlannerParams::default(),
            global_rate: 0.0,
            deadline_ms: 50.0,
            blocked_after_s: 5.0,
            oscillation_window_s: 10.0,
            oscillation_distance_m: 0.1,
            no_progress_window_s: 8.0,
            no_progress_distance_m: 0.1,
            no_progress_angle_rad: 0.5,
            no_progress_dynamic_range_m: 3.0,
            no_progress_lookahead_m: 3.0,
            escape_hold_s: 1.0,
            braking_guard: true,
            braking_guard_margin_m: 0.1,
            rotate_to_goal: true,
            latch_xy_goal_tolerance: false,
            stall_reset_s: 0.5,
        }
    }
}

impl NavParams {
    /// Checks every value; the error names the field and what was expected.
    pub fn validate(&self) -> Result<(), String> {
        let checks = [
            ("global_rate", self.global_rate, self.global_rate >= 0.0),
            ("deadline_ms", self.deadline_ms, self.deadline_ms > 0.0),
            ("blocked_after_s", self.blocked_after_s, self.blocked_after_s >= 0.0),
            (
                "oscillation_window_s",
                self.oscillation_window_s,
                self.oscillation_window_s > 0.0,
            ),
            (
                "oscillation_distance_m",
                self.oscillation_distance_m,
                self.oscillation_distance_m >= 0.0,
            ),
            (
                "no_progress_window_s",
                self.no_progress_window_s,
                self.no_progress_window_s >= 0.0,
            ),
            (
                "no_progress_distance_m",
                self.no_progress_distance_m,
                self.no_progress_distance_m >= 0.0,
            ),
            (
                "no_progress_angle_rad",
                self.no_progress_angle_rad,
                self.no_progress_angle_rad >= 0.0,
            ),
            (
                "no_progress_dynamic_range_m",
                self.no_progress_dynamic_range_m,
                self.no_progress_dynamic_range_m >= 0.0,
            ),
            (
                "no_progress_lookahead_m",
                self.no_progress_lookahead_m,
                self.no_progress_lookahead_m >= 0.0,
            ),
            ("escape_hold_s", self.escape_hold_s, self.escape_hold_s >= 0.0),
            ("stall_reset_s", self.stall_reset_s, self.stall_reset_s >= 0.0),
            (
                "braking_guard_margin_m",
                self.braking_guard_margin_m,
                self.braking_guard_margin_m >= 0.0,
            ),
        ];
        for (name, v, ok) in checks {
            if !(ok && v.is_finite()) {
                return Err(format!("{name}: expected a finite number in its range, found {v}"));
            }
        }
        Ok(())
    }
}
