//! The one clearance sampler of a band: the footprint along the interpolated trajectory (each
//! interval sampled at most 5 cm and, for a footprint that is not round, 0.05 rad apart), from the
//! walls of a map and from the obstacles — frozen at their t = 0 positions (along the path), or
//! at their predicted positions at every instant (over time, also at most `dt` s apart). The walls
//! stand still and are sampled along the path only, at most max(5 cm, half a field cell) apart.
//! Samples that could not lower a figure are skipped (Lipschitz bounds), so the figures are those
//! of every sample.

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
/// How much the walls' clearance can change per metre the footprint's outline moves.
const WALL_LIPSCHITZ: f64 = crate::map::FIELD_LIPSCHITZ;
/// What the skipped samples leave to rounding (m): a sample is skipped only where its bound
/// clears the figure by this much, so equal clearances a few ulps apart are all taken.
const ROUNDING_M: f64 = 1e-9;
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
    let reach = footprint.bounding_radius();
    let over_time = matches!(sampling, Sampling::Time { .. });
    let at = |o: &PredictedObstacle, t: f64| if over_time { o.at(t) } else { o.position };
    let moving = |o: &PredictedObstacle| over_time && o.is_dynamic();
    // A sample is skipped where it could not lower the figure it counts in, so the figures are
    // exactly those of every sample. The footprint's outline moves between samples no farther
    // than the path's length plus the reach times the turn between them, and an obstacle no
    // farther than its top speed over the band times the time: a clearance changes by at most
    // the sum of the two (the walls': √2 times it, the bilinear field's slope, 1% more for its
    // f32 rounding; an obstacle's: 1% more for rounding). With `progress` = path length + reach
    // × turn (+ top speed × time for an obstacle) since the band's start, a clearance d taken
    // where the figure was `best` cannot be undercut before the progress has grown by
    // (d − best − ROUNDING_M) / slope; `best` only falls, so that stays true.
    let duration: f64 = b.dts.iter().sum();
    let top_speed: Vec<f64> = obstacles
        .iter()
        .map(|o| if moving(o) { o.max_speed(0.0, duration) } else { 0.0 })
        .collect();
    let mut until = vec![f64::NEG_INFINITY; obstacles.len()];
    let mut wall_until = f64::NEG_INFINITY;
    let (mut t0, mut gone) = (0.0, 0.0);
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
        // The walls stand still: they are sampled along the path only, every `wall_stride`-th
        // sample (and the interval's end), at most `wall_step` apart and 0.05 rad for a
        // footprint that is not round.
        let wall_stride = field.map_or(1, |fl| {
            let step = match sampling {
                Sampling::Path { step_m } => step_m,
                Sampling::Time { .. } => TIME_STEP_M,
            };
            let wall_step = step.max(0.5 * fl.info.resolution);
            let by_len = if len > 0.0 {
                wall_step * m as f64 / len
            } else {
                f64::INFINITY
            };
            let by_turn = if turn > 0.0 { m as f64 / turn } else { f64::INFINITY };
            (by_len.min(by_turn).floor().min(m as f64) as usize).max(1)
        });
        // The outline's way per unit of interpolation within the interval (m).
        let way = len + reach * dth.abs();
        for i in 0..=m {
            let f = i as f64 / m as f64;
            let q = a.pos() + (c.pos() - a.pos()) * f;
            let pose = Pose2::new(q.x, q.y, a.theta + dth * f);
            let t = t0 + f * b.dts[k];
            let here = gone + way * f;
            for (j, o) in obstacles.iter().enumerate() {
                let progress = here + top_speed[j] * t;
                if progress <= until[j] {
                    continue;
                }
                let d = footprint.clearance(pose, &o.shape, at(o, t)).0;
                all = all.min(d);
                if !moving(o) {
                    fixed = fixed.min(d);
                }
                let best = if moving(o) { all } else { fixed };
                until[j] = if progress.is_finite() {
                    progress + (d - best - ROUNDING_M) / 1.01
                } else {
                    f64::NEG_INFINITY
                };
            }
            if let Some(fl) = field.filter(|_| (i % wall_stride == 0 || i == m) && here > wall_until) {
                // Exact where it is below `fixed`, else a lower bound at or above it (the
                // outline's pieces whose cheap lower bound shows it are not sampled).
                let d = footprint.field_distance_below(pose, fl, fixed);
                fixed = fixed.min(d);
                all = all.min(d);
                wall_until = wall_until.max(here + (d - fixed - ROUNDING_M) / WALL_LIPSCHITZ);
            }
            if all < floor {
                return Clearance { fixed, all };
            }
        }
        t0 += b.dts[k];
        gone += way;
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
pub(crate) mod tests {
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

    /// A wall along y = -2 on a 0.2 m grid, and a car's 4.5 x 1.6 m rectangle.
    pub(crate) fn car_beside_a_wall() -> (DistanceField, Footprint) {
        let info = crate::map::GridInfo {
            width: 150,
            height: 60,
            resolution: 0.2,
            origin: Vec2::new(-5.0, -6.0),
            origin_yaw: 0.0,
        };
        let wall: Vec<bool> = (0..info.width * info.height).map(|k| k / info.width < 20).collect();
        let car = Footprint::Polygon {
            vertices: vec![[-1.0, -0.8], [3.5, -0.8], [3.5, 0.8], [-1.0, 0.8]],
        };
        (DistanceField::from_mask(info, &wall), car)
    }

    #[test]
    fn the_walls_skipped_samples_could_not_have_lowered_the_clearance() {
        // The rectangle driving 20 m and turning beside the wall.
        let (field, fp) = car_beside_a_wall();
        let (a, c) = (Pose2::new(0.0, 0.0, 0.0), Pose2::new(20.0, 0.5, -0.3));
        let b = Band {
            poses: vec![a, c],
            dts: vec![2.0],
        };
        let step = 0.05;
        let got = sample(&b, &[], Some(&field), &fp, Sampling::Path { step_m: step }).fixed;
        // Every sample the sampler takes (5 cm apart), each evaluated exactly; the walls' are
        // every other (10 cm: half a cell) and the last.
        let m = (a.pos().dist(c.pos()) / step).max(0.3 / TURN_STEP_RAD).ceil() as usize;
        let at = |i: usize| {
            let f = i as f64 / m as f64;
            let q = a.pos() + (c.pos() - a.pos()) * f;
            let pose = Pose2::new(q.x, q.y, a.theta + normalize_angle(c.theta - a.theta) * f);
            fp.field_clearance(pose, &field).0
        };
        let every = (0..=m).map(at).fold(f64::INFINITY, f64::min);
        let walls = (0..=m)
            .filter(|i| i % 2 == 0 || *i == m)
            .map(at)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(got, walls);
        assert!(every > 0.0 && every < 2.0, "{every}");
        // Sampling the walls half a cell apart loses at most what the outline can move in half
        // that: √2 per metre (bilinear) over 5 cm of the path and its turn at the far corner.
        let reach = fp.bounding_radius();
        let half = 0.05_f64.max(reach * 0.3 / m as f64);
        assert!(
            got >= every && got - every <= WALL_LIPSCHITZ * (half + reach * 0.3 / m as f64),
            "{got} {every}"
        );
    }

    /// Every sample of `b` the sampler takes over time, every obstacle at each, exactly.
    fn brute_force(b: &Band, obstacles: &[PredictedObstacle], fp: &Footprint) -> Clearance {
        let (mut fixed, mut all) = (f64::INFINITY, f64::INFINITY);
        let mut t0 = 0.0;
        for k in 0..b.dts.len() {
            let (a, c) = (b.poses[k], b.poses[k + 1]);
            let dth = normalize_angle(c.theta - a.theta);
            let len = a.pos().dist(c.pos());
            let m = (b.dts[k] / 0.05).max(len / TIME_STEP_M).max(dth.abs() / TURN_STEP_RAD);
            let m = (m.ceil() as usize).max(1);
            for i in 0..=m {
                let f = i as f64 / m as f64;
                let q = a.pos() + (c.pos() - a.pos()) * f;
                let pose = Pose2::new(q.x, q.y, a.theta + dth * f);
                let t = t0 + f * b.dts[k];
                for o in obstacles {
                    let d = fp.clearance(pose, &o.shape, o.at(t)).0;
                    all = all.min(d);
                    if !o.is_dynamic() {
                        fixed = fixed.min(d);
                    }
                }
            }
            t0 += b.dts[k];
        }
        Clearance { fixed, all }
    }

    #[test]
    fn the_obstacles_skipped_samples_could_not_have_lowered_the_clearance() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let car = Footprint::Polygon {
            vertices: vec![[-1.0, -0.8], [3.5, -0.8], [3.5, 0.8], [-1.0, 0.8]],
        };
        let robot = Footprint::Circular { radius: 0.3 };
        for case in 0..40 {
            // A band driving about 30 m with a few turns, among obstacles of every motion kind.
            let n = rng.random_range(3..8);
            let mut poses = vec![Pose2::new(0.0, 0.0, 0.0)];
            for _ in 0..n {
                let p = *poses.last().unwrap();
                let th = p.theta + rng.random_range(-0.4..0.4);
                let l = rng.random_range(0.5..8.0);
                poses.push(Pose2::new(p.x + l * th.cos(), p.y + l * th.sin(), th));
            }
            let dts: Vec<f64> = (0..n).map(|_| rng.random_range(0.1..1.5)).collect();
            let b = Band { poses, dts };
            let mut obstacles = Vec::new();
            for j in 0..12 {
                let p = Vec2::new(rng.random_range(-5.0..35.0), rng.random_range(-10.0..10.0));
                let v = Vec2::new(rng.random_range(-6.0..6.0), rng.random_range(-6.0..6.0));
                let shape = if j % 2 == 0 {
                    Shape::Circle { radius: 1.0 }
                } else {
                    Shape::Polygon {
                        vertices: vec![
                            Vec2::new(-2.0, -0.9),
                            Vec2::new(2.0, -0.9),
                            Vec2::new(2.0, 0.9),
                            Vec2::new(-2.0, 0.9),
                        ],
                    }
                };
                obstacles.push(match j % 4 {
                    0 => PredictedObstacle::fixed(shape, p),
                    1 => PredictedObstacle::moving(
                        shape,
                        ObstacleMotion::ConstantVelocity {
                            position: p,
                            velocity: v,
                        },
                    ),
                    2 => PredictedObstacle::moving(
                        shape,
                        ObstacleMotion::ConstantAcceleration {
                            position: p,
                            velocity: v,
                            acceleration: v * -0.4,
                        },
                    ),
                    _ => {
                        let samples = (0..80)
                            .map(|k| {
                                let t = 0.1 * k as f64;
                                (t, p + v * t + Vec2::new(0.0, (3.0 * t).sin()))
                            })
                            .collect();
                        PredictedObstacle::moving(shape, ObstacleMotion::Samples { samples })
                    }
                });
            }
            for fp in [&car, &robot] {
                let got = sample(&b, &obstacles, None, fp, Sampling::Time { dt_s: 0.05 });
                assert_eq!(got, brute_force(&b, &obstacles, fp), "case {case}");
            }
        }
    }
}
