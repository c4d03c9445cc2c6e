//! The figure of a CommonRoad drive: the road (lanelets), the goal regions, the other road users'
//! swept paths (their centre lines, and their outlines once a second coloured by time), and each
//! planning problem's driven trajectory (the vehicle's rectangle once a second, its centre line
//! coloured by time), with a metre grid, a scale bar, a time colour bar and the outcome in the
//! title. The view frames the drives and their goals; what lies beyond is clipped.

use super::run_svg::{halo, metre_grid, scale_bar};
use super::svg::{bounds, heading, text, white_document};
use crate::geom::Vec2;
use crate::scenario::commonroad::vehicle::CrVehicle;
use crate::scenario::commonroad::{CrScenario, CrShape, CrState, GoalPosition, Role};
use crate::sim::commonroad::{CrPrediction, CrSummary};
use std::fmt::Write as _;
use svg::node::element::{ClipPath, Definitions, Group, Line, Path, Rectangle};

/// Margin around the drives and goals (m).
const PAD_M: f64 = 15.0;

/// `t` in [0, 1] on the viridis colour map (five stops, linearly between them).
fn viridis(t: f64) -> String {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let x = t.clamp(0.0, 1.0) * 4.0;
    let i = (x.floor() as usize).min(3);
    let f = x - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let c = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    format!("#{:02x}{:02x}{:02x}", c(a.0, b.0), c(a.1, b.1), c(a.2, b.2))
}

/// An SVG path through `pts` (px), closed when `close`.
fn path_d(pts: impl IntoIterator<Item = (f64, f64)>, close: bool) -> String {
    let mut d = String::new();
    for (k, (x, y)) in pts.into_iter().enumerate() {
        let _ = write!(d, "{}{x:.1} {y:.1}", if k == 0 { "M" } else { "L" });
    }
    if close && !d.is_empty() {
        d.push('Z');
    }
    d
}

/// The frame of the figure: metres to pixels, and the time colouring.
struct View {
    /// Left and top edges (m).
    x0: f64,
    y1: f64,
    /// Scale (px/m).
    s: f64,
    /// The first time step, its duration (s) and the span coloured (s).
    first_step: i64,
    dt: f64,
    span: f64,
}

impl View {
    fn x(&self, x: f64) -> f64 {
        (x - self.x0) * self.s
    }
    fn y(&self, y: f64) -> f64 {
        50.0 + (self.y1 - y) * self.s
    }
    fn px(&self, p: Vec2) -> (f64, f64) {
        (self.x(p.x), self.y(p.y))
    }
    fn color_at(&self, step: i64) -> String {
        viridis((step - self.first_step) as f64 * self.dt / self.span)
    }
    /// Whether `step` is a whole second after the first.
    fn on_second(&self, step: i64) -> bool {
        (step - self.first_step) % ((1.0 / self.dt).round() as i64).max(1) == 0
    }
    /// A closed outline (m) as a path.
    fn outline(&self, pts: impl IntoIterator<Item = Vec2>) -> Path {
        Path::new().set("d", path_d(pts.into_iter().map(|p| self.px(p)), true))
    }
}

/// The goal regions of `sc`: shapes, and lanelet ids.
fn goals(sc: &CrScenario) -> (Vec<&CrShape>, Vec<i64>) {
    let mut shapes = Vec::new();
    let mut lanes = Vec::new();
    for g in sc.problems.iter().flat_map(|p| &p.goals) {
        match &g.position {
            Some(GoalPosition::Shapes(s)) => shapes.extend(s.iter()),
            Some(GoalPosition::Lanelets(ids)) => lanes.extend(ids.iter().copied()),
            None => {}
        }
    }
    (shapes, lanes)
}

/// The road and the goal regions.
fn road_and_goals(sc: &CrScenario, view: &View, shapes: &[&CrShape], lanes: &[i64]) -> Group {
    let d: String = sc
        .lanelets
        .iter()
        .map(|l| path_d(l.polygon().into_iter().map(|p| view.px(p)), true))
        .collect();
    let mut g = Group::new().add(
        Path::new()
            .set("d", d)
            .set("fill", "#ececec")
            .set("stroke", "#c4c4c4")
            .set("stroke-width", 0.6),
    );
    for l in lanes.iter().filter_map(|&id| sc.lanelet(id)) {
        g = g.add(
            view.outline(l.polygon())
                .set("fill", "#1a9641")
                .set("fill-opacity", 0.15),
        );
    }
    for shape in shapes {
        g = g.add(
            view.outline(shape.outline())
                .set("fill", "#1a9641")
                .set("fill-opacity", 0.1)
                .set("stroke", "#1a9641")
                .set("stroke-width", 1.5)
                .set("stroke-dasharray", "5 3"),
        );
    }
    g
}

/// The other road users up to `last_step`: static ones filled, moving ones as their centre line
/// and their outline once a second coloured by time, labelled with their id.
fn others(sc: &CrScenario, view: &View, last_step: i64) -> Group {
    let mut g = Group::new();
    for o in sc.obstacles.iter().filter(|o| o.kind != "roadBoundary") {
        if o.role == Role::Static {
            if let Some(st) = o.states.first() {
                g = g.add(
                    view.outline(o.shape.placed(st.position, st.orientation, 0.0))
                        .set("fill", "#555"),
                );
            }
            continue;
        }
        let within: Vec<&CrState> = o
            .states
            .iter()
            .filter(|st| st.time_step >= view.first_step && st.time_step <= last_step)
            .collect();
        let centre = |st: &CrState| st.position + o.shape.center().rotated(st.orientation);
        g = g.add(
            Path::new()
                .set("d", path_d(within.iter().map(|st| view.px(centre(st))), false))
                .set("fill", "none")
                .set("stroke", "#9a9a9a")
                .set("stroke-width", 1),
        );
        for st in within.iter().filter(|st| view.on_second(st.time_step)) {
            g = g.add(
                view.outline(o.shape.placed(st.position, st.orientation, 0.0))
                    .set("fill", "none")
                    .set("stroke", view.color_at(st.time_step))
                    .set("stroke-width", 1),
            );
        }
        if let Some(st) = within.first() {
            let (x, y) = view.px(centre(st));
            g = g.add(halo(text(x + 3.0, y - 3.0, 9.0, &o.id.to_string())));
        }
    }
    g
}

/// Each ego's rectangle (of vehicle `v`) once a second, its centre line coloured by time, and its
/// outcome at its start.
fn egos(summary: &CrSummary, v: &CrVehicle, view: &View) -> Group {
    let mut g = Group::new();
    for r in &summary.problems {
        for st in r.states.iter().filter(|st| view.on_second(st.time_step)) {
            g = g.add(
                view.outline(v.outline(Vec2::new(st.x, st.y), st.orientation))
                    .set("fill", view.color_at(st.time_step))
                    .set("fill-opacity", 0.75)
                    .set("stroke", "#222")
                    .set("stroke-width", 0.6),
            );
        }
        for pair in r.states.windows(2) {
            let (a, b) = (
                view.px(Vec2::new(pair[0].x, pair[0].y)),
                view.px(Vec2::new(pair[1].x, pair[1].y)),
            );
            g = g.add(
                Line::new()
                    .set("x1", format!("{:.1}", a.0))
                    .set("y1", format!("{:.1}", a.1))
                    .set("x2", format!("{:.1}", b.0))
                    .set("y2", format!("{:.1}", b.1))
                    .set("stroke", view.color_at(pair[0].time_step))
                    .set("stroke-width", 2.5),
            );
        }
        if let Some(st) = r.states.first() {
            let (x, y) = view.px(Vec2::new(st.x, st.y));
            let label = format!("ego {}: {}", r.problem_id, r.status.kind());
            g = g.add(halo(text(x + 4.0, y + 14.0, 11.0, &label)));
        }
    }
    g
}

/// The time colour bar from 0 to `span` (s), 200 px wide, its left edge at `x`, top at `y` (px).
fn colour_bar(x: f64, y: f64, span: f64) -> Group {
    let mut g = Group::new();
    for k in 0..40 {
        g = g.add(
            Rectangle::new()
                .set("x", x + k as f64 * 5.0)
                .set("y", y)
                .set("width", 5.5)
                .set("height", 10)
                .set("fill", viridis(k as f64 / 39.0)),
        );
    }
    g.add(text(x, y + 24.0, 10.0, "0 s"))
        .add(text(x + 170.0, y + 24.0, 10.0, &format!("{span:.1} s")))
        .add(text(x - 34.0, y + 9.0, 10.0, "time"))
}

/// The figure of `summary`, the drive of `sc` by vehicle `v` under `prediction`.
pub fn commonroad_svg(sc: &CrScenario, v: &CrVehicle, prediction: CrPrediction, summary: &CrSummary) -> String {
    let (shapes, lanes) = goals(sc);
    let framed = sc
        .problems
        .iter()
        .map(|p| p.initial.position)
        .chain(
            summary
                .problems
                .iter()
                .flat_map(|r| r.states.iter().map(|s| Vec2::new(s.x, s.y))),
        )
        .chain(shapes.iter().flat_map(|s| s.outline()))
        // A goal lane may run on for hundreds of metres: only where it begins is framed.
        .chain(
            lanes
                .iter()
                .filter_map(|&id| sc.lanelet(id))
                .flat_map(|l| l.left.first().into_iter().chain(l.right.first()).copied()),
        );
    let (x0, y0, x1, y1) = bounds(framed);
    let (x0, y0, x1, y1) = (x0 - PAD_M, y0 - PAD_M, x1 + PAD_M, y1 + PAD_M);
    let s = (1000.0 / (x1 - x0).max(1e-6)).min(700.0 / (y1 - y0).max(1e-6));
    let (w, h) = (((x1 - x0) * s).max(900.0), (y1 - y0) * s + 90.0);
    // The time span: the longest drive (s).
    let last_step = summary
        .problems
        .iter()
        .filter_map(|r| r.states.last().map(|st| st.time_step))
        .max()
        .unwrap_or(0);
    let first_step = sc.problems.iter().map(|p| p.initial.time_step).min().unwrap_or(0);
    let view = View {
        x0,
        y1,
        s,
        first_step,
        dt: sc.dt,
        span: ((last_step - first_step) as f64 * sc.dt).max(sc.dt),
    };
    let steps: Vec<String> = summary
        .goal_reached_step
        .iter()
        .map(|s| s.map_or("-".into(), |k| k.to_string()))
        .collect();
    let title = format!(
        "{}, {} prediction: {} (goal steps {}), min clearance {}",
        sc.benchmark_id,
        prediction.name(),
        summary.status,
        steps.join(", "),
        summary.min_clearance_m.map_or("-".into(), |m| format!("{m:.2} m"))
    );
    let (tx, ty) = (|x: f64| view.x(x), |y: f64| view.y(y));
    let (grid, labels) = metre_grid((x0, y0, x1, y1), (w, h - 40.0), (&tx, &ty));
    // What lies beyond the map's area is clipped.
    let map = Group::new()
        .set("clip-path", "url(#map)")
        .add(road_and_goals(sc, &view, &shapes, &lanes))
        .add(grid)
        .add(others(sc, &view, last_step.max(first_step)))
        .add(egos(summary, v, &view));
    heading(
        white_document(w, h),
        &title,
        "grey: road · dashed green: goal · the others: outlines once a second · ego: rectangles once a second · colour: time",
    )
    .add(
            Definitions::new().add(
                ClipPath::new().set("id", "map").add(
                    Rectangle::new()
                        .set("x", 0)
                        .set("y", 50)
                        .set("width", w)
                        .set("height", h - 90.0),
                ),
            ),
        )
        .add(map)
        .add(labels)
        .add(scale_bar(s, h - 30.0))
        .add(colour_bar(w - 230.0, h - 34.0, view.span))
        .to_string()
}

#[cfg(test)]
mod tests {
    use super::viridis;

    #[test]
    fn the_colour_map_runs_from_viridis_purple_to_yellow() {
        assert_eq!(viridis(0.0), "#440154");
        assert_eq!(viridis(1.0), "#fde725");
        assert_eq!(viridis(-3.0), viridis(0.0));
        assert_eq!(viridis(0.5), "#21918c");
    }
}
