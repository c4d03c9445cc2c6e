//! Figures of a closed-loop run: the driven path with heading arrows, the obstacles' true paths
//! and safety circles, the selected band and its alternatives at chosen moments, the walls; the
//! x-y-t view; speed, turn rate, acceleration and clearance over time.

use super::svg::{bounds, heading, polyline, text, white_document};
use super::timeseries::{grid_svg, Series, TimePanel};
use crate::geom::{Pose2, Vec2};
use crate::map::Costmap;
use crate::obstacle::ObstacleMotion;
use crate::obstacle::PredictedObstacle;
use crate::sim::RunLog;
use crate::teb::Band;
use std::fmt::Write;
use svg::node::element::{Circle, Group, Line};

/// Lethal and unknown cells of `cm` (not the inflation around them) as rectangles
/// [x, y, width, height] (m): runs along each row, a run merged with the same run of the rows
/// below it, so a rack is one rectangle and the figures draw no seams between rows.
pub fn wall_rects(cm: &Costmap) -> Vec<[f64; 4]> {
    let i = &cm.info;
    let wall = |r: usize, c: usize| cm.cost[r * i.width + c] >= crate::map::cost::LETHAL;
    // Open rectangles keyed by their column span: (c0, c1) -> first row.
    let mut open: std::collections::BTreeMap<(usize, usize), usize> = std::collections::BTreeMap::new();
    let mut out = Vec::new();
    let close = |(c0, c1): (usize, usize), r0: usize, r1: usize, out: &mut Vec<[f64; 4]>| {
        out.push([
            i.origin.x + c0 as f64 * i.resolution,
            i.origin.y + r0 as f64 * i.resolution,
            (c1 - c0) as f64 * i.resolution,
            (r1 - r0) as f64 * i.resolution,
        ]);
    };
    for r in 0..=i.height {
        let mut runs = Vec::new();
        let mut c = 0;
        while r < i.height && c < i.width {
            if wall(r, c) {
                let c0 = c;
                while c < i.width && wall(r, c) {
                    c += 1;
                }
                runs.push((c0, c));
            } else {
                c += 1;
            }
        }
        let ended: Vec<(usize, usize)> = open.keys().filter(|k| !runs.contains(k)).copied().collect();
        for k in ended {
            let r0 = open.remove(&k).unwrap_or(r);
            close(k, r0, r, &mut out);
        }
        for k in runs {
            open.entry(k).or_insert(r);
        }
    }
    out.sort_by(|a, b| a[1].total_cmp(&b[1]).then(a[0].total_cmp(&b[0])));
    out
}

/// The driven trajectory as a band (one pose per `every` steps).
pub fn driven_band(log: &RunLog, every: usize) -> Band {
    let mut poses = Vec::new();
    let mut dts = Vec::new();
    let mut last_t = 0.0;
    for (k, r) in log.steps.iter().enumerate() {
        if k % every.max(1) == 0 || k + 1 == log.steps.len() {
            if !poses.is_empty() {
                dts.push((r.t - last_t).max(1e-6));
            }
            poses.push(r.state.pose);
            last_t = r.t;
        }
    }
    if poses.len() < 2 {
        poses.push(poses.last().copied().unwrap_or(Pose2::new(0.0, 0.0, 0.0)));
        dts.push(1e-6);
    }
    Band { poses, dts }
}

/// The true obstacles as sampled motions (for the x-y-t view).
pub fn true_obstacles(log: &RunLog) -> Vec<PredictedObstacle> {
    (0..log.shapes.len())
        .map(|j| {
            let samples: Vec<(f64, Vec2)> = log
                .steps
                .iter()
                .step_by(5)
                .filter(|r| r.present[j])
                .map(|r| (r.t, r.obstacles[j]))
                .collect();
            PredictedObstacle::moving(log.shapes[j].clone(), ObstacleMotion::Samples { samples })
        })
        .collect()
}

/// The bounds (m) of a run's figure: the driven path, the bands at `moments`, the goal, and the
/// obstacles where they come within 3 m + `safety` of those (one that walks away across the map
/// does not shrink the run to a corner).
fn view_bounds(log: &RunLog, moments: &[usize], safety: f64) -> (f64, f64, f64, f64) {
    let mut pts: Vec<Vec2> = log.steps.iter().map(|r| r.state.pose.pos()).collect();
    for &k in moments {
        if let Some(c) = log.cycles.get(k) {
            pts.extend(c.band.iter().map(|b| Vec2::new(b[0], b[1])));
        }
    }
    let goal = Vec2::new(log.limits.goal[0], log.limits.goal[1]);
    pts.push(goal);
    let (bx0, by0, bx1, by1) = bounds(pts.clone());
    let near = 3.0 + safety;
    pts.extend(
        log.steps
            .iter()
            .step_by(5)
            .flat_map(|r| r.present_obstacles())
            .filter(|o| o.x > bx0 - near && o.x < bx1 + near && o.y > by0 - near && o.y < by1 + near),
    );
    bounds(pts)
}

/// The map figure of a run; `moments` cycle indices at which the bands are drawn.
pub fn run_svg(log: &RunLog, walls: &[[f64; 4]], safety: f64, moments: &[usize]) -> String {
    let m = &log.metrics;
    let goal = Vec2::new(log.limits.goal[0], log.limits.goal[1]);
    let (x0, y0, x1, y1) = view_bounds(log, moments, safety);
    let pad = safety + 0.5;
    let (x0, y0, x1, y1) = (x0 - pad, y0 - pad, x1 + pad, y1 + pad);
    let sc = 900.0 / (x1 - x0).max(1e-6);
    let (w, h) = (900.0, (y1 - y0) * sc + 50.0);
    let tx = |x: f64| (x - x0) * sc;
    let ty = |y: f64| 50.0 + (y1 - y) * sc;
    let mut doc = white_document(w, h);
    let title = format!(
        "{}: {} — {} (path {:.2} m, min clearance {:.3} m)",
        m.scenario, m.outcome, m.reason, m.path_length_m, m.min_clearance_m
    );
    doc = heading(doc, &title, "black: driven (heading arrows) · blue: obstacles' paths, safety circles · red: band · grey: alternatives · green: start · ring: goal");
    let (grid, grid_labels) = metre_grid((x0, y0, x1, y1), (w, h), (&tx, &ty));
    doc = doc.add(grid);
    doc = doc.add(wall_group(walls, (x0, y0, x1, y1), sc, (&tx, &ty)));
    let poly = |p: &[Vec2], color: &str, width: f64, dash: &str| {
        polyline(p.iter().map(|q| (tx(q.x), ty(q.y))), color, width, dash)
    };
    for j in 0..log.shapes.len() {
        let p: Vec<Vec2> = log
            .steps
            .iter()
            .step_by(5)
            .filter(|r| r.present[j])
            .map(|r| r.obstacles[j])
            .collect();
        doc = doc.add(poly(&p, "#2b83ba", 1.5, "none"));
    }
    for &k in moments {
        let Some(c) = log.cycles.get(k) else { continue };
        for alt in &c.candidates {
            let p: Vec<Vec2> = alt.iter().map(|q| Vec2::new(q[0], q[1])).collect();
            doc = doc.add(poly(&p, "#8c8c8c", 1.1, "4 3"));
        }
        let p: Vec<Vec2> = c.band.iter().map(|q| Vec2::new(q[0], q[1])).collect();
        doc = doc.add(poly(&p, "#d7191c", 1.4, "none"));
        // The obstacles at that moment, with their safety circles.
        let step = log
            .steps
            .iter()
            .position(|r| r.t >= c.t)
            .unwrap_or(log.steps.len().saturating_sub(1));
        if let Some(r) = log.steps.get(step) {
            for o in r.present_obstacles() {
                doc = doc.add(
                    Circle::new()
                        .set("cx", tx(o.x))
                        .set("cy", ty(o.y))
                        .set("r", safety * sc)
                        .set("fill", "#2b83ba")
                        .set("fill-opacity", 0.1)
                        .set("stroke", "#2b83ba"),
                );
            }
            // Beside the path, on its left, on a white halo so that lines do not cross it.
            let th = r.state.pose.theta;
            let (lx, ly) = (
                tx(r.state.pose.x) - th.sin() * 16.0,
                ty(r.state.pose.y) - th.cos() * 16.0,
            );
            doc = doc.add(halo(text(lx - 16.0, ly + 4.0, 11.0, &format!("t = {:.1} s", c.t))));
        }
    }
    let driven: Vec<Vec2> = log.steps.iter().map(|r| r.state.pose.pos()).collect();
    doc = doc.add(poly(&driven, "#222", 1.6, "none"));
    doc = doc.add(markers(
        driven.first().copied(),
        goal,
        log.limits.xy_goal_tolerance * sc,
        (&tx, &ty),
    ));
    doc = doc.add(scale_bar(sc, h));
    doc = doc.add(grid_labels);
    for r in log.steps.iter().step_by(25) {
        doc = doc.add(heading_arrow(
            tx(r.state.pose.x),
            ty(r.state.pose.y),
            r.state.pose.theta,
        ));
    }
    doc.to_string()
}

/// Speed, turn rate, acceleration and ground-truth clearance over time.
pub fn run_timeseries_svg(log: &RunLog) -> String {
    let clearance: Vec<f64> = log.steps.iter().map(|r| r.clearance.min(5.0)).collect();
    let t: Vec<f64> = log.steps.iter().map(|r| r.t).collect();
    let v: Vec<f64> = log.steps.iter().map(|r| r.state.v).collect();
    let w: Vec<f64> = log.steps.iter().map(|r| r.state.omega).collect();
    let dt = if t.len() > 1 { t[1] - t[0] } else { 1.0 };
    let mut a = vec![0.0];
    a.extend(v.windows(2).map(|p| (p[1] - p[0]) / dt));
    let lim = log.limits;
    let panels = [
        TimePanel {
            limits: vec![
                ("max_vel_x".into(), lim.max_vel_x),
                ("-max_vel_x_backwards".into(), -lim.max_vel_x_backwards),
            ],
            title: "speed v [m/s]".into(),
            series: vec![Series {
                label: "v",
                color: "#d7191c",
                values: v,
                dots: false,
            }],
        },
        TimePanel {
            limits: vec![
                ("max_vel_theta".into(), lim.max_vel_theta),
                ("-max_vel_theta".into(), -lim.max_vel_theta),
            ],
            title: "turn rate ω [rad/s]".into(),
            series: vec![Series {
                label: "ω",
                color: "#2b83ba",
                values: w,
                dots: false,
            }],
        },
        TimePanel {
            limits: vec![
                ("acc_lim_x".into(), lim.acc_lim_x),
                ("-acc_lim_x".into(), -lim.acc_lim_x),
            ],
            title: "acceleration [m/s²]".into(),
            series: vec![Series {
                label: "a",
                color: "#1a9641",
                values: a,
                dots: false,
            }],
        },
        TimePanel {
            limits: vec![("min_obstacle_dist".into(), lim.min_obstacle_dist)],
            title: "ground-truth clearance [m]".into(),
            series: vec![Series {
                label: "clearance",
                color: "#444",
                values: clearance,
                dots: false,
            }],
        },
    ];
    grid_svg(&format!("{}: over time", log.metrics.scenario), &t, &panels, 2)
}

/// The walls inside the figure's bounds (m) as one grey path (one shape, so no seams where
/// rectangles meet).
fn wall_group(
    walls: &[[f64; 4]],
    (x0, y0, x1, y1): (f64, f64, f64, f64),
    sc: f64,
    (tx, ty): (&dyn Fn(f64) -> f64, &dyn Fn(f64) -> f64),
) -> Group {
    let mut d = String::new();
    for r in walls {
        if r[0] + r[2] < x0 || r[0] > x1 || r[1] + r[3] < y0 || r[1] > y1 {
            continue;
        }
        let _ = write!(
            d,
            "M{:.2} {:.2}h{:.2}v{:.2}h{:.2}z",
            tx(r[0]),
            ty(r[1] + r[3]),
            r[2] * sc,
            r[3] * sc,
            -r[2] * sc
        );
    }
    let mut g = Group::new();
    if !d.is_empty() {
        g = g.add(svg::node::element::Path::new().set("d", d).set("fill", "#555"));
    }
    g
}

/// The start (a green disc) and the goal (a ring of xy_goal_tolerance, `tol_px`), labelled.
fn markers(
    start: Option<Vec2>,
    goal: Vec2,
    tol_px: f64,
    (tx, ty): (&dyn Fn(f64) -> f64, &dyn Fn(f64) -> f64),
) -> Group {
    let mut g = Group::new();
    if let Some(s) = start {
        g = g
            .add(
                Circle::new()
                    .set("cx", tx(s.x))
                    .set("cy", ty(s.y))
                    .set("r", 5)
                    .set("fill", "#1a9641"),
            )
            .add(text(tx(s.x) - 14.0, ty(s.y) + 18.0, 11.0, "start"));
    }
    g.add(
        Circle::new()
            .set("cx", tx(goal.x))
            .set("cy", ty(goal.y))
            .set("r", tol_px.max(5.0))
            .set("fill", "none")
            .set("stroke", "#d7191c")
            .set("stroke-width", 2),
    )
    .add(text(
        tx(goal.x) - 12.0,
        ty(goal.y) + tol_px.max(5.0) + 13.0,
        11.0,
        "goal",
    ))
}

/// A scale bar of a round length (1, 2 or 5 × 10^k m, about 120 px) at the lower left of a
/// figure `h` px high drawn at `sc` px per metre.
pub(crate) fn scale_bar(sc: f64, h: f64) -> Group {
    let len_m = scale_length(120.0 / sc.max(1e-9));
    let (x, y) = (12.0, h - 10.0);
    let label = if len_m >= 1.0 {
        format!("{len_m:.0} m")
    } else {
        format!("{len_m} m")
    };
    Group::new()
        .add(
            Line::new()
                .set("x1", x)
                .set("x2", x + len_m * sc)
                .set("y1", y)
                .set("y2", y)
                .set("stroke", "#222")
                .set("stroke-width", 3),
        )
        .add(text(x + len_m * sc + 6.0, y + 4.0, 11.0, &label))
}

/// The longest round length (1, 2 or 5 × 10^k m) not above `max_m` (m).
fn scale_length(max_m: f64) -> f64 {
    if !(max_m.is_finite() && max_m > 0.0) {
        return 1.0;
    }
    let mag = 10f64.powf(max_m.log10().floor());
    [5.0, 2.0, 1.0]
        .iter()
        .map(|m| m * mag)
        .find(|&l| l <= max_m * (1.0 + 1e-9))
        .unwrap_or(mag)
}

/// A black arrow of 12 px from (cx, cy) px along heading `theta` (rad), with a filled head.
fn heading_arrow(cx: f64, cy: f64, theta: f64) -> svg::node::element::Path {
    let (c, s) = (theta.cos(), -theta.sin());
    let (ex, ey) = (cx + c * 12.0, cy + s * 12.0);
    // The head: 5 px back from the tip, 3 px either side.
    let (bx, by) = (ex - c * 5.0, ey - s * 5.0);
    let (nx, ny) = (-s * 3.0, c * 3.0);
    svg::node::element::Path::new()
        .set(
            "d",
            format!(
                "M{cx:.1} {cy:.1}L{bx:.1} {by:.1}M{ex:.1} {ey:.1}L{:.1} {:.1}L{:.1} {:.1}z",
                bx + nx,
                by + ny,
                bx - nx,
                by - ny
            ),
        )
        .set("stroke", "#222")
        .set("stroke-width", 1.6)
        .set("fill", "#222")
}

/// A faint metre grid over the figure's bounds (m) at a round step, and its labels along the
/// top and left edges of the `w` × `h` px figure (drawn last, over the walls).
pub(crate) fn metre_grid(
    (x0, y0, x1, y1): (f64, f64, f64, f64),
    (w, h): (f64, f64),
    (tx, ty): (&dyn Fn(f64) -> f64, &dyn Fn(f64) -> f64),
) -> (Group, Group) {
    let (xs, decimals) = super::timeseries::nice_ticks(x0, x1, 8);
    let step = if xs.len() > 1 { xs[1] - xs[0] } else { 1.0 };
    let mut ys = Vec::new();
    let mut y = (y0 / step).ceil() * step;
    while y <= y1 && ys.len() < 200 {
        ys.push(y);
        y += step;
    }
    let label = |v: f64| format!("{:.*}", decimals, if v.abs() < 1e-9 { 0.0 } else { v });
    let mut d = String::new();
    let mut g = Group::new();
    for &x in &xs {
        let _ = write!(d, "M{:.1} 50V{h:.1}", tx(x));
        g = g.add(halo(text(tx(x) + 2.0, 62.0, 10.0, &label(x)).set("fill", "#666")));
    }
    for &y in &ys {
        let _ = write!(d, "M0 {:.1}H{w:.1}", ty(y));
        g = g.add(halo(text(2.0, ty(y) - 2.0, 10.0, &label(y)).set("fill", "#666")));
    }
    g = g.add(halo(text(w - 46.0, 76.0, 10.0, "x, y [m]").set("fill", "#666")));
    let lines = Group::new().add(
        svg::node::element::Path::new()
            .set("d", d)
            .set("stroke", "#eee")
            .set("fill", "none"),
    );
    (lines, g)
}

/// A label on a white halo, readable over lines and walls.
pub(crate) fn halo(t: svg::node::element::Text) -> svg::node::element::Text {
    t.set("stroke", "white")
        .set("stroke-width", 3)
        .set("paint-order", "stroke")
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_scale_bar_is_the_longest_round_length_that_fits() {
        assert_eq!(super::scale_length(25.5), 20.0);
        assert_eq!(super::scale_length(120.0), 100.0);
        assert_eq!(super::scale_length(3.0), 2.0);
        assert_eq!(super::scale_length(0.6), 0.5);
        assert_eq!(super::scale_length(1.0), 1.0);
    }
}
