//! Initial paths that go around obstacles instead of through them: a straight band through a
//! point obstacle is symmetric, its clearance gradient has no sideways component, and the
//! optimiser would leave the poses straddling the obstacle (teb_local_planner's failure on the
//! paper's static scenario). Each blocking obstacle gets a waypoint beside it, on the side the
//! line already passes, until the polyline is clear.

use super::terms::obstacle::clearance;
use crate::geom::Vec2;
use crate::obstacle::PredictedObstacle;

/// The largest shortfall of the polyline's clearance, sampled every 5 cm, below each obstacle's
/// `clears` (m), with the obstacle and segment.
fn worst(path: &[Vec2], obstacles: &[PredictedObstacle], radius: f64, clears: &[f64]) -> Option<(f64, usize, usize)> {
    let mut best: Option<(f64, usize, usize)> = None;
    // Per obstacle, the distance along the polyline (m) up to which it cannot change the answer:
    // its clearance is 1-Lipschitz in the point, and the point moves no farther than along the
    // polyline, so its shortfall stays at or below the worst so far (which only grows) while
    // the clearance taken less the way gone since (1% more for rounding) keeps it there.
    let mut until: Vec<f64> = vec![f64::NEG_INFINITY; obstacles.len()];
    let mut gone = 0.0;
    for s in 0..path.len() - 1 {
        let (a, b) = (path[s], path[s + 1]);
        let len = a.dist(b);
        let m = ((len / 0.05).ceil() as usize).max(1);
        for i in 0..=m {
            let f = i as f64 / m as f64;
            let q = a + (b - a) * f;
            let at = gone + len * f;
            for (j, o) in obstacles.iter().enumerate() {
                if at <= until[j] {
                    continue;
                }
                let short = clears[j] - clearance(&o.shape, o.position, q, radius).0;
                if best.is_none_or(|(bs, _, _)| short > bs) {
                    best = Some((short, j, s));
                }
                if let Some((bs, _, _)) = best {
                    // 1 nm less: shortfalls a few ulps apart are all taken.
                    until[j] = at + (bs - short - 1e-9) / 1.01;
                }
            }
        }
        gone += len;
    }
    best
}

/// A polyline from `start` to `goal` (m) keeping at least `clears[j]` (m) from obstacle j where
/// a few waypoints can achieve it (at most 8); the straight line when it is already clear. Each
/// waypoint stands 1.1 times the clearance (plus the obstacle's extent) from the obstacle: a
/// margin for the corner the optimiser rounds.
pub fn detour(start: Vec2, goal: Vec2, obstacles: &[PredictedObstacle], radius: f64, clears: &[f64]) -> Vec<Vec2> {
    let mut path = vec![start, goal];
    for _ in 0..8 {
        let Some((short, j, s)) = worst(&path, obstacles, radius, clears) else {
            break;
        };
        if short <= 0.0 {
            break;
        }
        let (a, b) = (path[s], path[s + 1]);
        let d = b - a;
        let len = d.norm();
        if len < 1e-9 {
            break;
        }
        let u = d * (1.0 / len);
        let nrm = Vec2::new(-u.y, u.x);
        let o = obstacles[j].position;
        let lateral = (o - a).dot(nrm);
        // Pass on the side the segment already is; exactly on the line, pass left.
        let side = if lateral > 1e-9 { -1.0 } else { 1.0 };
        let along = (o - a).dot(u).clamp(0.0, len);
        let offset = 1.1 * (clears[j] + radius + obstacles[j].shape.extent());
        // The point beside the obstacle, `offset` from it across the segment.
        let w = a + u * along + nrm * (lateral + side * offset);
        path.insert(s + 1, w);
    }
    path
}

/// Where each obstacle stands when a robot driving straight from `start` to `goal` at `speed`
/// (m/s) comes closest to it: moving obstacles are replaced by a static copy at that predicted
/// position (static ones are kept), so that a detour or keypoints can be placed around the
/// encounter rather than around where the obstacle starts.
pub fn encounters(start: Vec2, goal: Vec2, obstacles: &[PredictedObstacle], speed: f64) -> Vec<PredictedObstacle> {
    let len = start.dist(goal);
    let horizon = len / speed.max(1e-3) + 2.0;
    let steps = ((horizon / 0.1).ceil() as usize).max(1);
    obstacles
        .iter()
        .map(|o| {
            if !o.is_dynamic() {
                return o.clone();
            }
            let robot = |t: f64| {
                let s = (speed * t).min(len);
                if len > 1e-9 {
                    start + (goal - start) * (s / len)
                } else {
                    start
                }
            };
            let best = (0..=steps)
                .map(|i| i as f64 * horizon / steps as f64)
                .min_by(|&a, &b| robot(a).dist(o.at(a)).total_cmp(&robot(b).dist(o.at(b))))
                .unwrap_or(0.0);
            PredictedObstacle::fixed(o.shape.clone(), o.at(best))
        })
        .collect()
}

/// Moves the interior poses of `band` out along the wall field's gradient until each keeps
/// `clear` (m) (a few projection rounds), so that a cold band starts clear of the map's walls.
pub fn push_out(band: &mut super::Band, field: &crate::map::DistanceField, radius: f64, clear: f64) {
    let n = band.len();
    for _ in 0..5 {
        let mut moved = false;
        for q in band.poses.iter_mut().take(n - 1).skip(1) {
            let (d, g) = field.query(q.pos());
            let c = d - radius;
            if c < clear && g.norm() > 1e-9 {
                let step = g * ((clear - c) / g.norm().powi(2));
                q.x += step.x;
                q.y += step.y;
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obstacle::Shape;

    #[test]
    fn goes_around_an_obstacle_on_the_line() {
        let obs = [PredictedObstacle::fixed(Shape::Point, Vec2::new(-2.0, 0.0))];
        let p = detour(Vec2::new(-4.0, 0.0), Vec2::new(4.0, 0.0), &obs, 0.0, &[0.6]);
        assert!(p.len() >= 3);
        let (short, _, _) = worst(&p, &obs, 0.0, &[0.6]).unwrap();
        assert!(short <= 0.0, "{short}");
        // Already clear: unchanged.
        let q = detour(Vec2::new(-4.0, 2.0), Vec2::new(4.0, 2.0), &obs, 0.0, &[0.6]);
        assert_eq!(q.len(), 2);
    }

    #[test]
    fn the_worst_shortfall_is_that_of_every_sample_and_obstacle() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..50 {
            let path: Vec<Vec2> = (0..rng.random_range(2..6))
                .map(|_| Vec2::new(rng.random_range(-10.0..10.0), rng.random_range(-10.0..10.0)))
                .collect();
            let obs: Vec<PredictedObstacle> = (0..15)
                .map(|k| {
                    let at = Vec2::new(rng.random_range(-12.0..12.0), rng.random_range(-12.0..12.0));
                    let shape = if k % 2 == 0 {
                        Shape::Point
                    } else {
                        Shape::Circle { radius: 0.7 }
                    };
                    PredictedObstacle::fixed(shape, at)
                })
                .collect();
            let clears: Vec<f64> = (0..obs.len()).map(|_| rng.random_range(0.2..2.0)).collect();
            // Brute force: the first largest shortfall over segments, samples and obstacles.
            let mut want: Option<(f64, usize, usize)> = None;
            for s in 0..path.len() - 1 {
                let (a, b) = (path[s], path[s + 1]);
                let m = ((a.dist(b) / 0.05).ceil() as usize).max(1);
                for i in 0..=m {
                    let q = a + (b - a) * (i as f64 / m as f64);
                    for (j, o) in obs.iter().enumerate() {
                        let short = clears[j] - clearance(&o.shape, o.position, q, 0.3).0;
                        if want.is_none_or(|(w, _, _)| short > w) {
                            want = Some((short, j, s));
                        }
                    }
                }
            }
            assert_eq!(worst(&path, &obs, 0.3, &clears), want);
        }
    }
}
