//! Time-series figures: a grid of panels, each with lines (and optional dots) over a shared time
//! axis — the paper's Fig. 3 d-f for the filter experiments.

use super::svg::text;
use svg::node::element::{Circle, Group, Line, Polyline, Rectangle};
use svg::Document;

/// One series in a panel.
#[derive(Debug, Clone)]
pub struct Series<'a> {
    /// Legend label.
    pub label: &'a str,
    /// CSS colour.
    pub color: &'static str,
    /// Values, one per time sample.
    pub values: Vec<f64>,
    /// Dots instead of a line.
    pub dots: bool,
}

/// One panel.
#[derive(Debug, Clone)]
pub struct TimePanel<'a> {
    /// Title with units.
    pub title: String,
    /// The series.
    pub series: Vec<Series<'a>>,
    /// Limits drawn as dashed lines: (label, value) in the panel's units.
    pub limits: Vec<(String, f64)>,
}

/// Ticks at round values (1, 2 or 5 times a power of ten) covering [lo, hi], at most about `n`,
/// and the decimals their labels need.
pub fn nice_ticks(lo: f64, hi: f64, n: usize) -> (Vec<f64>, usize) {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return (vec![lo], 0);
    }
    let raw = span / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil();
    let ticks: Vec<f64> = (0..)
        .map(|k| (first + k as f64) * step)
        .take_while(|&v| v <= hi + 1e-9 * step)
        .take(1000)
        .map(|v| if v.abs() < 1e-12 * step { 0.0 } else { v })
        .collect();
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    (ticks, decimals)
}

const W: f64 = 520.0;
const H: f64 = 200.0;
const ML: f64 = 52.0;
const MT: f64 = 26.0;
const MB: f64 = 26.0;

/// A limit as a dashed red line across the plot at `y` (px), labelled at its right end.
fn limit_line(label: &str, y: f64, pw: f64) -> Group {
    Group::new()
        .add(
            Line::new()
                .set("x1", ML)
                .set("x2", ML + pw)
                .set("y1", y)
                .set("y2", y)
                .set("stroke", "#b2182b")
                .set("stroke-dasharray", "5 3")
                .set("stroke-width", 1.0),
        )
        .add(text(ML + pw - 6.5 * label.len() as f64 - 4.0, y - 3.0, 10.0, label).set("fill", "#b2182b"))
}

fn panel(p: &TimePanel, t: &[f64], x0: f64, y0: f64) -> Group {
    let mut g = Group::new().set("transform", format!("translate({x0},{y0})"));
    let (t0, t1) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(1.0).max(1e-9),
    );
    let vals = p
        .series
        .iter()
        .flat_map(|s| s.values.iter().copied())
        .chain(p.limits.iter().map(|l| l.1))
        .filter(|v| v.is_finite());
    let (mut lo, mut hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        (lo, hi) = (-1.0, 1.0);
    }
    if hi - lo < 1e-9 {
        lo -= 0.5;
        hi += 0.5;
    }
    let pad = 0.05 * (hi - lo);
    let (lo, hi) = (lo - pad, hi + pad);
    let (pw, ph) = (W - ML - 10.0, H - MT - MB);
    let sx = |v: f64| ML + (v - t0) / (t1 - t0) * pw;
    let sy = |v: f64| MT + (hi - v) / (hi - lo) * ph;
    g = g.add(
        Rectangle::new()
            .set("x", ML)
            .set("y", MT)
            .set("width", pw)
            .set("height", ph)
            .set("fill", "none")
            .set("stroke", "#999"),
    );
    g = g.add(text(ML, 16.0, 13.0, &p.title).set("font-weight", "bold"));
    let (yt, yd) = nice_ticks(lo, hi, 5);
    for v in yt {
        g = g.add(text(4.0, sy(v) + 4.0, 10.0, &format!("{v:.yd$}")));
        g = g.add(
            Line::new()
                .set("x1", ML)
                .set("x2", ML + pw)
                .set("y1", sy(v))
                .set("y2", sy(v))
                .set("stroke", "#eee"),
        );
    }
    let (xt, xd) = nice_ticks(t0, t1, 6);
    for v in xt {
        g = g.add(text(sx(v) - 8.0, H - 8.0, 10.0, &format!("{v:.xd$} s")));
    }
    for (label, v) in &p.limits {
        g = g.add(limit_line(label, sy(*v), pw));
    }
    let mut lx = ML + 8.0;
    for s in &p.series {
        if s.dots {
            for (ti, v) in t.iter().zip(&s.values) {
                g = g.add(
                    Circle::new()
                        .set("cx", sx(*ti))
                        .set("cy", sy(*v))
                        .set("r", 1.2)
                        .set("fill", s.color),
                );
            }
        } else {
            let pts: Vec<String> = t
                .iter()
                .zip(&s.values)
                .map(|(ti, v)| format!("{:.1},{:.1}", sx(*ti), sy(*v)))
                .collect();
            g = g.add(
                Polyline::new()
                    .set("points", pts.join(" "))
                    .set("fill", "none")
                    .set("stroke", s.color)
                    .set("stroke-width", 1.4),
            );
        }
        g = g.add(
            Rectangle::new()
                .set("x", lx)
                .set("y", MT + 4.0)
                .set("width", 10)
                .set("height", 4)
                .set("fill", s.color),
        );
        g = g.add(text(lx + 13.0, MT + 10.0, 10.0, s.label));
        lx += 16.0 + 6.5 * s.label.len() as f64;
    }
    g
}

/// Panels in a grid of `columns`, all over the time samples `t` (s).
pub fn grid_svg(title: &str, t: &[f64], panels: &[TimePanel], columns: usize) -> String {
    let columns = columns.max(1);
    let rows = panels.len().div_ceil(columns);
    let (width, height) = (columns as f64 * W, rows as f64 * H + 30.0);
    let mut doc = Document::new()
        .set("viewBox", (0.0, 0.0, width, height))
        .set("width", width)
        .set("height", height)
        .set("style", "background:white");
    doc = doc.add(text(8.0, 20.0, 15.0, title).set("font-weight", "bold"));
    for (k, p) in panels.iter().enumerate() {
        doc = doc.add(panel(p, t, (k % columns) as f64 * W, 30.0 + (k / columns) as f64 * H));
    }
    doc.to_string()
}

#[cfg(test)]
mod tests {
    use super::nice_ticks;

    #[test]
    fn ticks_fall_on_round_values() {
        assert_eq!(nice_ticks(0.0, 17.3, 6), (vec![0.0, 5.0, 10.0, 15.0], 0));
        assert_eq!(nice_ticks(0.53, 0.545, 5).0.len(), 4);
        let (t, d) = nice_ticks(-0.33, 0.41, 5);
        assert_eq!((t, d), (vec![-0.2, 0.0, 0.2, 0.4], 1));
        assert_eq!(nice_ticks(1.0, 1.0, 5).0, vec![1.0]);
    }
}
