//! The band: poses (x, y, θ) and the time intervals ΔT_k between them, its initialisation and
//! its resize — with the paper's trajectory density, which sets a shorter reference interval
//! where the band bends.

use crate::geom::{normalize_angle, Pose2, Vec2};

/// Poses and time intervals: `dts[k]` (s) is the time from `poses[k]` to `poses[k + 1]`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Band {
    /// Poses [m, m, rad]; the first and the last are fixed during optimisation.
    pub poses: Vec<Pose2>,
    /// Time intervals (s), one fewer than poses.
    pub dts: Vec<f64>,
}

/// Most segments an initial band gets, whatever the distance.
const MAX_INITIAL_SEGMENTS: f64 = 100_000.0;

impl Band {
    /// A straight band from `start` to `goal`, poses every `step` (m) heading along the line
    /// (the ends keep their headings), each interval `dt` (s); at least `min_samples` poses.
    pub fn straight(start: Pose2, goal: Pose2, step: f64, dt: f64, min_samples: usize) -> Self {
        Self::through(&[start.pos(), goal.pos()], start, goal, step, dt, min_samples)
    }

    /// A band along the polyline `path` (m) (first point = start, last = goal), resampled every
    /// `step` (m), with intervals `dt` (s); at least `min_samples` poses. A path longer than
    /// `max_samples` poses at `step` gets `max_samples` poses, spaced wider, their intervals
    /// stretched in proportion (the band stays as fast as `step / dt`, and bounded in size).
    pub fn through(path: &[Vec2], start: Pose2, goal: Pose2, step: f64, dt: f64, min_samples: usize) -> Self {
        Self::through_at_most(path, start, goal, step, dt, (min_samples, usize::MAX))
    }

    /// [`Band::through`] with at most `samples.1` poses and at least `samples.0`.
    pub fn through_at_most(
        path: &[Vec2],
        start: Pose2,
        goal: Pose2,
        step: f64,
        dt: f64,
        samples: (usize, usize),
    ) -> Self {
        let (min_samples, max_samples) = samples;
        let total = crate::global::path::length(path);
        let step = step.max(1e-6);
        // Capped so that an absurd request (a goal 1e300 m away) costs a bounded allocation.
        let cap = (max_samples.max(2) - 1).min(MAX_INITIAL_SEGMENTS as usize) as f64;
        let n_seg = ((total / step).ceil().min(cap) as usize).max(min_samples.max(2) - 1);
        let spacing = total / n_seg as f64;
        let dt = if spacing > step { dt * spacing / step } else { dt };
        let mut pts = crate::global::path::resample(path, spacing.max(1e-9));
        if pts.len() < 2 {
            pts = vec![start.pos(), goal.pos()];
        }
        while pts.len() < min_samples.max(2) {
            // Degenerate (start == goal): repeat the goal.
            pts.push(goal.pos());
        }
        let n = pts.len();
        let mut poses: Vec<Pose2> = (0..n)
            .map(|i| {
                let d = if i + 1 < n {
                    pts[i + 1] - pts[i]
                } else {
                    pts[i] - pts[i - 1]
                };
                let th = if d.norm() > 1e-9 { d.angle() } else { goal.theta };
                Pose2::new(pts[i].x, pts[i].y, th)
            })
            .collect();
        poses[0] = start;
        poses[n - 1] = goal;
        Self {
            dts: vec![dt; n - 1],
            poses,
        }
    }

    /// Drops the poses the vehicle has passed (teb's pruning): the first of the leading
    /// `look` poses nearest to `start` becomes the first pose, then set to `start`. Keeps at
    /// least `min_samples` poses.
    pub fn prune_to(&mut self, start: Pose2, look: usize, min_samples: usize) {
        let n = self.len();
        let upto = look.min(n.saturating_sub(min_samples.max(2)));
        let k = (0..=upto)
            .min_by(|&a, &b| {
                self.poses[a]
                    .pos()
                    .dist(start.pos())
                    .total_cmp(&self.poses[b].pos().dist(start.pos()))
            })
            .unwrap_or(0);
        if k > 0 {
            self.poses.drain(..k);
            self.dts.drain(..k);
        }
        self.poses[0] = start;
    }

    /// Number of poses.
    pub fn len(&self) -> usize {
        self.poses.len()
    }

    /// True when the band has no poses.
    pub fn is_empty(&self) -> bool {
        self.poses.is_empty()
    }

    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.dts.iter().sum()
    }

    /// Curvature of interval k, |Δθ_k| / ‖d_k‖ (1/m): the paper's 1/ρ_k of eq. 3. An interval
    /// shorter than 1 cm is a turn on the spot, not a bend of the path: 0 (else heading noise
    /// between coincident poses makes their weights huge and the resize never merges them).
    pub fn curvature(&self, k: usize) -> f64 {
        curvature_between(self.poses[k], self.poses[k + 1])
    }

    /// The density weight of interval k: 1 + gain · curvature (the paper's eq. 4 with a unit
    /// base so that straight intervals keep a time cost), or 1 without density.
    pub fn density_weight(&self, k: usize, density: bool, gain: f64) -> f64 {
        if density {
            1.0 + gain * self.curvature(k)
        } else {
            1.0
        }
    }

    /// The density weight intervals k and k + 1 would have once merged (the bend from pose k to
    /// pose k + 2): a merge the next pass would split again is not made.
    fn merged_weight(&self, k: usize, density: bool, gain: f64) -> f64 {
        if density {
            1.0 + gain * curvature_between(self.poses[k], self.poses[k + 2])
        } else {
            1.0
        }
    }

    /// One resize pass: an interval longer than its reference + hysteresis is split, one shorter
    /// than its reference − hysteresis is merged with the next when the merged interval stays
    /// within both references + hysteresis and its own (the merged bend's); the reference of
    /// interval k is `dt_ref / density_weight(k)`, so bends keep short intervals. Returns whether
    /// it changed.
    pub fn resize(&mut self, dt_ref: f64, hysteresis: f64, min: usize, max: usize, density: bool, gain: f64) -> bool {
        let mut changed = false;
        let mut k = 0;
        while k < self.dts.len() {
            let reference = dt_ref / self.density_weight(k, density, gain);
            let dt = self.dts[k];
            if dt > reference + hysteresis && self.poses.len() < max {
                let (a, b) = (self.poses[k], self.poses[k + 1]);
                let mid = Pose2::new(
                    0.5 * (a.x + b.x),
                    0.5 * (a.y + b.y),
                    normalize_angle(a.theta + 0.5 * normalize_angle(b.theta - a.theta)),
                );
                self.poses.insert(k + 1, mid);
                self.dts[k] = 0.5 * dt;
                self.dts.insert(k + 1, 0.5 * dt);
                changed = true;
                k += 2;
            } else if dt < reference - hysteresis
                && self.poses.len() > min
                && k + 1 < self.dts.len()
                && dt + self.dts[k + 1]
                    <= reference
                        .min(dt_ref / self.density_weight(k + 1, density, gain))
                        .min(dt_ref / self.merged_weight(k, density, gain))
                        + hysteresis
            {
                self.poses.remove(k + 1);
                let next = self.dts.remove(k + 1);
                self.dts[k] = dt + next;
                changed = true;
                k += 1;
            } else {
                k += 1;
            }
        }
        changed
    }
}

/// Curvature between two poses, |Δθ| / distance (1/m); 0 below 1 cm (a turn on the spot).
fn curvature_between(a: Pose2, b: Pose2) -> f64 {
    let d = a.pos().dist(b.pos());
    if d < 0.01 {
        return 0.0;
    }
    normalize_angle(b.theta - a.theta).abs() / d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_band_spacing_and_ends() {
        let b = Band::straight(Pose2::new(-4.0, 0.0, 0.3), Pose2::new(4.0, 0.0, -0.2), 0.12, 0.3, 3);
        assert_eq!(b.poses.len(), 68);
        assert_eq!(b.poses[0].theta, 0.3);
        assert_eq!(b.poses[67].theta, -0.2);
        assert!((b.duration() - 67.0 * 0.3).abs() < 1e-9);
    }

    #[test]
    fn resize_splits_long_and_merges_short_intervals_with_density_in_bends() {
        let mut b = Band::straight(Pose2::new(0.0, 0.0, 0.0), Pose2::new(4.0, 0.0, 0.0), 1.0, 1.0, 3);
        assert!(b.resize(0.3, 0.1, 3, 100, false, 1.0));
        assert!(b.dts.iter().all(|&d| d <= 0.5 + 1e-12));
        let mut c = b.clone();
        c.dts.iter_mut().for_each(|d| *d = 0.05);
        c.resize(0.3, 0.1, 3, 100, false, 1.0);
        assert!(c.len() < b.len());
        // A bend: the density reference is shorter there, so it keeps more poses.
        let mut bend = Band::through(
            &[Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0), Vec2::new(2.0, 2.0)],
            Pose2::new(0.0, 0.0, 0.0),
            Pose2::new(2.0, 2.0, 1.57),
            0.1,
            0.3,
            3,
        );
        bend.dts.iter_mut().for_each(|d| *d = 0.15);
        let mut plain = bend.clone();
        bend.resize(0.3, 0.1, 3, 500, true, 2.0);
        plain.resize(0.3, 0.1, 3, 500, false, 2.0);
        let near = |b: &Band| {
            b.poses
                .iter()
                .filter(|q| q.pos().dist(Vec2::new(2.0, 0.0)) < 0.35)
                .count()
        };
        assert!(near(&bend) > near(&plain), "{} vs {}", near(&bend), near(&plain));
    }

    /// Two short, nearly straight intervals whose poses fold back (pose 2 beside pose 0): merged,
    /// they would be a sharp bend the next pass splits again — the merge is not made, and the
    /// band is a fixed point of the resize (before, warm cycles alternated merges and splits).
    #[test]
    fn a_merge_the_next_pass_would_split_is_not_made() {
        let mut b = Band {
            poses: vec![
                Pose2::new(0.0, 0.0, 0.0),
                Pose2::new(0.2, 0.0, 0.0),
                Pose2::new(0.02, 0.0, 0.1),
                Pose2::new(1.0, 0.0, 0.1),
            ],
            dts: vec![0.09, 0.09, 0.3],
        };
        assert!(!b.resize(0.3, 0.1, 3, 100, true, 1.0));
        assert_eq!(b.len(), 4);
        // Without density the fold is no bend: the short intervals merge.
        assert!(b.resize(0.3, 0.1, 3, 100, false, 1.0));
        assert_eq!(b.len(), 3);
    }

    /// Poses bunched at one spot with a little heading noise (a band stalled while turning on the
    /// spot) are merged by the density resize instead of being kept as sharp bends.
    #[test]
    fn coincident_poses_with_heading_noise_are_merged() {
        let mut b = Band::straight(Pose2::new(0.0, 0.0, 0.0), Pose2::new(2.0, 0.0, 0.0), 0.1, 0.3, 3);
        let (n0, at) = (b.len(), b.poses[0]);
        for (k, q) in b.poses.iter_mut().enumerate().take(8).skip(1) {
            *q = Pose2::new(at.x, at.y, 0.006 * k as f64);
        }
        for dt in b.dts.iter_mut().take(8) {
            *dt = 0.12;
        }
        b.resize(0.3, 0.1, 3, 500, true, 1.0);
        let bunched = b.poses.iter().filter(|q| q.pos().dist(at.pos()) < 1e-9).count();
        assert!(
            bunched <= 4,
            "{bunched} poses still at the start (of {n0} -> {})",
            b.len()
        );
    }
}
