//! Passing a blocked lane: the lane route moved aside onto the neighbouring lane (either
//! driving direction, as an overtaking car uses the oncoming lane) past the static obstacles on
//! it, along half cosines.

use crate::geom::Vec2;
use crate::scenario::commonroad::road::{between, centre_line, lanelet_at, project};
use crate::scenario::commonroad::{CrScenario, Role};

/// How the car passes the static obstacles on its lane ([`pass_static_obstacles`]), in metres
/// along the route of its rear axle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Passing {
    /// Half the car's width plus the clearance it keeps (m): an obstacle nearer the route blocks it.
    pub half_width: f64,
    /// From the rear axle to the car's front (m): the move aside is done this far before a block.
    pub front_m: f64,
    /// From the rear axle to the car's back (m): the way back begins this far after a block.
    pub back_m: f64,
    /// Length of the move aside and of the way back (m); shorter where the start is nearer.
    pub ramp_m: f64,
    /// The shortest move aside the car can steer (m): a block nearer the start is not passed.
    pub min_ramp_m: f64,
}

/// The distance (m) from `p` to the polygon `poly`: 0 inside it.
fn polygon_distance(p: Vec2, poly: &[Vec2]) -> f64 {
    crate::obstacle::shape::polygon_distance(p, poly.len(), |i| poly[i]).0
}

/// `line` with points added so that none is more than `step` (m) from the next, every point of
/// `line` kept (unlike `global::path::resample`, which keeps only the ends: the lane route's
/// corners stay where the lanes put them).
fn densify(line: &[Vec2], step: f64) -> Vec<Vec2> {
    let mut out = line.first().copied().into_iter().collect::<Vec<_>>();
    for w in line.windows(2) {
        let k = ((w[0].dist(w[1]) / step).ceil() as usize).max(1);
        out.extend((1..=k).map(|j| w[0] + (w[1] - w[0]) * (j as f64 / k as f64)));
    }
    out.dedup_by(|a, b| a.dist(*b) < 1e-9);
    out
}

/// The lane route `route` (m, rear axle) moved sideways onto a neighbouring lane — either
/// driving direction, the way an overtaking car uses the oncoming lane — past each static
/// obstacle that lies within `pass.half_width` of it: the offset to the neighbour's centre
/// line rises along a half cosine over `pass.ramp_m` before the obstacle and falls the same
/// way after it. Returns the moved route and the shortest move aside (m). None when a block is
/// too near the start to move aside (`pass.min_ramp_m`), no neighbouring lane is clear of it,
/// or the moved route still passes a static obstacle.
pub fn pass_static_obstacles(sc: &CrScenario, route: &[Vec2], pass: &Passing) -> Option<(Vec<Vec2>, f64)> {
    let statics: Vec<Vec<Vec2>> = sc
        .obstacles
        .iter()
        .filter(|o| o.role == Role::Static && o.kind != "roadBoundary")
        .filter_map(|o| o.states.first().map(|s| o.shape.placed(s.position, s.orientation, 0.0)))
        .collect();
    let pts = densify(route, 0.5);
    if pts.len() < 2 {
        return None;
    }
    let arc: Vec<f64> = std::iter::once(0.0)
        .chain(pts.windows(2).scan(0.0, |s, w| {
            *s += w[0].dist(w[1]);
            Some(*s)
        }))
        .collect();
    // The route's left normal at each point.
    let normal = |i: usize| {
        let (a, b) = (pts[i.saturating_sub(1)], pts[(i + 1).min(pts.len() - 1)]);
        let d = b - a;
        let n = d.norm().max(1e-12);
        Vec2::new(-d.y / n, d.x / n)
    };
    let clear = |p: Vec2| {
        statics
            .iter()
            .map(|poly| polygon_distance(p, poly))
            .fold(f64::INFINITY, f64::min)
    };
    let mut offset = vec![0.0f64; pts.len()];
    let mut shortest = f64::INFINITY;
    for poly in &statics {
        let hit: Vec<usize> = (0..pts.len())
            .filter(|&i| polygon_distance(pts[i], poly) < pass.half_width)
            .collect();
        let (Some(&first), Some(&last)) = (hit.first(), hit.last()) else {
            continue;
        };
        let (s0, s1) = (arc[first], arc[last]);
        let mid = hit[hit.len() / 2];
        let heading = normal(mid).angle() - std::f64::consts::FRAC_PI_2;
        let lane = lanelet_at(sc, pts[mid], heading)?;
        // The neighbours' signed lateral offsets (m, + to the left) that clear the block.
        let best = [lane.adjacent_left, lane.adjacent_right]
            .into_iter()
            .flatten()
            .filter_map(|(id, _)| sc.lanelet(id))
            .filter_map(|nb| {
                let line = centre_line(nb);
                let q = between(&line, project(&line, pts[mid]), project(&line, pts[mid])).pop()?;
                let d = (q - pts[mid]).dot(normal(mid));
                let poly_nb = nb.polygon();
                let ok = hit.iter().all(|&i| {
                    let p = pts[i] + normal(i) * d;
                    clear(p) >= pass.half_width && crate::geom::point_in_polygon(p, poly_nb.len(), &|k| poly_nb[k])
                });
                ok.then_some(d)
            })
            .min_by(|a, b| a.abs().total_cmp(&b.abs()))?;
        let ramp_in = pass.ramp_m.min(s0 - pass.front_m);
        if ramp_in < pass.min_ramp_m {
            return None;
        }
        shortest = shortest.min(ramp_in);
        let (a0, a1) = (s0 - pass.front_m - ramp_in, s0 - pass.front_m);
        let (b0, b1) = (s1 + pass.back_m, s1 + pass.back_m + pass.ramp_m);
        for (i, &s) in arc.iter().enumerate() {
            let w = if s <= a0 || s >= b1 {
                0.0
            } else if s < a1 {
                0.5 * (1.0 - (std::f64::consts::PI * (s - a0) / ramp_in).cos())
            } else if s <= b0 {
                1.0
            } else {
                0.5 * (1.0 + (std::f64::consts::PI * (s - b0) / pass.ramp_m).cos())
            };
            if (w * best).abs() > offset[i].abs() {
                offset[i] = w * best;
            }
        }
    }
    let moved: Vec<Vec2> = (0..pts.len()).map(|i| pts[i] + normal(i) * offset[i]).collect();
    (shortest.is_finite() && moved.iter().all(|&p| clear(p) >= pass.half_width)).then_some((moved, shortest))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::commonroad::{CrObstacle, CrShape, CrState, Lanelet};

    /// A straight two-lane road along x (0-100 m): lanelet 1 driven +x below y = 0, lanelet 2 the
    /// oncoming one above it; a 6 x 3 m block on lanelet 1 at x = `block_x`.
    fn road(block_x: f64, neighbour: bool) -> CrScenario {
        let line = |y: f64, rev: bool| {
            let mut v: Vec<Vec2> = (0..=20).map(|i| Vec2::new(5.0 * i as f64, y)).collect();
            if rev {
                v.reverse();
            }
            v
        };
        let lane = |id, left, right, adjacent| Lanelet {
            id,
            left,
            right,
            successors: vec![],
            predecessors: vec![],
            adjacent_left: adjacent,
            adjacent_right: None,
        };
        let mut lanelets = vec![lane(
            1,
            line(0.0, false),
            line(-3.5, false),
            neighbour.then_some((2, false)),
        )];
        if neighbour {
            lanelets.push(lane(2, line(0.0, true), line(3.5, true), Some((1, false))));
        }
        let block = CrObstacle {
            id: 7,
            kind: "parkedVehicle".into(),
            role: Role::Static,
            shape: CrShape::Rectangle {
                length: 6.0,
                width: 3.0,
                center: Vec2::default(),
                orientation: 0.0,
            },
            states: vec![CrState {
                time_step: 0,
                position: Vec2::new(block_x, -1.75),
                position_spread: 0.0,
                position_extent: [0.0, 0.0],
                orientation: 0.0,
                orientation_spread: 0.0,
                velocity: 0.0,
            }],
        };
        CrScenario {
            benchmark_id: "test".into(),
            version: "2020a".into(),
            dt: 0.1,
            lanelets,
            obstacles: vec![block],
            problems: vec![],
            ignored: vec![],
        }
    }

    #[test]
    fn a_blocked_lane_is_passed_on_the_oncoming_lane_and_rejoined() {
        let pass = Passing {
            half_width: 1.3,
            front_m: 4.6,
            back_m: 1.9,
            ramp_m: 30.0,
            min_ramp_m: 10.0,
        };
        let route = [Vec2::new(10.0, -1.75), Vec2::new(95.0, -1.75)];
        let sc = road(50.0, true);
        let (moved, ramp) = pass_static_obstacles(&sc, &route, &pass).expect("passed");
        let block = sc.obstacles[0].occupancy(&sc.obstacles[0].states[0]);
        // Clear of the block all along, on the oncoming lane's centre beside it, on its own
        // lane's centre before the move aside and after the way back.
        assert!(moved.iter().all(|&p| polygon_distance(p, &block) >= 1.3));
        let y_at = |x: f64| {
            moved
                .iter()
                .min_by(|a, b| (a.x - x).abs().total_cmp(&(b.x - x).abs()))
                .unwrap()
                .y
        };
        assert!((y_at(50.0) - 1.75).abs() < 1e-9);
        for x in [10.0, 11.0, 88.0, 95.0] {
            assert!((y_at(x) + 1.75).abs() < 1e-9, "{x}: {}", y_at(x));
        }
        // The move aside is as long as the room before the block allows (30 m wanted).
        assert!((ramp - 30.0).abs() < 0.5, "{ramp}");
        // Smooth: no kink sharper than the half cosine's steepest slope.
        for w in moved.windows(3) {
            assert!(((w[2] - w[1]).angle() - (w[1] - w[0]).angle()).abs() < 0.05);
        }
        // Too near the start to move aside, or no lane beside it: not passed.
        let near = [Vec2::new(40.0, -1.75), Vec2::new(95.0, -1.75)];
        assert!(pass_static_obstacles(&sc, &near, &pass).is_none());
        assert!(pass_static_obstacles(&road(50.0, false), &route, &pass).is_none());
    }
}
