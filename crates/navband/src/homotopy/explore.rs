//! Candidate paths in distinct homotopy classes: keypoints left and right of each obstacle (at the
//! position where the vehicle would meet it) and a seeded sampled roadmap in a rectangle along the
//! start-goal line (teb's roadmap_graph_no_samples, roadmap_graph_area_width,
//! roadmap_graph_area_length_scale); edges lead goal-ward and keep clear of obstacles and walls;
//! a depth-first enumeration yields paths, and a path is kept when its signature is new.

use super::signature::Signature;
use crate::geom::Vec2;
use crate::map::DistanceField;
use crate::obstacle::PredictedObstacle;
use crate::obstacle::Shape;
use crate::teb::TebParams;
use rand::{Rng, SeedableRng};

/// What an exploration needs.
#[derive(Debug, Clone, Copy)]
pub struct Exploration<'a> {
    /// Start (m).
    pub start: Vec2,
    /// Goal of the exploration (m): the final goal, or a point along the route.
    pub goal: Vec2,
    /// The rest of the route beyond `goal` (m; empty when `goal` is the final goal): every path
    /// found goes on along it, and its signature is the whole path's.
    pub tail: &'a [Vec2],
    /// Obstacles with their predicted motion.
    pub obstacles: &'a [PredictedObstacle],
    /// Walls, if any.
    pub field: Option<&'a DistanceField>,
    /// Bounding radius of the footprint (m).
    pub radius: f64,
    /// Nominal speed along a candidate, for the signature and the encounters (m/s).
    pub speed: f64,
    /// Seed of this exploration's roadmap samples.
    pub seed: u64,
    /// Wall-clock time at which the exploration stops with the paths found so far (None: none).
    pub deadline: Option<std::time::Instant>,
}

/// Most depth-first expansions per exploration.
const MAX_EXPANSIONS: usize = 3_000;
/// Most complete paths whose signature is computed per exploration.
const MAX_PATHS: usize = 32;

/// Distance (m) from the shape at `at` to the segment a-b: exact for points and circles,
/// 5 cm samples otherwise.
fn segment_distance(shape: &Shape, at: Vec2, a: Vec2, b: Vec2) -> f64 {
    match shape {
        Shape::Point | Shape::Circle { .. } => {
            let d = b - a;
            let l2 = d.dot(d);
            let f = if l2 > 0.0 {
                ((at - a).dot(d) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let r = if let Shape::Circle { radius } = shape {
                *radius
            } else {
                0.0
            };
            (a + d * f).dist(at) - r
        }
        other => {
            let m = ((a.dist(b) / 0.05).ceil() as usize).max(1);
            (0..=m)
                .map(|i| other.distance(at, a + (b - a) * (i as f64 / m as f64)).0)
                .fold(f64::INFINITY, f64::min)
        }
    }
}

/// `n` samples in the area `lo..hi` along by `±half_w` across (m), or none when a start or goal
/// so far off makes the bounds overflow (an empty range cannot be sampled).
fn sample_count(lo: f64, hi: f64, half_w: f64, n: usize) -> usize {
    if lo.is_finite() && hi.is_finite() && lo < hi && half_w.is_finite() {
        n
    } else {
        0
    }
}

/// Up to `want` paths from start to goal whose signatures differ from each other and from
/// `known`; each path is a polyline (m) with its signature.
pub fn explore(e: &Exploration, p: &TebParams, known: &[Signature], want: usize) -> Vec<(Vec<Vec2>, Signature)> {
    if want == 0 {
        return Vec::new();
    }
    let len = e.start.dist(e.goal);
    if len < 1e-6 {
        return Vec::new();
    }
    let u = (e.goal - e.start) * (1.0 / len);
    let nrm = Vec2::new(-u.y, u.x);
    let along = |q: Vec2| (q - e.start).dot(u);
    let across = |q: Vec2| (q - e.start).dot(nrm);
    let met = crate::teb::init::encounters(e.start, e.goal, e.obstacles, e.speed);
    let clear = p.obstacles.min_obstacle_dist + e.radius;
    let lo = -0.5 * (p.homotopy.roadmap_graph_area_length_scale - 1.0) * len;
    let hi = len - lo;
    let half_w = 0.5 * p.homotopy.roadmap_graph_area_width;
    let in_area = |q: Vec2| {
        let (a, c) = (along(q), across(q));
        a > lo && a < hi && c.abs() <= half_w
    };
    let clear_at = |q: Vec2| {
        met.iter().all(|o| o.shape.distance(o.position, q).0 >= clear)
            && e.field
                .is_none_or(|f| f.query(q).0 - e.radius >= p.obstacles.min_obstacle_dist)
    };
    let mut nodes = vec![e.start];
    for o in &met {
        if !in_area(o.position) {
            continue;
        }
        let off = clear + o.shape.extent() + p.optim.penalty_epsilon + p.homotopy.obstacle_keypoint_offset;
        for side in [1.0, -1.0] {
            let k = o.position + nrm * (side * off);
            if in_area(k) && clear_at(k) {
                nodes.push(k);
            }
        }
    }
    let keypoints = nodes.len();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(e.seed);
    for _ in 0..sample_count(lo, hi, half_w, p.homotopy.roadmap_graph_no_samples) {
        let a = rng.random_range(lo..hi);
        let c = rng.random_range(-half_w..=half_w);
        let q = e.start + u * a + nrm * c;
        if clear_at(q) {
            nodes.push(q);
        }
    }
    nodes.push(e.goal);
    let goal = nodes.len() - 1;
    // Goal-ward edges that keep clear along the segment (5 cm samples).
    let seg_clear = |a: Vec2, b: Vec2| {
        met.iter()
            .all(|o| segment_distance(&o.shape, o.position, a, b) >= 0.9 * clear)
            && e.field.is_none_or(|f| {
                let m = ((a.dist(b) / 0.05).ceil() as usize).max(1);
                (0..=m).all(|i| {
                    f.query(a + (b - a) * (i as f64 / m as f64)).0 - e.radius >= 0.9 * p.obstacles.min_obstacle_dist
                })
            })
    };
    // Two passes: the keypoints alone first (a small graph enumerated whole: the classes of
    // passing each obstacle left or right), then the roadmap samples too.
    let n_key = keypoints;
    let mut found: Vec<(Vec<Vec2>, Signature)> = Vec::new();
    for with_samples in [false, true] {
        let usable = |i: usize| i == 0 || i == goal || i < n_key || with_samples;
        let mut adj: Vec<Vec<usize>> = vec![Vec::new(); nodes.len()];
        for i in (0..nodes.len()).filter(|&i| usable(i) && i != goal) {
            for j in (1..nodes.len()).filter(|&j| usable(j)) {
                if i != j && along(nodes[j]) > along(nodes[i]) && seg_clear(nodes[i], nodes[j]) {
                    adj[i].push(j);
                }
            }
            // Shortest way on to the goal first, so that the first paths found have few, long
            // legs (smooth initial bands) rather than zigzags through the samples.
            let via = |j: usize| nodes[i].dist(nodes[j]) + nodes[j].dist(nodes[goal]);
            adj[i].sort_by(|&a, &b| via(a).total_cmp(&via(b)));
        }
        let mut stack = vec![0usize];
        let mut expansions = 0;
        let mut complete = 0;
        let late = || e.deadline.is_some_and(|d| std::time::Instant::now() >= d);
        if late() {
            break;
        }
        dfs(&adj, goal, &mut stack, &mut expansions, &mut |path| {
            complete += 1;
            let poly: Vec<Vec2> = path.iter().map(|&i| nodes[i]).chain(e.tail.iter().copied()).collect();
            let sig = Signature::of_path(&poly, e.speed, e.obstacles);
            if !known
                .iter()
                .chain(found.iter().map(|f| &f.1))
                .any(|k| k.same_class(&sig))
            {
                found.push((poly, sig));
            }
            found.len() < want && complete < MAX_PATHS && !late()
        });
        if found.len() >= want {
            break;
        }
    }
    found
}

/// Depth-first enumeration of the paths from the top of `stack` to `goal`; `visit` returns
/// false to stop.
fn dfs(
    adj: &[Vec<usize>],
    goal: usize,
    stack: &mut Vec<usize>,
    expansions: &mut usize,
    visit: &mut dyn FnMut(&[usize]) -> bool,
) -> bool {
    let last = stack[stack.len() - 1];
    for &next in &adj[last] {
        *expansions += 1;
        if *expansions > MAX_EXPANSIONS {
            return false;
        }
        stack.push(next);
        let go_on = if next == goal {
            visit(stack)
        } else {
            dfs(adj, goal, stack, expansions, visit)
        };
        stack.pop();
        if !go_on {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_classes_around_one_obstacle_and_four_around_two() {
        let p = TebParams::default();
        let one = [PredictedObstacle::fixed(Shape::Point, Vec2::new(0.0, 0.0))];
        let e = Exploration {
            start: Vec2::new(-4.0, 0.0),
            goal: Vec2::new(4.0, 0.0),
            tail: &[],
            obstacles: &one,
            field: None,
            radius: 0.0,
            speed: 0.36,
            seed: 1,
            deadline: None,
        };
        assert_eq!(explore(&e, &p, &[], 5).len(), 2);
        // A deadline already passed: nothing explored.
        let past = Some(std::time::Instant::now());
        assert!(explore(&Exploration { deadline: past, ..e }, &p, &[], 5).is_empty());
        let two = [
            PredictedObstacle::fixed(Shape::Point, Vec2::new(-1.5, 0.0)),
            PredictedObstacle::fixed(Shape::Point, Vec2::new(1.5, 0.0)),
        ];
        let found = explore(&Exploration { obstacles: &two, ..e }, &p, &[], 5);
        assert_eq!(found.len(), 4, "left/right of each: 4 classes");
        // Every found path is clear of both obstacles.
        for (path, _) in &found {
            for w in path.windows(2) {
                for o in &two {
                    assert!(Shape::Point.distance(o.position, (w[0] + w[1]) * 0.5).0 > 0.4);
                }
            }
        }
    }
}
