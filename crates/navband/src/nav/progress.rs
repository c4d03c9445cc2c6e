//! Progress of the robot over time: the oscillation recovery's window on the distance to the
//! goal (teb's oscillation idea), and the no-progress window on motion itself — a robot that
//! neither moves nor turns for no_progress_window_s, with nothing moving near it to wait for, is
//! stuck, however feasible its band looks; and the stall window, the same test over
//! stall_reset_s while feasible bands are followed; and whether a shrink-horizon goal would be
//! progress at all.

use super::params::NavParams;
use crate::geom::{normalize_angle, Pose2};
use std::collections::VecDeque;

/// A shrink-horizon goal must bring the robot nearer its goal by at least this share of the way
/// to it (a heading within 60° of the goal's): ZARA1 pair 344 turned round for 5 s toward a pose
/// 1.5 m aside that was 0.09 m nearer the goal.
const SHRINK_MIN_GAIN: f64 = 0.5;
/// The shrink-horizon backup shrinks only a horizon longer than this (m), teb's figure.
const SHRINK_MIN_TO_GOAL_M: f64 = 2.0;

/// Samples of the recent past, one per cycle.
#[derive(Debug, Default)]
pub(crate) struct Progress {
    /// (time (s), distance to the goal (m)) since the last recovery, over the oscillation
    /// window and the newest sample before it.
    toward_goal: VecDeque<(f64, f64)>,
    /// (time (s), pose) over the no-progress window.
    motion: VecDeque<(f64, Pose2)>,
    /// Since when (s), and from where, feasible bands have kept the robot in place.
    stall: Option<(f64, Pose2)>,
}

impl Progress {
    /// Forgets everything (a new goal).
    pub(crate) fn clear(&mut self) {
        self.toward_goal.clear();
        self.motion.clear();
        self.stall = None;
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

    /// Records the pose at `t`; true when the stall reset is due: over the last stall_reset_s
    /// the robot followed feasible bands (`following`) with nothing moving near it (`waiting`
    /// false), moved less than `far` (m) and turned less than `turned` (rad) from where the
    /// window began. The window then starts anew.
    pub(crate) fn stalled(
        &mut self,
        p: &NavParams,
        t: f64,
        pose: Pose2,
        (far, turned): (f64, f64),
        following: bool,
        waiting: bool,
    ) -> bool {
        if p.stall_reset_s <= 0.0 || waiting || !following {
            self.stall = None;
            return false;
        }
        let (since, at) = *self.stall.get_or_insert((t, pose));
        if at.pos().dist(pose.pos()) >= far || normalize_angle(pose.theta - at.theta).abs() >= turned {
            self.stall = Some((t, pose));
            return false;
        }
        let due = t - since >= p.stall_reset_s;
        if due {
            self.stall = None;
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

/// The shrink-horizon goal for a robot at `here` with `goal` to reach: the pose halfway along
/// `band`, when more than SHRINK_MIN_TO_GOAL_M are left to the goal, that pose is more than
/// 0.5 m from the robot and the way to it brings the robot nearer the goal by at least
/// SHRINK_MIN_GAIN of its length. A band knotted round predicted people has its middle anywhere,
/// beyond the goal, behind the robot or off to its side: then None.
pub(crate) fn shrink_goal(band: &[Pose2], here: Pose2, goal: Pose2) -> Option<Pose2> {
    let n = band.len();
    if n < 6 {
        return None;
    }
    let mid = band[n / 2];
    let to_goal = here.pos().dist(goal.pos());
    let step = mid.pos().dist(here.pos());
    let gain = to_goal - mid.pos().dist(goal.pos());
    (to_goal > SHRINK_MIN_TO_GOAL_M && step > 0.5 && gain >= SHRINK_MIN_GAIN * step).then_some(mid)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shrink_goal_is_taken_only_where_it_is_progress() {
        let line = |from: f64, to: f64| -> Vec<Pose2> {
            (0..=10)
                .map(|i| Pose2::new(from + (to - from) * i as f64 / 10.0, 0.0, 0.0))
                .collect()
        };
        let here = Pose2::new(0.0, 0.0, 0.0);
        let goal = Pose2::new(10.0, 0.0, 0.0);
        // A band toward the goal: its middle, 5 m on.
        assert_eq!(shrink_goal(&line(0.0, 10.0), here, goal).map(|m| m.x), Some(5.0));
        // A band that doubles back behind the robot: no goal there.
        assert_eq!(shrink_goal(&line(0.0, -6.0), here, goal), None);
        // A band off to the side, its middle 1.6 m away and 0.4 m nearer the goal: no goal
        // there (ZARA1 pair 344 turned round for one such).
        let aside: Vec<Pose2> = (0..=10)
            .map(|i| Pose2::new(0.1 * i as f64, 0.3 * i as f64, 0.0))
            .collect();
        assert_eq!(shrink_goal(&aside, here, goal), None);
        // 1.5 m from the goal, a band that overshoots it: none either.
        let near = Pose2::new(8.5, 0.0, 0.0);
        assert_eq!(shrink_goal(&line(8.5, 14.0), near, goal), None);
        // Too short a band to have a middle worth planning to.
        assert_eq!(shrink_goal(&line(0.0, 10.0)[..5], here, goal), None);
    }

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

    #[test]
    fn the_stall_reset_fires_on_a_dither_after_its_window_but_not_while_driving_or_waiting() {
        let p = NavParams::default();
        let still = (0.025, 0.025);
        let dither = |k: usize| Pose2::new(if k % 2 == 0 { 0.001 } else { -0.001 }, 0.0, 0.0);
        let mut pr = Progress::default();
        let fired: Vec<usize> = (0..12)
            .filter(|&k| pr.stalled(&p, 0.1 * k as f64, dither(k), still, true, false))
            .collect();
        assert_eq!(fired, vec![5, 11], "every 0.5 s at 10 Hz, the window anew after each");
        let mut pr = Progress::default();
        let driving = |k: usize| Pose2::new(0.05 * k as f64, 0.0, 0.0);
        assert!((0..50).all(|k| !pr.stalled(&p, 0.1 * k as f64, driving(k), still, true, false)));
        let mut pr = Progress::default();
        assert!((0..50).all(|k| !pr.stalled(&p, 0.1 * k as f64, dither(k), still, true, true)));
        assert!((0..50).all(|k| !pr.stalled(&p, 0.1 * k as f64, dither(k), still, false, false)));
    }
}
