//! Path post-processing: orientation (global_planner's `orientation_mode`), resampling at a
//! spacing, length and smoothness figures.

use crate::geom::{normalize_angle, Pose2, Vec2};
use serde::Serialize;

/// How path headings are set (global_planner's `orientation_mode`, same numbering).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OrientationMode {
    /// 0: every pose keeps the goal's heading, except the start's.
    #[default]
    None,
    /// 1: each pose faces the next one; the last takes the goal heading.
    Forward,
    /// 2: headings interpolate linearly from the start heading to the goal heading.
    Interpolate,
    /// 3: forward, then interpolated over the last `orientation_window_size` poses.
    ForwardThenInterpolate,
    /// 4: each pose faces away from the next (driving backwards).
    Backward,
    /// 5: each pose faces 90 degrees left of the direction of travel.
    Leftward,
    /// 6: each pose faces 90 degrees right of the direction of travel.
    Rightward,
}

impl OrientationMode {
    /// The mode for global_planner's integer parameter, if valid (0..=6).
    pub fn from_index(i: i64) -> Option<Self> {
        Some(match i {
            0 => Self::None,
            1 => Self::Forward,
            2 => Self::Interpolate,
            3 => Self::ForwardThenInterpolate,
            4 => Self::Backward,
            5 => Self::Leftward,
            6 => Self::Rightward,
            _ => return None,
        })
    }
}

/// Sets headings on `points` (world (m)) from the start heading `start_yaw` and goal heading
/// `goal_yaw` (rad); `window` is the look-ahead in poses for the direction of travel.
pub fn orient(points: &[Vec2], start_yaw: f64, goal_yaw: f64, mode: OrientationMode, window: usize) -> Vec<Pose2> {
    let n = points.len();
    let mut poses: Vec<Pose2> = points.iter().map(|p| Pose2::new(p.x, p.y, goal_yaw)).collect();
    if n == 0 {
        return poses;
    }
    let window = window.max(1);
    let travel = |i: usize| -> f64 {
        let j = (i + window).min(n - 1);
        let i0 = if j == i { i.saturating_sub(window) } else { i };
        let d = points[j.max(i)] - points[i0.min(j)];
        if d.norm() > 0.0 {
            d.angle()
        } else {
            goal_yaw
        }
    };
    let offset = match mode {
        OrientationMode::Backward => Some(std::f64::consts::PI),
        OrientationMode::Leftward => Some(std::f64::consts::FRAC_PI_2),
        OrientationMode::Rightward => Some(-std::f64::consts::FRAC_PI_2),
        OrientationMode::Forward | OrientationMode::ForwardThenInterpolate => Some(0.0),
        _ => None,
    };
    match (mode, offset) {
        (OrientationMode::Interpolate, _) => {
            let span = normalize_angle(goal_yaw - start_yaw);
            for (i, p) in poses.iter_mut().enumerate() {
                let t = if n > 1 { i as f64 / (n - 1) as f64 } else { 1.0 };
                p.theta = normalize_angle(start_yaw + span * t);
            }
        }
        (_, Some(off)) => {
            for (i, p) in poses.iter_mut().enumerate().take(n - 1) {
                p.theta = normalize_angle(travel(i) + off);
            }
            if mode == OrientationMode::ForwardThenInterpolate && n > 1 {
                let k0 = n.saturating_sub(window + 1);
                let a0 = poses[k0].theta;
                let span = normalize_angle(goal_yaw - a0);
                let m = (n - 1 - k0).max(1);
                for (k, p) in poses.iter_mut().enumerate().skip(k0) {
                    p.theta = normalize_angle(a0 + span * (k - k0) as f64 / m as f64);
                }
            }
        }
        _ => {}
    }
    poses[0].theta = if mode == OrientationMode::None {
        start_yaw
    } else {
        poses[0].theta
    };
    poses[n - 1].theta = goal_yaw;
    poses
}

/// Total length of a polyline (m).
pub fn length(points: &[Vec2]) -> f64 {
    points.windows(2).map(|s| s[0].dist(s[1])).sum()
}

/// The polyline resampled at arc-length `spacing` (m) (endpoints kept; the last gap may be shorter).
pub fn resample(points: &[Vec2], spacing: f64) -> Vec<Vec2> {
    if points.len() < 2 || !(spacing > 0.0) {
        return points.to_vec();
    }
    let mut out = vec![points[0]];
    let mut carry = 0.0;
    for s in points.windows(2) {
        let seg = s[0].dist(s[1]);
        if seg == 0.0 {
            continue;
        }
        let mut t = spacing - carry;
        while t <= seg {
            out.push(s[0] + (s[1] - s[0]) * (t / seg));
            t += spacing;
        }
        carry = seg - (t - spacing);
    }
    let last = points[points.len() - 1];
    if out.last().is_some_and(|p| p.dist(last) > 1e-9) {
        out.push(last);
    }
    out
}

/// Smoothness figures of a path, computed on it resampled at a fixed spacing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Smoothness {
    /// Path length (m).
    pub length_m: f64,
    /// Sum of |change of heading| between consecutive resampled segments (rad).
    pub total_turn_rad: f64,
    /// Largest discrete curvature |Δheading| / mean segment length (1/m).
    pub max_curvature: f64,
    /// Number of heading changes larger than 0.2 rad.
    pub kinks: usize,
}

/// Smoothness of `points` (m) after resampling at `spacing` (m).
pub fn smoothness(points: &[Vec2], spacing: f64) -> Smoothness {
    let r = resample(points, spacing);
    let mut total = 0.0;
    let mut max_k = 0.0f64;
    let mut kinks = 0;
    for w in r.windows(3) {
        let (a, b) = (w[1] - w[0], w[2] - w[1]);
        if a.norm() < 1e-12 || b.norm() < 1e-12 {
            continue;
        }
        let turn = normalize_angle(b.angle() - a.angle()).abs();
        total += turn;
        max_k = max_k.max(turn / (0.5 * (a.norm() + b.norm())));
        if turn > 0.2 {
            kinks += 1;
        }
    }
    Smoothness {
        length_m: length(points),
        total_turn_rad: total,
        max_curvature: max_k,
        kinks,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resample_keeps_spacing_and_endpoints() {
        let pts = [Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.05)];
        let r = resample(&pts, 0.25);
        assert_eq!(r[0], pts[0]);
        assert_eq!(*r.last().unwrap(), pts[2]);
        for s in r.windows(2).take(r.len() - 2) {
            // Chords across the corner are shorter than the arc spacing; none is longer.
            assert!(s[0].dist(s[1]) <= 0.25 + 1e-9);
        }
        assert_eq!(r.len(), 10);
    }

    #[test]
    fn smoothness_of_a_right_angle() {
        let pts = [Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0)];
        let s = smoothness(&pts, 0.1);
        assert!((s.total_turn_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-6);
        assert_eq!(s.kinks, 1);
        assert!((s.length_m - 2.0).abs() < 1e-12);
    }

    #[test]
    fn forward_orientation_faces_travel() {
        let pts = [Vec2::new(0.0, 0.0), Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0)];
        let p = orient(&pts, 0.0, 0.5, OrientationMode::Forward, 1);
        assert!((p[0].theta - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((p[1].theta - 0.0).abs() < 1e-12);
        assert_eq!(p[2].theta, 0.5);
        let q = orient(&pts, 0.0, 1.0, OrientationMode::Interpolate, 1);
        assert!((q[1].theta - 0.5).abs() < 1e-12);
    }
}
