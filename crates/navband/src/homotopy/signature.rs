//! Homotopy signatures of trajectories among static and moving obstacles.
//!
//! For each obstacle, the signature holds the angle the vector from the obstacle to the vehicle
//! sweeps along the trajectory, with the obstacle taken at its predicted position *at the same
//! instant* (rad). For a static point obstacle this is the winding angle whose difference between
//! two paths with the same ends is 2π times an integer — the complex-analysis H-signature's
//! information (Bhattacharya's Im ∫ dz / (z − o), one per obstacle). For a moving obstacle it is
//! the winding in the obstacle's frame, i.e. the space-time (x, y, t) class: passing in front of a
//! crossing obstacle sweeps the opposite way from passing behind it. Two signatures are the same
//! class when every component differs by less than π (arrival times may differ, so the ends of a
//! moving obstacle's relative vector are not exactly shared).

use crate::geom::{normalize_angle, Vec2};
use crate::obstacle::shape::segment;
use crate::obstacle::ObstacleMotion;
use crate::obstacle::PredictedObstacle;
use crate::teb::Band;
use std::f64::consts::PI;

/// A trajectory's signature: one swept angle per obstacle (rad).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Signature(pub Vec<f64>);

impl Signature {
    /// The signature of timed samples (t (s), position (m)). Between two samples the vector
    /// from an obstacle to the vehicle must turn by less than π per sub-step: the stretch is cut
    /// into pieces at most `step` (m) long, or longer where the relative path stays far from the
    /// obstacle (half its distance, less the bow an accelerating obstacle adds) — the far
    /// obstacles of a band then cost one angle per sample.
    pub fn of_samples(samples: &[(f64, Vec2)], obstacles: &[PredictedObstacle], step: f64) -> Self {
        let mut out = vec![0.0; obstacles.len()];
        let Some(&(t_first, p_first)) = samples.first() else {
            return Self(out);
        };
        for (j, o) in obstacles.iter().enumerate() {
            // Static and constant-velocity obstacles leave the relative path straight.
            let straight = matches!(
                o.motion,
                None | Some(ObstacleMotion::Static { .. } | ObstacleMotion::ConstantVelocity { .. })
            );
            let mut r0 = p_first - o.at(t_first);
            let mut prev = angle(r0);
            for w in samples.windows(2) {
                let ((t0, p0), (t1, p1)) = (w[0], w[1]);
                let r1 = p1 - o.at(t1);
                // The relative path is the chord r0 -> r1 bent by at most |Δv| (t1 - t0) / 8.
                let bow = if !straight {
                    (o.velocity(t1) - o.velocity(t0)).norm() * (t1 - t0) / 8.0
                } else {
                    0.0
                };
                let clear = (segment(Vec2::default(), r0, r1).0 - bow).max(0.0);
                let piece = step.max(0.5 * clear);
                let m = (((r1 - r0).norm() + 8.0 * bow) / piece).ceil().clamp(1.0, 1e5) as usize;
                for i in 1..m {
                    let f = i as f64 / m as f64;
                    let t = t0 + (t1 - t0) * f;
                    let a = angle(p0 + (p1 - p0) * f - o.at(t));
                    out[j] += normalize_angle(a - prev);
                    prev = a;
                }
                let a = angle(r1);
                out[j] += normalize_angle(a - prev);
                prev = a;
                r0 = r1;
            }
        }
        Self(out)
    }

    /// The signature of a band, its poses at their times (subdivided 0.1 m apart).
    pub fn of_band(band: &Band, obstacles: &[PredictedObstacle]) -> Self {
        let mut t = 0.0;
        let mut samples = Vec::with_capacity(band.len());
        for (k, q) in band.poses.iter().enumerate() {
            samples.push((t, q.pos()));
            if k < band.dts.len() {
                t += band.dts[k];
            }
        }
        Self::of_samples(&samples, obstacles, 0.1)
    }

    /// The signature of an untimed path driven at `speed` (m/s) from t = 0 (subdivided 0.1 m
    /// apart).
    pub fn of_path(path: &[Vec2], speed: f64, obstacles: &[PredictedObstacle]) -> Self {
        let mut s = 0.0;
        let mut samples = Vec::with_capacity(path.len());
        for (i, &p) in path.iter().enumerate() {
            if i > 0 {
                s += path[i - 1].dist(p);
            }
            samples.push((s / speed.max(1e-3), p));
        }
        Self::of_samples(&samples, obstacles, 0.1)
    }

    /// Whether `self` and `other` are the same class (every component within π).
    pub fn same_class(&self, other: &Self) -> bool {
        self.0.len() == other.0.len() && self.0.iter().zip(&other.0).all(|(a, b)| (a - b).abs() < PI)
    }
}

fn angle(v: Vec2) -> f64 {
    v.y.atan2(v.x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obstacle::Shape;

    #[test]
    fn left_and_right_of_a_static_obstacle_differ_by_a_full_turn() {
        let o = [PredictedObstacle::fixed(Shape::Point, Vec2::new(0.0, 0.0))];
        let (s, g) = (Vec2::new(-2.0, 0.0), Vec2::new(2.0, 0.0));
        let above = Signature::of_path(&[s, Vec2::new(0.0, 1.0), g], 0.4, &o);
        let below = Signature::of_path(&[s, Vec2::new(0.0, -1.0), g], 0.4, &o);
        let above2 = Signature::of_path(&[s, Vec2::new(-0.5, 0.7), Vec2::new(1.0, 2.0), g], 0.4, &o);
        assert!(((above.0[0] - below.0[0]).abs() - 2.0 * PI).abs() < 1e-9);
        assert!(!above.same_class(&below));
        assert!(above.same_class(&above2));
    }

    #[test]
    fn in_front_of_and_behind_a_crossing_obstacle_are_different_classes() {
        // The obstacle crosses the straight path x = 0 upwards at t = 10 s; the same straight
        // path passes before it (fast) or after it (slow).
        let o = [PredictedObstacle::moving(
            Shape::Point,
            ObstacleMotion::ConstantVelocity {
                position: Vec2::new(0.0, -3.0),
                velocity: Vec2::new(0.0, 0.3),
            },
        )];
        let path = [Vec2::new(-4.0, 0.0), Vec2::new(4.0, 0.0)];
        let early = Signature::of_path(&path, 0.8, &o); // at x = 0 at t = 5 s
        let late = Signature::of_path(&path, 0.25, &o); // at x = 0 at t = 16 s
        let early2 = Signature::of_path(&path, 0.7, &o);
        assert!(!early.same_class(&late), "{early:?} vs {late:?}");
        assert!(early.same_class(&early2));
        // Frozen at t = 0 the obstacle is below both: one class, which is what a purely
        // spatial signature would say.
        let frozen = [PredictedObstacle::fixed(Shape::Point, Vec2::new(0.0, -3.0))];
        assert!(Signature::of_path(&path, 0.8, &frozen).same_class(&Signature::of_path(&path, 0.25, &frozen)));
    }
}
