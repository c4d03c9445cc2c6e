//! The x-y-t view of a plan (the paper's Fig. 5 lower row): the selected band, the alternative
//! candidates and the obstacles' predicted paths as curves in space-time, seen in perspective,
//! from the top (x-y), the front (x-t) and the left (y-t). A static obstacle is a vertical line;
//! the band must not come within the safety radius of an obstacle's curve at equal t.

use super::svg::{bounds, polyline, text, white_document};
use crate::obstacle::PredictedObstacle;
use crate::teb::Band;
use svg::node::element::Line;
use svg::Document;

type P3 = [f64; 3];
/// A view: its name, its projection to the page plane, and its axis labels.
type View<'a> = (&'a str, Box<dyn Fn(&P3) -> (f64, f64)>, &'a str, &'a str);

/// Timed positions (x, y, t) of a band's poses.
fn curve(b: &Band) -> Vec<P3> {
    let mut t = 0.0;
    let mut out = Vec::with_capacity(b.len());
    for (k, q) in b.poses.iter().enumerate() {
        out.push([q.x, q.y, t]);
        if k < b.dts.len() {
            t += b.dts[k];
        }
    }
    out
}

/// An SVG with the four x-y-t views of `band`, `alternatives` and `obstacles` (predicted over
/// the longest band's duration), titled `title`.
pub fn xyt_svg(title: &str, band: &Band, alternatives: &[&Band], obstacles: &[PredictedObstacle]) -> String {
    let horizon = alternatives
        .iter()
        .map(|b| b.duration())
        .fold(band.duration(), f64::max);
    let main = curve(band);
    let alts: Vec<Vec<P3>> = alternatives.iter().map(|b| curve(b)).collect();
    let obs: Vec<Vec<P3>> = obstacles
        .iter()
        .map(|o| {
            (0..=60)
                .map(|i| {
                    let t = horizon * i as f64 / 60.0;
                    let p = o.at(t);
                    [p.x, p.y, t]
                })
                .collect()
        })
        .collect();
    // Time is drawn in metres at the scale of max_vel_x-ish motion: 0.25 m per second.
    let ts = 0.25;
    let views: [View; 4] = [
        (
            "perspective",
            Box::new(move |p: &P3| {
                let (c, s) = (0.5f64.cos(), 0.5f64.sin());
                (p[0] * c - p[1] * s, p[2] * ts + 0.45 * (p[0] * s + p[1] * c))
            }),
            "",
            "",
        ),
        ("top (x-y)", Box::new(|p: &P3| (p[0], p[1])), "x [m]", "y [m]"),
        (
            "front (x-t)",
            Box::new(move |p: &P3| (p[0], p[2] * ts)),
            "x [m]",
            "t [s]",
        ),
        (
            "left (y-t)",
            Box::new(move |p: &P3| (p[1], p[2] * ts)),
            "y [m]",
            "t [s]",
        ),
    ];
    let (pw, ph) = (460.0, 330.0);
    let (w, h) = (2.0 * pw, 2.0 * ph + 36.0);
    let mut doc = white_document(w, h);
    doc = doc.add(
        text(
            8.0,
            22.0,
            15.0,
            &format!(
                "{title}: x-y-t, selected band (red), {} alternatives (grey), obstacles' predicted paths (blue)",
                alternatives.len()
            ),
        )
        .set("font-weight", "bold"),
    );
    for (vi, (name, proj, xl, yl)) in views.iter().enumerate() {
        let (ox, oy) = ((vi % 2) as f64 * pw, 36.0 + (vi / 2) as f64 * ph);
        let all = main.iter().chain(alts.iter().flatten()).chain(obs.iter().flatten());
        let (x0, y0, x1, y1) = bounds(all.map(|p| {
            let (a, b) = proj(p);
            crate::geom::Vec2::new(a, b)
        }));
        let (mx, my) = (0.05 * (x1 - x0).max(1e-6), 0.05 * (y1 - y0).max(1e-6));
        let (x0, x1, y0, y1) = (x0 - mx, x1 + mx, y0 - my, y1 + my);
        let sc = ((pw - 50.0) / (x1 - x0)).min((ph - 60.0) / (y1 - y0));
        let tx = |a: f64| ox + 40.0 + (a - x0) * sc;
        let ty = |b: f64| oy + ph - 30.0 - (b - y0) * sc;
        doc = doc.add(text(ox + 10.0, oy + 16.0, 13.0, name));
        if !xl.is_empty() {
            doc = axes(doc, (x0, y0, x1, y1), (ox, oy, pw, ph), (xl, yl), (&tx, &ty), ts);
        }
        let line = |c: &[P3], color: &str, width: f64, dash: &str| {
            polyline(
                c.iter().map(|p| {
                    let (a, b) = proj(p);
                    (tx(a), ty(b))
                }),
                color,
                width,
                dash,
            )
        };
        for c in &obs {
            doc = doc.add(line(c, "#2b83ba", 2.0, "none"));
        }
        for c in &alts {
            doc = doc.add(line(c, "#7f7f7f", 1.3, "5 3"));
        }
        doc = doc.add(line(&main, "#d7191c", 2.2, "none"));
    }
    doc.to_string()
}

/// A panel's axis labels, axes and end values; time axes are drawn at `ts` m per second.
fn axes(
    mut doc: Document,
    (x0, y0, x1, y1): (f64, f64, f64, f64),
    (ox, oy, pw, ph): (f64, f64, f64, f64),
    (xl, yl): (&str, &str),
    (tx, ty): (&dyn Fn(f64) -> f64, &dyn Fn(f64) -> f64),
    ts: f64,
) -> Document {
    doc = doc.add(text(ox + pw * 0.5, oy + ph - 8.0, 11.0, xl));
    doc = doc.add(text(ox + 4.0, oy + ph * 0.5, 11.0, yl));
    // Axes.
    for (a, b, c, d) in [(x0, y0, x1, y0), (x0, y0, x0, y1)] {
        doc = doc.add(
            Line::new()
                .set("x1", tx(a))
                .set("y1", ty(b))
                .set("x2", tx(c))
                .set("y2", ty(d))
                .set("stroke", "#999"),
        );
    }
    // The axis ends in their units (time axes drawn at `ts` m per second).
    let unit = |v: f64, is_t: bool| if is_t { v / ts } else { v };
    let y_is_t = yl.starts_with('t');
    doc = doc.add(text(tx(x0), oy + ph - 18.0, 10.0, &format!("{:.1}", x0)));
    doc = doc.add(text(tx(x1) - 24.0, oy + ph - 18.0, 10.0, &format!("{:.1}", x1)));
    doc = doc.add(text(ox + 4.0, ty(y0), 10.0, &format!("{:.1}", unit(y0, y_is_t))));
    doc = doc.add(text(ox + 4.0, ty(y1) + 10.0, 10.0, &format!("{:.1}", unit(y1, y_is_t))));
    doc
}
