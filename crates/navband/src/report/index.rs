//! `navband-out/index.html`: the main job's report. A summary table first (every closed-loop run:
//! outcome, time to goal, clearance, cycle time, deadline misses, the paper's figure beside
//! navband's where the paper has one), then each section's entries with their first figure inline
//! as a thumbnail that opens full size on the page. Self-contained: figures are embedded as data
//! URIs and a Content-Security-Policy forbids every request to anywhere else; links to the
//! replays and data files stay links. Opened with `#selftest` it checks that every image decoded
//! and writes the result into `<pre id="selftest">` (the headless-Chromium test).

use crate::sim::Metrics;
use base64::Engine as _;
use std::fmt::Write as _;
use std::path::Path;

/// One linked item: its title, a line of figures, and (label, relative link) pairs; the first
/// link to an `.svg` or `.png` is shown inline.
#[derive(Debug, Clone)]
pub struct Entry {
    /// Title.
    pub title: String,
    /// One line of figures.
    pub summary: String,
    /// Links: (label, relative path).
    pub links: Vec<(String, String)>,
}

/// One row of the summary table.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryRow {
    /// Scenario.
    pub scenario: String,
    /// `reached`, `collision`, `safe_stop`.
    pub outcome: String,
    /// Whether the goal was reached without collision (the others are marked).
    pub ok: bool,
    /// Time to the goal (s), when reached.
    pub time_to_goal_s: Option<f64>,
    /// Smallest ground-truth clearance (m); NaN without obstacles.
    pub min_clearance_m: f64,
    /// Planning time per cycle: median and p99 (ms).
    pub cycle_ms: (f64, f64),
    /// Cycles past the deadline.
    pub deadline_misses: usize,
    /// The paper's trajectory duration (s) and cycle time (ms) for this scenario (its Table 2).
    pub paper: Option<(f64, f64)>,
}

impl SummaryRow {
    /// The row of a run's metrics; the paper's figures looked up by the scenario's name.
    pub fn of(m: &Metrics) -> Self {
        let paper = crate::eval::paper::PAPER
            .iter()
            .find(|p| p.0 == m.scenario)
            .map(|&(_, _, duration, cycle)| (duration, cycle));
        Self {
            scenario: m.scenario.clone(),
            outcome: m.outcome.to_string(),
            ok: m.reached_goal && !m.collision,
            time_to_goal_s: m.time_to_goal_s,
            min_clearance_m: m.min_clearance_m,
            cycle_ms: (m.cycle_ms.median, m.cycle_ms.p99),
            deadline_misses: m.deadline_misses,
            paper,
        }
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The figure at `root`/`rel` as a data URI, if it is an SVG or PNG that can be read.
fn data_uri(root: &Path, rel: &str) -> Option<String> {
    let mime = if rel.ends_with(".svg") {
        "image/svg+xml"
    } else if rel.ends_with(".png") {
        "image/png"
    } else {
        return None;
    };
    let bytes = std::fs::read(root.join(rel)).ok()?;
    Some(format!(
        "data:{mime};base64,{}",
        base64::engine::general_purpose::STANDARD.encode(bytes)
    ))
}

const STYLE: &str = "body{font:15px system-ui,sans-serif;margin:24px;max-width:1100px;color:#222}\
table{border-collapse:collapse;margin:8px 0 16px}td,th{padding:3px 10px;border-bottom:1px solid #ddd;text-align:right}\
td:first-child,th:first-child{text-align:left}.bad{color:#b2182b;font-weight:600}.p{color:#777}\
.e{display:flex;gap:14px;align-items:flex-start;margin:10px 0;padding:8px 0;border-top:1px solid #eee}\
.e img{width:220px;max-height:160px;object-fit:contain;border:1px solid #ccc;cursor:zoom-in;background:#fff}\
.s{color:#555}a{margin-right:10px}\
#lb{display:none;position:fixed;inset:0;background:rgba(0,0,0,.75);align-items:center;justify-content:center;cursor:zoom-out}\
#lb img{max-width:95vw;max-height:95vh;background:#fff}";

const SCRIPT: &str = r##"<script>
"use strict";
const lb = document.getElementById("lb"), big = lb.querySelector("img");
document.querySelectorAll(".e img").forEach(i => i.addEventListener("click", () => { big.src = i.src; lb.style.display = "flex"; }));
lb.addEventListener("click", () => { lb.style.display = "none"; });
if (location.hash === "#selftest") {
  Promise.all([...document.images].filter(i => i.src).map(i => i.decode().then(() => i.naturalWidth > 0, () => false))).then(ok => {
    document.getElementById("selftest").textContent = JSON.stringify({
      images: ok.length, decoded: ok.filter(x => x).length,
      rows: document.querySelectorAll("#summary tbody tr").length,
      external: [...document.querySelectorAll("[src]")].filter(e => !e.getAttribute("src").startsWith("data:")).length,
    });
  });
}
</script>"##;

fn summary_table(rows: &[SummaryRow]) -> String {
    let mut s = String::from(
        "<table id=\"summary\"><thead><tr><th>scenario</th><th>outcome</th><th>time to goal [s]</th>\
         <th>min clearance [m]</th><th>cycle median / p99 [ms]</th><th>deadline misses</th></tr></thead><tbody>\n",
    );
    for r in rows {
        let bad = if r.ok { "" } else { " class=\"bad\"" };
        let paper_t = r.paper.map_or(String::new(), |(d, _)| {
            format!(" <span class=\"p\">(paper {d:.2})</span>")
        });
        let paper_c = r.paper.map_or(String::new(), |(_, c)| {
            format!(" <span class=\"p\">(paper {c:.1})</span>")
        });
        let clearance = if r.min_clearance_m.is_finite() {
            format!("{:.3}", r.min_clearance_m)
        } else {
            "-".into()
        };
        let _ = writeln!(
            s,
            "<tr><td>{}</td><td{bad}>{}</td><td>{}{paper_t}</td><td>{clearance}</td><td>{:.2} / {:.2}{paper_c}</td><td>{}</td></tr>",
            esc(&r.scenario),
            esc(&r.outcome),
            r.time_to_goal_s.map_or("-".into(), |t| format!("{t:.2}")),
            r.cycle_ms.0,
            r.cycle_ms.1,
            r.deadline_misses
        );
    }
    s + "</tbody></table>\n<p class=\"p\">The paper's figures (its Table 2: trajectory duration, cycle time on a 1.8 GHz dual core) are open-loop; navband's are closed-loop on this machine.</p>\n"
}

/// The report page: `rows` in the summary table, then `sections` (title, entries); figures are
/// read from `root` (the output folder the links are relative to).
pub fn index_html(title: &str, rows: &[SummaryRow], sections: &[(String, Vec<Entry>)], root: &Path) -> String {
    let mut s = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; style-src 'unsafe-inline'; script-src 'unsafe-inline'\">\
         <title>{t}</title>\n<style>{STYLE}</style></head><body>\n<h1>{t}</h1>\n",
        t = esc(title)
    );
    if !rows.is_empty() {
        s += "<h2>Summary</h2>\n";
        s += &summary_table(rows);
    }
    for (name, entries) in sections {
        let _ = writeln!(s, "<h2>{}</h2>", esc(name));
        if entries.is_empty() {
            s += "<p class=\"s\">skipped (see the main job's output)</p>\n";
        }
        for e in entries {
            s += "<div class=\"e\">";
            if let Some(uri) = e.links.iter().find_map(|(_, href)| data_uri(root, href)) {
                let _ = write!(s, "<img alt=\"{}\" src=\"{uri}\">", esc(&e.title));
            }
            let _ = write!(
                s,
                "<div><b>{}</b> <span class=\"s\">{}</span><br>",
                esc(&e.title),
                esc(&e.summary)
            );
            for (label, href) in &e.links {
                let _ = write!(s, "<a href=\"{}\">{}</a>", esc(href), esc(label));
            }
            s += "</div></div>\n";
        }
    }
    s + "<div id=\"lb\"><img alt=\"figure\"></div>\n<pre id=\"selftest\"></pre>\n" + SCRIPT + "\n</body></html>\n"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_are_inlined_and_the_summary_comes_first() {
        let d = std::env::temp_dir().join(format!("navband-index-{}", std::process::id()));
        std::fs::create_dir_all(d.join("a")).unwrap();
        std::fs::write(
            d.join("a/run.svg"),
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"4\" height=\"4\"/>",
        )
        .unwrap();
        let rows = [SummaryRow {
            scenario: "paper-static".into(),
            outcome: "reached".into(),
            ok: true,
            time_to_goal_s: Some(20.5),
            min_clearance_m: 0.6,
            cycle_ms: (0.5, 3.0),
            deadline_misses: 0,
            paper: Some((20.14, 14.91)),
        }];
        let entry = Entry {
            title: "a".into(),
            summary: "x".into(),
            links: vec![
                ("run.svg".into(), "a/run.svg".into()),
                ("replay".into(), "a/replay.html".into()),
            ],
        };
        let html = index_html("t", &rows, &[("S".into(), vec![entry])], &d);
        let summary = html.find("id=\"summary\"").unwrap();
        assert!(summary < html.find("<h2>S</h2>").unwrap());
        assert!(html.contains("(paper 20.14)") && html.contains("src=\"data:image/svg+xml;base64,"));
        assert!(html.contains("href=\"a/replay.html\""));
        std::fs::remove_dir_all(&d).unwrap();
    }
}
