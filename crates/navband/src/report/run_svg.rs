//! Figures of a closed-loop run: the driven path with heading arrows, the obstacles' true paths
//! and safety circles, the selected band and its alternatives at chosen moments, the walls; the
//! x-y-t view; speed, turn rate, acceleration and clearance over time.

use super::svg::{bounds, polyline, text, white_document};
use super::timeseries::{grid_svg, Series, TimePanel};
use crate::geom::{Pose2, Vec2};
use crate::map::Costmap;
use crate::obstacle::ObstacleMotion;
use crate::obstacle::PredictedObstacle;
use crate::sim::RunLog;
use crate::teb::Band;
use svg::node::element::{Circle, Group, Line, Rectangle};

/// Lethal cells of `cm` merged into runs along each row: [x, y, width, height] (m).
pub fn wall_rects(cm: &Costmap) -> Vec<[f64; 4]> {
    let i = &cm.info;
    let mut out = Vec::new();
    for r in 0..i.height {
        let mut c = 0;
        while c < i.width {
            if cm.cost[r * i.width + c] >= 253 {
                let c0 = c;
                while c < i.width && cm.cost[r * i.width + c] >= 253 {
                    c += 1;
                }
                out.push([
                    i.origin.x + c0 as f64 * i.resolution,
                    i.origin.y + r as f64 * i.resolution,
                    (c - c0) as f64 * i.resolution,
                    i.resolution,
                ]);
            } else {
                c += 1;
            }
        }
    }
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

/// The map figure of a run; `moments` cycle indices at which the bands are drawn.
pub fn run_svg(log: &RunLog, walls: &[[f64; 4]], safety: f64, moments: &[usize]) -> String {
    let m = &log.metrics;
    let mut pts: Vec<Vec2> = log.steps.iter().map(|r| r.state.pose.pos()).collect();
    pts.extend(log.steps.iter().flat_map(|r| r.present_obstacles()));
    for &k in moments {
        if let Some(c) = log.cycles.get(k) {
            pts.extend(c.band.iter().map(|b| Vec2::new(b[0], b[1])));
        }
    }
    let goal = Vec2::new(log.limits.goal[0], log.limits.goal[1]);
    pts.push(goal);
    let (x0, y0, x1, y1) = bounds(pts);
    let pad = safety + 0.5;
    let (x0, y0, x1, y1) = (x0 - pad, y0 - pad, x1 + pad, y1 + pad);
    let sc = 900.0 / (x1 - x0).max(1e-6);
    let (w, h) = (900.0, (y1 - y0) * sc + 50.0);
    let tx = |x: f64| (x - x0) * sc;
    let ty = |y: f64| 50.0 + (y1 - y) * sc;
    let mut doc = white_document(w, h);
    doc = doc.add(
        text(
            8.0,
            20.0,
            15.0,
            &format!(
                "{}: {} — {} (path {:.2} m, min clearance {:.3} m)",
                m.scenario, m.outcome, m.reason, m.path_length_m, m.min_clearance_m
            ),
        )
        .set("font-weight", "bold"),
    );
    doc = doc.add(text(
        8.0,
        40.0,
        12.0,
        "black: driven (heading ticks) · blue: obstacles' paths, safety circles · red: band · grey: alternatives · green: start · ring: goal",
    ));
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
            doc = doc.add(text(
                tx(r.state.pose.x) + 4.0,
                ty(r.state.pose.y) - 6.0,
                11.0,
                &format!("t = {:.1} s", c.t),
            ));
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
    for r in log.steps.iter().step_by(25) {
        doc = doc.add(heading_tick(tx(r.state.pose.x), ty(r.state.pose.y), r.state.pose.theta));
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

/// The walls inside the figure's bounds (m) as grey rectangles.
fn wall_group(
    walls: &[[f64; 4]],
    (x0, y0, x1, y1): (f64, f64, f64, f64),
    sc: f64,
    (tx, ty): (&dyn Fn(f64) -> f64, &dyn Fn(f64) -> f64),
) -> Group {
    let mut g = Group::new();
    for r in walls {
        if r[0] + r[2] < x0 || r[0] > x1 || r[1] + r[3] < y0 || r[1] > y1 {
            continue;
        }
        g = g.add(
            Rectangle::new()
                .set("x", tx(r[0]))
                .set("y", ty(r[1] + r[3]))
                .set("width", r[2] * sc + 0.5)
                .set("height", r[3] * sc + 0.5)
                .set("fill", "#555"),
        );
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
fn scale_bar(sc: f64, h: f64) -> Group {
    let (ticks, _) = super::timeseries::nice_ticks(0.0, 120.0 / sc.max(1e-9), 1);
    let len_m = ticks.get(1).copied().unwrap_or(1.0);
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

/// A black tick of 12 px from (cx, cy) px along heading `theta` (rad).
fn heading_tick(cx: f64, cy: f64, theta: f64) -> Line {
    let (c, s) = (theta.cos(), -theta.sin());
    Line::new()
        .set("x1", cx)
        .set("y1", cy)
        .set("x2", cx + c * 12.0)
        .set("y2", cy + s * 12.0)
        .set("stroke", "#222")
        .set("stroke-width", 2.0)
}
