//! Progress of the robot over time: the oscillation recovery's window on the distance to the
//! goal (teb's oscillation idea), and the no-progress window on motion itself — a robot that
//! neither moves nor turns for no_progress_window_s, with nothing moving near it to wait for, is
//! stuck, however feasible its band looks.

use super::params::NavParams;
use crate::geom::{normalize_angle, Pose2};
use std::collections::VecDeque;

/// Samples of the recent past, one per cycle.
#[derive(Debug, Default)]
pub(crate) struct Progress {
    /// (time (s), distance to the goal (m)) since the last recovery, over the oscillation
    /// window and the newest sample before it.
    toward_goal: VecDeque<(f64, f64)>,
    /// (time (s), pose) over the no-progress window.
    motion: VecDeque<(f64, Pose2)>,
}

impl Progress {
    /// Forgets everything (a new goal).
    pub(crate) fn clear(&mut self) {
        self.toward_goal.clear();
        self.motion.clear();
    }

    /// Records the distance to the goal at `t`; true when the oscillation recovery is due: the
    /// distance fell by less than oscillation_distance_m over the last oscillation_window_s
    /// while driving (`in_stop` false). The window then starts anew.
    pub(crate) fn oscillating(&mut self, p: &NavParams, t: f64, to_goal: f64, in_stop: bool) -> bool {
        self.toward_goal.push_back((t, to_goal));
        // Only the newest sample at least a window old is ever compared: drop the older ones.
        while self.toward_goal.len() > 2 && t - self.toward_goal[1].0 >= p.oscillation_window_s {
            self.toward_goal.pop_front();
        }
        let old = self
            .toward_goal
            .iter()
            .rev()
            .find(|(tp, _)| t - tp >= p.oscillation_window_s)
            .copied();
        let due = old.is_some_and(|(t_old, d_old)| {
            d_old - to_goal < p.oscillation_distance_m && t - t_old < p.oscillation_window_s + 0.5 && !in_stop
        });
        if due {
            self.toward_goal.clear();
        }
        due
    }

    /// Records the pose at `t`; true when over the whole no_progress_window_s the robot stayed
    /// within no_progress_distance_m of where the window began and turned less than
    /// no_progress_angle_rad from its heading then (`waiting`: a moving obstacle is near, and
    /// the window starts anew).
    pub(crate) fn stuck(&mut self, p: &NavParams, t: f64, pose: Pose2, waiting: bool) -> bool {
        if p.no_progress_window_s <= 0.0 || waiting {
            self.motion.clear();
            self.motion.push_back((t, pose));
            return false;
        }
        self.motion.push_back((t, pose));
        while self.motion.len() > 2 && t - self.motion[1].0 >= p.no_progress_window_s {
            self.motion.pop_front();
        }
        let (t0, first) = self.motion[0];
        if t - t0 < p.no_progress_window_s {
            return false;
        }
        self.motion.iter().all(|(_, q)| {
            q.pos().dist(first.pos()) < p.no_progress_distance_m
                && normalize_angle(q.theta - first.theta).abs() < p.no_progress_angle_rad
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_robot_shaking_in_place_is_stuck_and_one_turning_or_waiting_is_not() {
        let p = NavParams::default();
        let mut pr = Progress::default();
        let mut stuck_at = None;
        for k in 0..200 {
            let t = 0.1 * k as f64;
            let x = if k % 2 == 0 { 0.02 } else { -0.02 };
            if pr.stuck(&p, t, Pose2::new(x, 0.0, 0.0), false) {
                stuck_at = Some(t);
                break;
            }
        }
        let t = stuck_at.expect("shaking in place is no progress");
        assert!((t - p.no_progress_window_s).abs() < 0.15, "{t}");
        // Turning on the spot at 0.3 rad/s is progress.
        let mut pr = Progress::default();
        assert!((0..200).all(|k| !pr.stuck(&p, 0.1 * k as f64, Pose2::new(0.0, 0.0, 0.03 * k as f64), false)));
        // Waiting for a moving obstacle is not stuck.
        let mut pr = Progress::default();
        assert!((0..200).all(|k| !pr.stuck(&p, 0.1 * k as f64, Pose2::default(), true)));
    }

    #[test]
    fn the_oscillation_recovery_fires_after_its_window_without_progress() {
        let p = NavParams::default();
        let mut pr = Progress::default();
        let fired: Vec<usize> = (0..250)
            .filter(|&k| pr.oscillating(&p, 0.1 * k as f64, 5.0, false))
            .collect();
        assert_eq!(fired, vec![100, 201], "every 10 s of no progress");
        let mut pr = Progress::default();
        assert!((0..250).all(|k| !pr.oscillating(&p, 0.1 * k as f64, 20.0 - 0.05 * k as f64, false)));
    }
}
