//! The road as a map: the lanelet network's drivable area rasterised into a costmap (free inside
//! any lanelet, lethal outside and inside road-boundary obstacles), the lanes followed from
//! a position (centre lines along successor lanelets), and a lane route moved aside past the
//! static obstacles on it.

use super::{CrScenario, Lanelet, Role};
use crate::geom::{normalize_angle, Vec2};
use crate::map::{cost, Costmap, GridInfo};

/// Largest raster the road map takes (cells).
pub const MAX_ROAD_CELLS: usize = 20_000_000;

/// Why the road could not be rasterised.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RoadError {
    /// The window holds no lanelet.
    #[error("no lanelet within the planning window around ({x:.1}, {y:.1})")]
    NoRoad {
        /// Window centre x (m).
        x: f64,
        /// Window centre y (m).
        y: f64,
    },
    /// The raster would be too large.
    #[error("the road raster would have {cells} cells, more than {max} (raise the resolution)")]
    TooLarge {
        /// Cells it would have.
        cells: usize,
        /// The limit.
        max: usize,
    },
}

/// Fills the cells of `cm` whose centres lie inside `poly` with `value` (scanline, even-odd).
fn fill(cm: &mut Costmap, poly: &[Vec2], value: u8) {
    let info = cm.info;
    let res = info.resolution;
    let (ymin, ymax) = poly
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| (a.0.min(p.y), a.1.max(p.y)));
    let row = |y: f64| ((y - info.origin.y) / res - 0.5).clamp(0.0, info.height as f64 - 1.0);
    let (r0, r1) = (row(ymin).floor() as usize, row(ymax).ceil() as usize);
    let mut xs: Vec<f64> = Vec::new();
    for r in r0..=r1 {
        let y = info.origin.y + (r as f64 + 0.5) * res;
        xs.clear();
        let n = poly.len();
        for i in 0..n {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            if (a.y > y) != (b.y > y) {
                xs.push(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
            }
        }
        xs.sort_by(f64::total_cmp);
        for pair in xs.chunks_exact(2) {
            let c0 = ((pair[0] - info.origin.x) / res - 0.5).ceil().max(0.0) as usize;
            let c1 = ((pair[1] - info.origin.x) / res - 0.5).floor();
            if c1 < 0.0 {
                continue;
            }
            let c1 = (c1 as usize).min(info.width - 1);
            for c in c0..=c1 {
                cm.cost[r * info.width + c] = value;
            }
        }
    }
}

/// The road within `half_extent` (m) of `center` as a costmap of `resolution` (m): the lanelets
/// free, everything else lethal, road-boundary obstacles lethal.
pub fn road_costmap(sc: &CrScenario, center: Vec2, half_extent: f64, resolution: f64) -> Result<Costmap, RoadError> {
    let inside = |p: &Vec2| (p.x - center.x).abs() <= half_extent && (p.y - center.y).abs() <= half_extent;
    let pts = sc
        .lanelets
        .iter()
        .flat_map(|l| l.left.iter().chain(&l.right))
        .filter(|p| inside(p));
    let (lo, hi) = pts.fold(
        (
            Vec2::new(f64::INFINITY, f64::INFINITY),
            Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        ),
        |(lo, hi), p| {
            (
                Vec2::new(lo.x.min(p.x), lo.y.min(p.y)),
                Vec2::new(hi.x.max(p.x), hi.y.max(p.y)),
            )
        },
    );
    if !lo.x.is_finite() {
        return Err(RoadError::NoRoad {
            x: center.x,
            y: center.y,
        });
    }
    let margin = 2.0;
    let (w, h) = (
        ((hi.x - lo.x + 2.0 * margin) / resolution).ceil() as usize,
        ((hi.y - lo.y + 2.0 * margin) / resolution).ceil() as usize,
    );
    if w.saturating_mul(h) > MAX_ROAD_CELLS {
        return Err(RoadError::TooLarge {
            cells: w.saturating_mul(h),
            max: MAX_ROAD_CELLS,
        });
    }
    let info = GridInfo {
        width: w,
        height: h,
        resolution,
        origin: Vec2::new(lo.x - margin, lo.y - margin),
        origin_yaw: 0.0,
    };
    let mut cm = Costmap {
        cost: vec![cost::LETHAL; info.len()],
        info,
    };
    for l in &sc.lanelets {
        fill(&mut cm, &l.polygon(), cost::FREE);
    }
    for o in sc
        .obstacles
        .iter()
        .filter(|o| o.role == Role::Static && o.kind == "roadBoundary")
    {
        if let Some(s) = o.states.first() {
            fill(&mut cm, &o.shape.placed(s.position, s.orientation, 0.0), cost::LETHAL);
        }
    }
    Ok(cm)
}

/// Marks the outlines of the static obstacles of `sc` (road boundaries and parked vehicles
/// alike) lethal in `cm`.
pub fn block_static_obstacles(cm: &mut Costmap, sc: &CrScenario) {
    for o in sc.obstacles.iter().filter(|o| o.role == Role::Static) {
        if let Some(s) = o.states.first() {
            fill(cm, &o.shape.placed(s.position, s.orientation, 0.0), cost::LETHAL);
        }
    }
}

/// The centre line of a lanelet (m): the mean of its bounds, resampled to the longer one's count.
pub fn centre_line(l: &Lanelet) -> Vec<Vec2> {
    let n = l.left.len().max(l.right.len()).max(2);
    let at = |b: &[Vec2], f: f64| {
        let x = f * (b.len() - 1) as f64;
        let i = (x.floor() as usize).min(b.len() - 2);
        let t = x - i as f64;
        b[i] + (b[i + 1] - b[i]) * t
    };
    (0..n)
        .map(|k| {
            let f = k as f64 / (n - 1) as f64;
            (at(&l.left, f) + at(&l.right, f)) * 0.5
        })
        .collect()
}

/// The lanelet whose outline holds `p` and whose direction there is nearest `heading` (rad).
pub fn lanelet_at(sc: &CrScenario, p: Vec2, heading: f64) -> Option<&Lanelet> {
    sc.lanelets
        .iter()
        .filter(|l| {
            let poly = l.polygon();
            crate::geom::point_in_polygon(p, poly.len(), &|i| poly[i])
        })
        .min_by(|a, b| {
            let d = |l: &Lanelet| normalize_angle(direction_at(&centre_line(l), p) - heading).abs();
            d(a).total_cmp(&d(b))
        })
}

/// Direction (rad) of the polyline's segment nearest `p`.
pub fn direction_at(line: &[Vec2], p: Vec2) -> f64 {
    line.windows(2)
        .min_by(|a, b| {
            let d = |w: &[Vec2]| crate::obstacle::shape::segment(p, w[0], w[1]).0;
            d(a).total_cmp(&d(b))
        })
        .map_or(0.0, |w| (w[1] - w[0]).angle())
}

/// The lane ahead of `p` heading `heading` (rad) for `ahead` (m): from `p` along the lanelet
/// holding it, then each first successor; shorter where the lanes end. None off the lanes.
pub fn lane_ahead(sc: &CrScenario, p: Vec2, heading: f64, ahead: f64) -> Option<Vec<Vec2>> {
    let mut l = lanelet_at(sc, p, heading)?;
    let line = centre_line(l);
    let mut pts = vec![p];
    pts.extend(between(&line, project(&line, p), length(&line)).into_iter().skip(1));
    let mut seen = vec![l.id];
    while let Some(next) = l
        .successors
        .iter()
        .find_map(|id| sc.lanelet(*id).filter(|n| !seen.contains(&n.id)))
    {
        if length(&pts) >= ahead {
            break;
        }
        seen.push(next.id);
        pts.extend(centre_line(next).into_iter().skip(1));
        l = next;
    }
    let cut = between(&pts, 0.0, ahead.min(length(&pts)));
    (cut.len() >= 2).then_some(cut)
}

/// Cost of a lane change in the route search (m of driving it is worth).
const LANE_CHANGE_COST_M: f64 = 30.0;
/// Cost of driving along a lanelet past a static obstacle on it (m): a route takes it only when
/// there is no other way.
const BLOCKED_COST_M: f64 = 1e4;

fn length(line: &[Vec2]) -> f64 {
    line.windows(2).map(|w| w[0].dist(w[1])).sum()
}

/// Arc length (m) along `line` of the point nearest `p`.
fn project(line: &[Vec2], p: Vec2) -> f64 {
    let mut best = (f64::INFINITY, 0.0);
    let mut s = 0.0;
    for w in line.windows(2) {
        let (d, _) = crate::obstacle::shape::segment(p, w[0], w[1]);
        if d < best.0 {
            let ab = w[1] - w[0];
            let l2 = ab.dot(ab);
            let t = if l2 > 0.0 {
                ((p - w[0]).dot(ab) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            best = (d, s + t * l2.sqrt());
        }
        s += w[0].dist(w[1]);
    }
    best.1
}

/// The points of `line` from arc length `from` to `to` (m), ends interpolated.
fn between(line: &[Vec2], from: f64, to: f64) -> Vec<Vec2> {
    let at = |x: f64| {
        let mut s = 0.0;
        for w in line.windows(2) {
            let d = w[0].dist(w[1]);
            if s + d >= x && d > 0.0 {
                return w[0] + (w[1] - w[0]) * ((x - s) / d);
            }
            s += d;
        }
        line[line.len() - 1]
    };
    let mut out = vec![at(from)];
    let mut s = 0.0;
    for w in line.windows(2) {
        s += w[0].dist(w[1]);
        if s > from && s < to {
            out.push(w[1]);
        }
    }
    if to > from {
        out.push(at(to));
    }
    out
}

/// How the route enters a lanelet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Via {
    Start,
    Successor,
    LaneChange,
}

/// The route along the lanelet graph from `start` (heading `heading` (rad)) to `goal` (m): the
/// fewest metres of lane (a lane change counted as 30 m, driving on past one of the `blocks` —
/// static obstacles' positions (m) — as 10 km) along successors and same-direction neighbours, as
/// the centre lines (a lane change over `change_m` (m) of the lane it leaves); ending at the
/// goal's point on its lane. None when no lanelet holds the start or the goal, or none leads
/// there.
pub fn lane_route(
    sc: &CrScenario,
    start: Vec2,
    heading: f64,
    goal: Vec2,
    change_m: f64,
    blocks: &[Vec2],
) -> Option<(Vec<Vec2>, bool)> {
    let first = lanelet_at(sc, start, heading)?;
    let goal_ids: Vec<i64> = sc
        .lanelets
        .iter()
        .filter(|l| {
            let poly = l.polygon();
            crate::geom::point_in_polygon(goal, poly.len(), &|i| poly[i])
        })
        .map(|l| l.id)
        .collect();
    if goal_ids.is_empty() {
        return None;
    }
    // Dijkstra over lanelets; the lanelet count is small (tens), so a linear scan will do.
    let n = sc.lanelets.len();
    let index = |id: i64| sc.lanelets.iter().position(|l| l.id == id);
    let lens: Vec<f64> = sc.lanelets.iter().map(|l| length(&centre_line(l))).collect();
    // Whether driving on along lanelet i from where the route enters it (the start on the first,
    // else its beginning) passes a block.
    let blocked = |i: usize, from: f64| {
        let l = &sc.lanelets[i];
        let poly = l.polygon();
        let line = centre_line(l);
        blocks
            .iter()
            .any(|&b| crate::geom::point_in_polygon(b, poly.len(), &|k| poly[k]) && project(&line, b) > from)
    };
    let mut dist = vec![f64::INFINITY; n];
    let mut prev: Vec<Option<(usize, Via)>> = vec![None; n];
    let mut done = vec![false; n];
    let s0 = index(first.id)?;
    dist[s0] = 0.0;
    let target = loop {
        let u = (0..n)
            .filter(|&i| !done[i])
            .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))?;
        if !dist[u].is_finite() {
            return None;
        }
        if goal_ids.contains(&sc.lanelets[u].id) {
            break u;
        }
        done[u] = true;
        let l = &sc.lanelets[u];
        let from = if u == s0 { project(&centre_line(l), start) } else { 0.0 };
        let along = lens[u] + if blocked(u, from) { BLOCKED_COST_M } else { 0.0 };
        let mut edges: Vec<(i64, f64, Via)> = l.successors.iter().map(|&s| (s, along, Via::Successor)).collect();
        for (id, same) in [l.adjacent_left, l.adjacent_right].into_iter().flatten() {
            if same {
                edges.push((id, LANE_CHANGE_COST_M, Via::LaneChange));
            }
        }
        for (id, c, via) in edges {
            if let Some(v) = index(id) {
                if dist[u] + c < dist[v] {
                    dist[v] = dist[u] + c;
                    prev[v] = Some((u, via));
                }
            }
        }
    };
    let mut chain = vec![(target, Via::Start)];
    let mut at = target;
    while let Some((p, via)) = prev[at] {
        chain.last_mut()?.1 = via;
        chain.push((p, Via::Start));
        at = p;
    }
    chain.reverse();
    // Walk the chain: `s` is the arc length reached on the current lanelet's centre line.
    let mut path = vec![start];
    let mut line = centre_line(&sc.lanelets[chain[0].0]);
    let mut s = project(&line, start);
    for w in chain.windows(2) {
        let next = centre_line(&sc.lanelets[w[1].0]);
        match w[1].1 {
            Via::LaneChange => {
                let to = (s + change_m).min(length(&line));
                path.extend(between(&line, s, to).into_iter().skip(1));
                s = project(&next, *path.last()?);
            }
            _ => {
                path.extend(between(&line, s, length(&line)).into_iter().skip(1));
                s = 0.0;
            }
        }
        line = next;
    }
    let end = project(&line, goal);
    path.extend(between(&line, s, end.max(s)).into_iter().skip(1));
    path.dedup_by(|a, b| a.dist(*b) < 1e-6);
    // The last lanelet is driven only up to the goal: blocked when a block lies on that stretch.
    let poly = sc.lanelets[target].polygon();
    let last_blocked = blocks
        .iter()
        .any(|&b| crate::geom::point_in_polygon(b, poly.len(), &|k| poly[k]) && (s..=end).contains(&project(&line, b)));
    (path.len() >= 2).then_some((path, last_blocked || dist[target] >= BLOCKED_COST_M))
}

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

/// `line` resampled every `step` (m) of arc length or less, its ends kept.
fn resample(line: &[Vec2], step: f64) -> Vec<Vec2> {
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
    let pts = resample(route, 0.5);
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
    use crate::scenario::commonroad::{CrObstacle, CrShape, CrState};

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
