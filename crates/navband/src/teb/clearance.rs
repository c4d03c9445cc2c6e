//! The one clearance sampler of a band: the footprint along the interpolated trajectory (each
//! interval sampled at most 5 cm and, for a footprint that is not round, 0.05 rad apart), from the
//! walls of a map and from the obstacles — frozen at their t = 0 positions (along the path), or
//! at their predicted positions at every instant (over time, also at most `dt` s apart).

use super::band::Band;
use crate::geom::{normalize_angle, Pose2};
use crate::map::DistanceField;
use crate::obstacle::PredictedObstacle;
use crate::vehicle::Footprint;

/// How the sampler treats time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sampling {
    /// Along the path: obstacles frozen at t = 0, samples at most `step_m` (m) apart.
    Path {
        /// Largest distance between samples (m).
        step_m: f64,
    },
    /// Over time: obstacles at their predicted position at each sample's instant, samples at most
    /// `dt_s` (s) and 5 cm apart.
    Time {
        /// Largest time between samples (s).
        dt_s: f64,
    },
}

/// The sampler's figures (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    /// From the static obstacles and the walls (every obstacle, frozen, along the path).
    pub fixed: f64,
    /// From every obstacle and the walls.
    pub all: f64,
}

/// Largest heading change between samples of a footprint that is not round (rad).
const TURN_STEP_RAD: f64 = 0.05;
/// Largest distance between samples over time (m).
const TIME_STEP_M: f64 = 0.05;
/// How much the walls' clearance can change per metre the footprint's outline moves: √2 for the
/// bilinear interpolation of a 1-Lipschitz distance, 1% more for its f32 rounding.
const WALL_LIPSCHITZ: f64 = std::f64::consts::SQRT_2 * 1.01;
/// Most samples per interval, whatever its length or duration (bounds the work on absurd bands).
const MAX_SAMPLES_PER_INTERVAL: f64 = 10_000.0;

/// Samples the clearance of `b`'s footprint as `sampling` says.
pub fn sample(
    b: &Band,
    obstacles: &[PredictedObstacle],
    field: Option<&DistanceField>,
    footprint: &Footprint,
    sampling: Sampling,
) -> Clearance {
    sample_above(b, obstacles, field, footprint, sampling, f64::NEG_INFINITY)
}

/// [`sample`], stopping as soon as `all` falls below `floor` (m): then the figures are those of
/// the samples so far (`all` below `floor`, the full figure lower still); otherwise exact.
pub fn sample_above(
    b: &Band,
    obstacles: &[PredictedObstacle],
    field: Option<&DistanceField>,
    footprint: &Footprint,
    sampling: Sampling,
    floor: f64,
) -> Clearance {
    let (mut fixed, mut all) = (f64::INFINITY, f64::INFINITY);
    let mut t0 = 0.0;
    let reach = footprint.bounding_radius();
    let over_time = matches!(sampling, Sampling::Time { .. });
    let at = |o: &PredictedObstacle, t: f64| if over_time { o.at(t) } else { o.position };
    let moving = |o: &PredictedObstacle| over_time && o.is_dynamic();
    let mut skip: Vec<bool> = Vec::with_capacity(obstacles.len());
    // The last exact wall clearance (m) and where it was taken.
    let mut wall_ref: Option<(f64, Pose2)> = None;
    for k in 0..b.dts.len() {
        let (a, c) = (b.poses[k], b.poses[k + 1]);
        let dth = normalize_angle(c.theta - a.theta);
        let turn = if footprint.is_round() {
            0.0
        } else {
            dth.abs() / TURN_STEP_RAD
        };
        let len = a.pos().dist(c.pos());
        let m = match sampling {
            Sampling::Path { step_m } => (len / step_m).max(turn),
            Sampling::Time { dt_s } => (b.dts[k] / dt_s).max(len / TIME_STEP_M).max(turn),
        };
        let m = (m.ceil().min(MAX_SAMPLES_PER_INTERVAL) as usize).max(1);
        // An obstacle whose distance at the interval's start exceeds the best clearance so far
        // (of the figure it counts in) by more than both can move during the interval cannot
        // lower it: skip its samples.
        let t1 = t0 + b.dts[k];
        skip.clear();
        skip.extend(obstacles.iter().map(|o| {
            let moves = if moving(o) {
                let (p0, p1) = (o.at(t0), o.at(t1));
                p0.dist(p1)
                    .max(o.velocity(t0).norm() * b.dts[k])
                    .max(o.velocity(t1).norm() * b.dts[k])
            } else {
                0.0
            };
            let d = o.shape.distance(at(o, t0), a.pos()).0 - reach;
            let best = if moving(o) { all } else { fixed };
            best.is_finite() && d - 1.5 * moves - len > best
        }));
        for i in 0..=m {
            let f = i as f64 / m as f64;
            let q = a.pos() + (c.pos() - a.pos()) * f;
            let pose = Pose2::new(q.x, q.y, a.theta + dth * f);
            let t = t0 + f * b.dts[k];
            for (o, far) in obstacles.iter().zip(&skip) {
                if !far {
                    let d = footprint.clearance(pose, &o.shape, at(o, t)).0;
                    all = all.min(d);
                    if !moving(o) {
                        fixed = fixed.min(d);
                    }
                }
            }
            if let Some(fl) = field {
                // The walls are sampled only where they could lower `fixed` (and so `all`, which
                // is never above it), so the figures are exactly the same: not while the last
                // exact clearance, less how far the outline can have moved since (the bilinear
                // field of a 1-Lipschitz distance changes by at most √2 per metre; 1% more for
                // its f32 rounding), stays at or above it, nor where a cheap lower bound does.
                let near = wall_ref.is_none_or(|(d, q): (f64, Pose2)| {
                    let moved = q.pos().dist(pose.pos()) + reach * normalize_angle(pose.theta - q.theta).abs();
                    d - WALL_LIPSCHITZ * moved < fixed
                });
                if near && (footprint.is_round() || footprint.field_clearance_lower_bound(pose, fl) < fixed) {
                    let d = footprint.field_clearance(pose, fl).0;
                    wall_ref = Some((d, pose));
                    fixed = fixed.min(d);
                    all = all.min(d);
                }
            }
            if all < floor {
                return Clearance { fixed, all };
            }
        }
        t0 += b.dts[k];
    }
    Clearance { fixed, all }
}

/// Clearance along the path (m), obstacles frozen at t = 0, samples at most `step` (m) apart.
pub fn dense_clearance_with(
    b: &Band,
    obstacles: &[PredictedObstacle],
    field: Option<&DistanceField>,
    footprint: &Footprint,
    step: f64,
) -> f64 {
    sample(b, obstacles, field, footprint, Sampling::Path { step_m: step }).fixed
}

/// Clearance over time (m): every obstacle at its predicted position at each instant, samples at
/// most `dt` (s) and 5 cm apart, walls included.
pub fn dense_predicted_clearance(
    b: &Band,
    obstacles: &[PredictedObstacle],
    field: Option<&DistanceField>,
    footprint: &Footprint,
    dt: f64,
) -> f64 {
    sample(b, obstacles, field, footprint, Sampling::Time { dt_s: dt }).all
}

/// [`dense_predicted_clearance`], stopping as soon as it falls below `floor` (m): exact when it
/// is returned at or above `floor`, else some figure below `floor`.
pub fn dense_predicted_clearance_above(
    b: &Band,
    obstacles: &[PredictedObstacle],
    field: Option<&DistanceField>,
    footprint: &Footprint,
    dt: f64,
    floor: f64,
) -> f64 {
    sample_above(b, obstacles, field, footprint, Sampling::Time { dt_s: dt }, floor).all
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Vec2;
    use crate::obstacle::{ObstacleMotion, Shape};

    #[test]
    fn sampling_above_a_floor_is_exact_above_it_and_stops_below_it() {
        // A 2 m band along x past a person walking down across it.
        let poses: Vec<Pose2> = (0..=10).map(|i| Pose2::new(0.2 * f64::from(i), 0.0, 0.0)).collect();
        let b = Band {
            dts: vec![0.2; poses.len() - 1],
            poses,
        };
        let person = [PredictedObstacle::moving(
            Shape::Circle { radius: 0.25 },
            ObstacleMotion::ConstantVelocity {
                position: Vec2::new(1.5, 1.5),
                velocity: Vec2::new(0.0, -0.5),
            },
        )];
        let fp = Footprint::Circular { radius: 0.2 };
        let full = dense_predicted_clearance(&b, &person, None, &fp, 0.05);
        assert!(full > 0.0 && full < 1.0, "{full}");
        for floor in [f64::NEG_INFINITY, full - 0.1, full] {
            assert_eq!(
                dense_predicted_clearance_above(&b, &person, None, &fp, 0.05, floor),
                full
            );
        }
        let cut = dense_predicted_clearance_above(&b, &person, None, &fp, 0.05, full + 0.2);
        assert!(cut < full + 0.2 && cut >= full, "{cut} {full}");
    }

    #[test]
    fn the_walls_skipped_samples_could_not_have_lowered_the_clearance() {
        // A 4.5 m rectangle driving 20 m and turning beside a wall along y = -2 (a 0.2 m grid).
        let info = crate::map::GridInfo {
            width: 150,
            height: 60,
            resolution: 0.2,
            origin: Vec2::new(-5.0, -6.0),
            origin_yaw: 0.0,
        };
        let wall: Vec<bool> = (0..info.width * info.height).map(|k| k / info.width < 20).collect();
        let field = DistanceField::from_mask(info, &wall);
        let fp = Footprint::Polygon {
            vertices: vec![[-1.0, -0.8], [3.5, -0.8], [3.5, 0.8], [-1.0, 0.8]],
        };
        let (a, c) = (Pose2::new(0.0, 0.0, 0.0), Pose2::new(20.0, 0.5, -0.3));
        let b = Band {
            poses: vec![a, c],
            dts: vec![2.0],
        };
        let step = 0.05;
        let got = sample(&b, &[], Some(&field), &fp, Sampling::Path { step_m: step }).fixed;
        // Every sample the sampler takes, each evaluated exactly.
        let m = (a.pos().dist(c.pos()) / step).max(0.3 / TURN_STEP_RAD).ceil() as usize;
        let exact = (0..=m)
            .map(|i| {
                let f = i as f64 / m as f64;
                let q = a.pos() + (c.pos() - a.pos()) * f;
                fp.field_clearance(
                    Pose2::new(q.x, q.y, a.theta + normalize_angle(c.theta - a.theta) * f),
                    &field,
                )
                .0
            })
            .fold(f64::INFINITY, f64::min);
        assert_eq!(got, exact);
        assert!(exact > 0.0 && exact < 2.0, "{exact}");
    }
}
