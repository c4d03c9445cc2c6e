//! The convex hull of a point set (Andrew's monotone chain): costmap clusters become polygon
//! obstacles through it. Written here rather than taken from geo, whose one hull pulled 42
//! crates (and a second rand major) into every build for a function of thirty lines.

use super::Vec2;

/// z of (a − o) × (b − o): > 0 when o → a → b turns left.
fn cross(o: Vec2, a: Vec2, b: Vec2) -> f64 {
    (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
}

/// The convex hull of `points`, counter-clockwise from the lowest-x (then lowest-y) point,
/// without collinear points and without repeating the first; fewer than three distinct points
/// are returned as they are (sorted, deduplicated).
pub fn convex_hull(points: &[Vec2]) -> Vec<Vec2> {
    let mut p: Vec<Vec2> = points
        .iter()
        .copied()
        .filter(|q| q.x.is_finite() && q.y.is_finite())
        .collect();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let mut hull: Vec<Vec2> = Vec::with_capacity(2 * p.len());
    // Lower chain left to right, then upper chain right to left; the last point of each chain
    // starts the other.
    let chain = |hull: &mut Vec<Vec2>, q: Vec2, start: usize| {
        while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0 {
            hull.pop();
        }
        hull.push(q);
    };
    for &q in &p {
        chain(&mut hull, q, 0);
    }
    hull.pop();
    let start = hull.len();
    for &q in p.iter().rev() {
        chain(&mut hull, q, start);
    }
    hull.pop();
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hull_of_a_square_with_inner_and_edge_points_is_its_corners_counter_clockwise() {
        let mut pts = vec![
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 2.0),
            Vec2::new(0.0, 2.0),
            Vec2::new(1.0, 0.0), // on an edge
            Vec2::new(0.5, 1.5),
        ];
        pts.push(Vec2::new(0.0, 0.0)); // duplicate
        let h = convex_hull(&pts);
        assert_eq!(
            h,
            vec![
                Vec2::new(0.0, 0.0),
                Vec2::new(2.0, 0.0),
                Vec2::new(2.0, 2.0),
                Vec2::new(0.0, 2.0)
            ]
        );
        // Counter-clockwise: positive area.
        let area: f64 = (0..h.len())
            .map(|i| cross(Vec2::default(), h[i], h[(i + 1) % h.len()]))
            .sum();
        assert!((area / 2.0 - 4.0).abs() < 1e-12);
        assert_eq!(convex_hull(&[Vec2::new(1.0, 1.0)]).len(), 1);
        let line = convex_hull(&[Vec2::new(0.0, 0.0), Vec2::new(1.0, 1.0), Vec2::new(2.0, 2.0)]);
        assert_eq!(line.len(), 2, "{line:?}");
    }
}
