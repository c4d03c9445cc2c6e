//! SVG figures of global plans: the costmap (optionally with the potential as a heat map) as an
//! embedded PNG raster, paths as polylines, start and goal markers, and a legend per panel.

use crate::geom::{Pose2, Vec2};
use crate::map::{export, Costmap};
use base64::Engine;
use svg::node::element::{Circle, Group, Image, Line, Polyline, Rectangle, Text};
use svg::Document;

/// The bounding box (x0, y0, x1, y1) of `points` (m), or (-1, -1, 1, 1) when there are none.
pub fn bounds(points: impl IntoIterator<Item = Vec2>) -> (f64, f64, f64, f64) {
    let (mut x0, mut y0, mut x1, mut y1) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in points {
        x0 = x0.min(p.x);
        y0 = y0.min(p.y);
        x1 = x1.max(p.x);
        y1 = y1.max(p.y);
    }
    if x0.is_finite() {
        (x0, y0, x1, y1)
    } else {
        (-1.0, -1.0, 1.0, 1.0)
    }
}

/// A polyline through page points `pts` (px) in `color`, `width` (px) wide, dashed by `dash`
/// (an SVG dash array, `"none"` for solid).
pub fn polyline(pts: impl IntoIterator<Item = (f64, f64)>, color: &str, width: f64, dash: &str) -> Polyline {
    let pts: Vec<String> = pts.into_iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
    Polyline::new()
        .set("points", pts.join(" "))
        .set("fill", "none")
        .set("stroke", color.to_string())
        .set("stroke-width", width)
        .set("stroke-dasharray", dash.to_string())
}

/// An empty `w` x `h` document on a white background.
pub fn white_document(w: f64, h: f64) -> Document {
    Document::new()
        .set("viewBox", (0.0, 0.0, w, h))
        .set("width", w)
        .set("height", h)
        .add(Rectangle::new().set("width", w).set("height", h).set("fill", "white"))
}

/// One path drawn in a panel.
#[derive(Debug, Clone)]
pub struct PathLayer<'a> {
    /// Legend label.
    pub label: String,
    /// CSS colour.
    pub color: &'static str,
    /// World points (m).
    pub points: &'a [Vec2],
}

/// One panel: a map, an optional potential, paths, and legend lines.
#[derive(Debug, Clone)]
pub struct Panel<'a> {
    /// Panel title.
    pub title: String,
    /// The costmap drawn underneath.
    pub costmap: &'a Costmap,
    /// Potential field to draw as a heat map, with its unreached value.
    pub potential: Option<(&'a [f32], f32)>,
    /// Paths to draw.
    pub paths: Vec<PathLayer<'a>>,
    /// Start pose (m, rad).
    pub start: Pose2,
    /// Goal pose (m, rad).
    pub goal: Pose2,
    /// Extra legend lines (figures).
    pub notes: Vec<String>,
}

const PANEL_W: f64 = 760.0;
const HEADER: f64 = 34.0;
const FOOTER_LINE: f64 = 18.0;

fn raster_uri(panel: &Panel) -> String {
    let img = match panel.potential {
        Some((pot, high)) => export::potential_rgb(panel.costmap, pot, high),
        None => export::costmap_rgb(panel.costmap),
    };
    let b64 = base64::engine::general_purpose::STANDARD.encode(export::png(&img));
    format!("data:image/png;base64,{b64}")
}

/// A sans-serif text element at (x, y) (px).
pub(crate) fn text(x: f64, y: f64, size: f64, s: &str) -> Text {
    Text::new(s)
        .set("x", x)
        .set("y", y)
        .set("font-family", "sans-serif")
        .set("font-size", size)
}

/// A map figure's two header lines: the bold title (15 px) and the legend (12 px) under it.
pub(crate) fn heading(doc: Document, title: &str, legend: &str) -> Document {
    doc.add(text(8.0, 20.0, 15.0, title).set("font-weight", "bold"))
        .add(text(8.0, 40.0, 12.0, legend))
}

fn draw_panel(p: &Panel, x0: f64) -> (Group, f64) {
    let info = p.costmap.info;
    let scale = PANEL_W / info.width as f64;
    let map_h = info.height as f64 * scale;
    let to_px = |v: Vec2| {
        let (mx, my) = info.world_to_map_f(v);
        (mx * scale, HEADER + (info.height as f64 - my) * scale)
    };
    let mut g = Group::new().set("transform", format!("translate({x0},0)"));
    g = g.add(text(4.0, 22.0, 16.0, &p.title).set("font-weight", "bold"));
    g = g.add(
        Image::new()
            .set("x", 0)
            .set("y", HEADER)
            .set("width", PANEL_W)
            .set("height", map_h)
            .set("preserveAspectRatio", "none")
            .set("style", "image-rendering:pixelated")
            .set("href", raster_uri(p)),
    );
    let stroke = (2.0f64).max(0.15 / info.resolution * scale).min(4.0);
    for layer in &p.paths {
        let pts: Vec<String> = layer
            .points
            .iter()
            .map(|&v| {
                let (x, y) = to_px(v);
                format!("{x:.2},{y:.2}")
            })
            .collect();
        g = g.add(
            Polyline::new()
                .set("points", pts.join(" "))
                .set("fill", "none")
                .set("stroke", layer.color)
                .set("stroke-width", stroke)
                .set("stroke-linejoin", "round"),
        );
    }
    for (pose, color) in [(p.start, "#1a9850"), (p.goal, "#d73027")] {
        let (x, y) = to_px(pose.pos());
        let r = 6.0;
        g = g.add(
            Circle::new()
                .set("cx", x)
                .set("cy", y)
                .set("r", r)
                .set("fill", color)
                .set("stroke", "white"),
        );
        let (dx, dy) = (pose.theta.cos() * 3.0 * r, -pose.theta.sin() * 3.0 * r);
        g = g.add(
            Line::new()
                .set("x1", x)
                .set("y1", y)
                .set("x2", x + dx)
                .set("y2", y + dy)
                .set("stroke", color)
                .set("stroke-width", 2.5),
        );
    }
    let mut y = HEADER + map_h + FOOTER_LINE;
    for layer in &p.paths {
        g = g.add(
            Rectangle::new()
                .set("x", 4)
                .set("y", y - 10.0)
                .set("width", 14)
                .set("height", 4)
                .set("fill", layer.color),
        );
        g = g.add(text(24.0, y, 13.0, &layer.label));
        y += FOOTER_LINE;
    }
    for n in &p.notes {
        g = g.add(text(4.0, y, 13.0, n));
        y += FOOTER_LINE;
    }
    (g, y)
}

/// Panels side by side in one SVG document.
pub fn panels_svg(panels: &[Panel]) -> String {
    let gap = 20.0;
    let mut doc = Document::new();
    let mut height: f64 = 0.0;
    for (k, p) in panels.iter().enumerate() {
        let (g, h) = draw_panel(p, k as f64 * (PANEL_W + gap));
        height = height.max(h);
        doc = doc.add(g);
    }
    let width = panels.len() as f64 * (PANEL_W + gap) - gap;
    doc.set("viewBox", (0.0, 0.0, width, height + 6.0))
        .set("width", width)
        .set("height", height + 6.0)
        .set("style", "background:white")
        .to_string()
}

/// The paper's Fig. 1: the gradient path and the grid path side by side over the same potential,
/// each with its length and smoothness figures.
pub fn comparison_svg(
    cm: &Costmap,
    potential: &[f32],
    pot_high: f32,
    c: &crate::eval::tracebacks::Comparison,
    start: Pose2,
    goal: Pose2,
) -> String {
    let note = |s: &crate::global::Smoothness| {
        format!(
            "length {:.2} m, total turn {:.2} rad, max curvature {:.2} 1/m, kinks {}",
            s.length_m, s.total_turn_rad, s.max_curvature, s.kinks
        )
    };
    let (gp, rp) = (c.gradient.points(), c.grid.points());
    fn panel<'a>(
        cm: &'a Costmap,
        potential: &'a [f32],
        pot_high: f32,
        (title, label, color): (&str, &str, &'static str),
        pts: &'a [Vec2],
        notes: Vec<String>,
        (start, goal): (Pose2, Pose2),
    ) -> Panel<'a> {
        Panel {
            title: title.into(),
            costmap: cm,
            potential: Some((potential, pot_high)),
            paths: vec![PathLayer {
                label: label.into(),
                color,
                points: pts,
            }],
            start,
            goal,
            notes,
        }
    }
    let ends = (start, goal);
    panels_svg(&[
        panel(
            cm,
            potential,
            pot_high,
            ("a) gradient descent on the potential", "gradient path", "#d7191c"),
            &gp,
            vec![note(&c.gradient_smoothness)],
            ends,
        ),
        panel(
            cm,
            potential,
            pot_high,
            ("b) normal A* (grid path)", "grid path", "#2b83ba"),
            &rp,
            vec![note(&c.grid_smoothness)],
            ends,
        ),
    ])
}
