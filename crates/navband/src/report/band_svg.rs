//! The band as the paper's Fig. 5 draws it: an arrow per pose, the alternative candidates as
//! thin lines in another colour, obstacles as dots with their safety circles (radius
//! min_obstacle_dist) and, for moving ones, their predicted paths over the band's duration, on a
//! metric grid.

use super::svg::{bounds, polyline, text, white_document};
use crate::obstacle::PredictedObstacle;
use crate::teb::Band;
use svg::node::element::{Circle, Line, Polygon};
use svg::Document;

/// An SVG of `band` (arrows), the `alternatives` (lines) and `obstacles` titled `title`.
pub fn band_svg(
    title: &str,
    band: &Band,
    alternatives: &[&Band],
    obstacles: &[PredictedObstacle],
    safety: f64,
) -> String {
    let horizon = band.duration();
    let predicted: Vec<Vec<crate::geom::Vec2>> = obstacles
        .iter()
        .filter(|o| o.is_dynamic())
        .map(|o| (0..=40).map(|i| o.at(horizon * i as f64 / 40.0)).collect())
        .collect();
    let pts = band
        .poses
        .iter()
        .map(|p| p.pos())
        .chain(alternatives.iter().flat_map(|b| b.poses.iter().map(|p| p.pos())))
        .chain(obstacles.iter().map(|o| o.position))
        .chain(predicted.iter().flatten().copied())
        .collect::<Vec<_>>();
    let (x0, y0, x1, y1) = bounds(pts);
    let m = safety + 0.5;
    let (x0, y0, x1, y1) = (x0 - m, y0 - m, x1 + m, y1 + m);
    let scale = 800.0 / (x1 - x0).max(1e-6);
    let (w, h) = (800.0, (y1 - y0) * scale + 40.0);
    let tx = |x: f64| (x - x0) * scale;
    let ty = |y: f64| 40.0 + (y1 - y) * scale;
    let mut doc = white_document(w, h);
    doc = doc.add(
        text(
            8.0,
            22.0,
            15.0,
            &format!(
                "{title}: {} poses, {:.2} s{}",
                band.len(),
                band.duration(),
                if alternatives.is_empty() {
                    String::new()
                } else {
                    format!(" (selected; {} alternatives in grey)", alternatives.len())
                }
            ),
        )
        .set("font-weight", "bold"),
    );
    doc = metric_grid(doc, (x0, y0, x1, y1), w, &tx, &ty);
    for b in alternatives {
        doc = doc.add(polyline(
            b.poses.iter().map(|p| (tx(p.x), ty(p.y))),
            "#7f7f7f",
            1.4,
            "5 3",
        ));
    }
    for path in &predicted {
        doc = doc.add(polyline(path.iter().map(|p| (tx(p.x), ty(p.y))), "#2b83ba", 1.2, "2 3"));
        if let Some(end) = path.last() {
            doc = doc.add(
                Circle::new()
                    .set("cx", tx(end.x))
                    .set("cy", ty(end.y))
                    .set("r", 2.5)
                    .set("fill", "none")
                    .set("stroke", "#2b83ba"),
            );
        }
    }
    for o in obstacles {
        let (cx, cy) = (tx(o.position.x), ty(o.position.y));
        doc = doc.add(
            Circle::new()
                .set("cx", cx)
                .set("cy", cy)
                .set("r", safety * scale)
                .set("fill", "#2b83ba")
                .set("fill-opacity", 0.12)
                .set("stroke", "#2b83ba"),
        );
        doc = doc.add(
            Circle::new()
                .set("cx", cx)
                .set("cy", cy)
                .set("r", 3.5)
                .set("fill", "#2b83ba"),
        );
    }
    let len = 0.18 * scale;
    for p in &band.poses {
        let (line, head) = pose_arrow(tx(p.x), ty(p.y), p.theta, len);
        doc = doc.add(line).add(head);
    }
    doc.to_string()
}

/// Grey lines every metre over the box (x0, y0, x1, y1) (m) of a figure `w` px wide.
fn metric_grid(
    mut doc: Document,
    (x0, y0, x1, y1): (f64, f64, f64, f64),
    w: f64,
    tx: &dyn Fn(f64) -> f64,
    ty: &dyn Fn(f64) -> f64,
) -> Document {
    for gx in (x0.ceil() as i64)..=(x1.floor() as i64) {
        doc = doc.add(
            Line::new()
                .set("x1", tx(gx as f64))
                .set("x2", tx(gx as f64))
                .set("y1", ty(y1))
                .set("y2", ty(y0))
                .set("stroke", "#eee"),
        );
    }
    for gy in (y0.ceil() as i64)..=(y1.floor() as i64) {
        doc = doc.add(
            Line::new()
                .set("x1", 0)
                .set("x2", w)
                .set("y1", ty(gy as f64))
                .set("y2", ty(gy as f64))
                .set("stroke", "#eee"),
        );
    }
    doc
}

/// A red arrow of `len` px from (cx, cy) px along heading `theta` (rad): its shaft and its head.
fn pose_arrow(cx: f64, cy: f64, theta: f64, len: f64) -> (Line, Polygon) {
    let (c, s) = (theta.cos(), -theta.sin());
    let (hx, hy) = (cx + c * len, cy + s * len);
    let line = Line::new()
        .set("x1", cx)
        .set("y1", cy)
        .set("x2", hx)
        .set("y2", hy)
        .set("stroke", "#d7191c")
        .set("stroke-width", 1.6);
    let (bx, by) = (hx - c * 6.0, hy - s * 6.0);
    let head = format!(
        "{hx:.1},{hy:.1} {:.1},{:.1} {:.1},{:.1}",
        bx - s * 3.5,
        by + c * 3.5,
        bx + s * 3.5,
        by - c * 3.5
    );
    (line, Polygon::new().set("points", head).set("fill", "#d7191c"))
}
