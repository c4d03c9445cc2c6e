//! The crowd figure of one variant: every run over the same recording on one map — the recorded
//! people's tracks in light grey, each run's driven path coloured by how it ended (green: reached,
//! red: the robot's collision, orange: timed out or gave up), its start and goal, a metre grid
//! and a scale bar, and the counts in the title.

use super::run_svg::{halo, metre_grid, scale_bar};
use super::svg::{bounds, heading, polyline, text, white_document};
use crate::geom::Vec2;
use crate::obstacle::recorded::Recording;
use crate::sim::crowd::{CrowdSummary, Pair};
use crate::sim::Metrics;
use svg::node::element::Circle;

/// Colour of a run by its end: reached, the robot's collision, or neither.
fn outcome_color(m: &Metrics) -> &'static str {
    if m.collision {
        "#d7191c"
    } else if m.reached_goal {
        "#1a9641"
    } else {
        "#fdae61"
    }
}

/// The figure of `summary`'s runs: `metrics` and driven `paths` (m) in the order of `pairs`, over
/// the people of `rec`, titled with the scene's name.
pub fn crowd_svg(
    scene: &str,
    rec: &Recording,
    pairs: &[Pair],
    metrics: &[Metrics],
    paths: &[Vec<[f64; 2]>],
    summary: &CrowdSummary,
) -> String {
    let people = rec.tracks.iter().flat_map(|t| t.positions.iter().copied());
    let ends = pairs
        .iter()
        .flat_map(|p| [Vec2::new(p.start[0], p.start[1]), Vec2::new(p.goal[0], p.goal[1])]);
    let (x0, y0, x1, y1) = bounds(people.chain(ends));
    let (x0, y0, x1, y1) = (x0 - 0.5, y0 - 0.5, x1 + 0.5, y1 + 0.5);
    let sc = 900.0 / (x1 - x0).max(1e-6);
    let (w, h) = (900.0, ((y1 - y0) * sc).min(4000.0) + 50.0);
    let tx = |x: f64| (x - x0) * sc;
    let ty = |y: f64| 50.0 + (y1 - y) * sc;
    let mut doc = white_document(w, h);
    let title = format!(
        "{scene}, {}: {} of {} reached, {} robot collisions, {} standing contacts, {} timeouts",
        summary.variant_name(),
        summary.reached_goal,
        summary.runs,
        summary.robot_collisions,
        summary.standing_contacts,
        summary.timeouts
    );
    doc = heading(doc, &title, "grey: the recorded people · driven paths: green reached, red the robot's collision, orange timed out or gave up · dot: start · ring: goal");
    let (grid, labels) = metre_grid((x0, y0, x1, y1), (w, h), (&tx, &ty));
    doc = doc.add(grid);
    for t in &rec.tracks {
        doc = doc.add(polyline(
            t.positions.iter().map(|p| (tx(p.x), ty(p.y))),
            "#d0d0d0",
            0.8,
            "none",
        ));
    }
    for ((pair, m), path) in pairs.iter().zip(metrics).zip(paths) {
        let color = outcome_color(m);
        doc = doc.add(polyline(path.iter().map(|p| (tx(p[0]), ty(p[1]))), color, 1.4, "none"));
        doc = doc
            .add(
                Circle::new()
                    .set("cx", tx(pair.start[0]))
                    .set("cy", ty(pair.start[1]))
                    .set("r", 2.5)
                    .set("fill", color),
            )
            .add(
                Circle::new()
                    .set("cx", tx(pair.goal[0]))
                    .set("cy", ty(pair.goal[1]))
                    .set("r", 4)
                    .set("fill", "none")
                    .set("stroke", color)
                    .set("stroke-width", 1.2),
            );
        if m.collision {
            doc = doc.add(halo(text(
                tx(pair.start[0]) + 4.0,
                ty(pair.start[1]) - 4.0,
                10.0,
                &m.scenario,
            )));
        }
    }
    doc = doc.add(scale_bar(sc, h));
    doc = doc.add(labels);
    doc.to_string()
}
