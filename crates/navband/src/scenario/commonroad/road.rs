//! The road as a map: the lanelet network's drivable area rasterised into a costmap (free inside
//! any lanelet, lethal outside and inside road-boundary obstacles), and the lanes followed from
//! a position (centre lines along successor lanelets).

use super::{CrScenario, Lanelet, Role};
use crate::geom::{normalize_angle, Vec2};
use crate::map::{cost, Costmap, GridInfo};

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
    #[error("the road raster would have {cells} cells, more than {max} (use coarser cells, or raise the limit with --limit road-cells=N)")]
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
    let max = crate::limits::Limit::RoadCells.get_usize();
    if w.saturating_mul(h) > max {
        return Err(RoadError::TooLarge {
            cells: w.saturating_mul(h),
            max,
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
pub(crate) fn project(line: &[Vec2], p: Vec2) -> f64 {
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
pub(crate) fn between(line: &[Vec2], from: f64, to: f64) -> Vec<Vec2> {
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
