//! `replay.html`: one self-contained page (no network, no external scripts) that plays a run —
//! play/pause (also Space; from the start again at the end), playback speed, a time slider,
//! `#at=F` to open at a fraction F of the run, the vehicle footprint, the obstacles with their safety circles and
//! predicted paths, the selected band and the candidates, walls, and the metrics. Opened with
//! `#selftest` it steps the slider itself and writes what it drew into `<pre id="selftest">`
//! (used by the headless-Chromium test).

use crate::sim::RunLog;
use serde_json::json;

/// A coordinate (m), angle (rad) or speed (m/s) rounded to a thousandth: millimetres are finer
/// than anything the page draws, and 17-digit floats made the page several times larger.
fn milli(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

fn milli_points<const N: usize>(pts: &[[f64; N]]) -> Vec<[f64; N]> {
    pts.iter().map(|p| p.map(milli)).collect()
}

/// A point (m) rounded to the centimetre: for the dashed lines (candidates, predictions), under
/// a pixel at the page's scale.
fn centi(p: &[f64; 2]) -> [f64; 2] {
    p.map(|v| (v * 100.0).round() / 100.0)
}

/// A candidate band drawn as a dashed line: every other pose (and the last), to the centimetre.
fn thinned(pts: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = pts.iter().step_by(2).map(centi).collect();
    if pts.len() % 2 == 0 {
        out.extend(pts.last().map(centi));
    }
    out
}

/// The replay page of `log`; `walls` from [`super::run_svg::wall_rects`], `radius` the
/// footprint's bounding radius (m), `safety` min_obstacle_dist (m).
pub fn replay_html(log: &RunLog, walls: &[[f64; 4]], radius: f64, safety: f64) -> String {
    // One frame per planning cycle, with the vehicle and obstacles at that time.
    let mut frames = Vec::with_capacity(log.cycles.len());
    let mut k = 0;
    for c in &log.cycles {
        while k + 1 < log.steps.len() && log.steps[k].t < c.t {
            k += 1;
        }
        let r = log.steps.get(k);
        frames.push(json!({
            "t": (c.t * 1000.0).round() / 1000.0,
            "pose": r.map(|r| [r.state.pose.x, r.state.pose.y, r.state.pose.theta].map(milli)),
            "v": r.map(|r| milli(r.state.v)),
            // An obstacle not in the scene (a recorded person outside their track) is null.
            "obstacles": r.map(|r| {
                r.obstacles
                    .iter()
                    .zip(&r.present)
                    .map(|(o, &here)| {
                        if here {
                            json!([milli(o.x), milli(o.y)])
                        } else {
                            serde_json::Value::Null
                        }
                    })
                    .collect::<Vec<_>>()
            }),
            // The page draws the band's path, not its headings.
            "band": c.band.iter().map(|q| [milli(q[0]), milli(q[1])]).collect::<Vec<_>>(),
            "candidates": c.candidates.iter().map(|b| thinned(b)).collect::<Vec<_>>(),
            "predictions": c.predictions.iter().map(|p| p.iter().map(centi).collect::<Vec<_>>()).collect::<Vec<_>>(),
            "stop": c.safe_stop,
        }));
    }
    let radii: Vec<f64> = log.shapes.iter().map(crate::obstacle::Shape::extent).collect();
    let data = json!({
        "metrics": log.metrics,
        "frames": frames,
        "walls": milli_points(walls),
        "radius": radius,
        "safety": safety,
        "radii": radii,
        "labels": log.labels,
        "path": log.steps.iter().step_by(5).map(|r| [milli(r.state.pose.x), milli(r.state.pose.y)]).collect::<Vec<_>>(),
    });
    // `</` cannot appear inside the script element.
    let data = data.to_string().replace("</", "<\\/");
    format!("{HEAD}{}{TAIL}", data, HEAD = HEAD, TAIL = TAIL)
}

const HEAD: &str = r##"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>navband replay</title>
<style>
body{font:14px system-ui,sans-serif;margin:12px;color:#222}
#bar{display:flex;gap:10px;align-items:center;margin:6px 0}
#t{min-width:7em}
canvas{border:1px solid #ccc;background:#fff}
table{border-collapse:collapse;margin-top:8px}td{padding:2px 10px;border-bottom:1px solid #eee}
</style></head><body>
<h2 id="title">navband replay</h2>
<div id="bar"><button id="play" title="Space">play</button><select id="speed" title="playback speed"><option value="0.5">0.5x</option><option value="1" selected>1x</option><option value="2">2x</option><option value="4">4x</option></select><input id="slider" type="range" min="0" max="0" value="0" style="width:600px"><span id="t"></span></div>
<canvas id="view" width="960" height="560"></canvas>
<table id="metrics"></table>
<pre id="selftest"></pre>
<script type="application/json" id="data">"##;

const TAIL: &str = r##"</script>
<script>
"use strict";
const D = JSON.parse(document.getElementById("data").textContent);
const cv = document.getElementById("view"), g = cv.getContext("2d", { willReadFrequently: true });
const slider = document.getElementById("slider"), tl = document.getElementById("t");
const playBtn = document.getElementById("play");
slider.max = Math.max(0, D.frames.length - 1);
document.getElementById("title").textContent = "navband replay: " + D.metrics.scenario + " (" + D.metrics.outcome + ")";
const mt = document.getElementById("metrics");
for (const [k, v] of Object.entries(D.metrics)) {
  const tr = document.createElement("tr");
  const a = document.createElement("td"), b = document.createElement("td");
  a.textContent = k; b.textContent = typeof v === "number" ? (Math.round(v * 1000) / 1000).toString() : JSON.stringify(v);
  tr.append(a, b); mt.append(tr);
}
// World bounds from the driven path, obstacles and bands.
let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
const grow = (p) => { x0 = Math.min(x0, p[0]); x1 = Math.max(x1, p[0]); y0 = Math.min(y0, p[1]); y1 = Math.max(y1, p[1]); };
D.path.forEach(grow);
D.frames.forEach(f => { (f.obstacles || []).forEach(o => o && grow(o)); f.band.forEach(grow); });
if (!isFinite(x0)) { x0 = -1; x1 = 1; y0 = -1; y1 = 1; }
const pad = D.safety + 0.6; x0 -= pad; y0 -= pad; x1 += pad; y1 += pad;
cv.height = Math.max(200, Math.min(720, Math.round(cv.width * (y1 - y0) / (x1 - x0))));
const s = Math.min(cv.width / (x1 - x0), cv.height / (y1 - y0));
const X = (x) => (x - x0) * s, Y = (y) => cv.height - (y - y0) * s;
function line(pts, color, w, dash) {
  if (!pts.length) return;
  g.beginPath(); g.strokeStyle = color; g.lineWidth = w; g.setLineDash(dash || []);
  pts.forEach((p, i) => i ? g.lineTo(X(p[0]), Y(p[1])) : g.moveTo(X(p[0]), Y(p[1])));
  g.stroke(); g.setLineDash([]);
}
function circle(x, y, r, fill, stroke) {
  g.beginPath(); g.arc(X(x), Y(y), Math.max(r * s, 2), 0, 2 * Math.PI);
  if (fill) { g.fillStyle = fill; g.fill(); }
  if (stroke) { g.strokeStyle = stroke; g.lineWidth = 1.5; g.stroke(); }
}
function draw(i) {
  const f = D.frames[i];
  g.fillStyle = "#fff"; g.fillRect(0, 0, cv.width, cv.height);
  g.fillStyle = "#555";
  for (const w of D.walls) g.fillRect(X(w[0]), Y(w[1] + w[3]), w[2] * s + 0.5, w[3] * s + 0.5);
  line(D.path, "#bbb", 1.5);
  if (!f) return;
  f.candidates.forEach(c => line(c, "#8c8c8c", 1.2, [5, 3]));
  line(f.band.map(q => [q[0], q[1]]), "#d7191c", 2.2);
  f.predictions.forEach(p => line(p, "#2b83ba", 1.2, [2, 3]));
  (f.obstacles || []).forEach((o, j) => {
    if (!o) return;
    circle(o[0], o[1], D.safety + (D.radii[j] || 0), "rgba(43,131,186,0.12)", "#2b83ba");
    circle(o[0], o[1], D.radii[j] || 0.05, "#2b83ba", null);
    if (D.labels && D.labels[j]) {
      g.fillStyle = "#1b4f72"; g.font = "11px sans-serif";
      g.fillText(D.labels[j], X(o[0]) + (D.radii[j] || 0.05) * s + 3, Y(o[1]) - 3);
    }
  });
  if (f.pose) {
    circle(f.pose[0], f.pose[1], Math.max(D.radius, 0.1), f.stop ? "#fdae61" : "#1a9641", "#0b5d1e");
    g.beginPath(); g.strokeStyle = "#000"; g.lineWidth = 2;
    g.moveTo(X(f.pose[0]), Y(f.pose[1]));
    g.lineTo(X(f.pose[0] + 0.4 * Math.cos(f.pose[2])), Y(f.pose[1] + 0.4 * Math.sin(f.pose[2]))); g.stroke();
  }
  tl.textContent = "t = " + f.t.toFixed(1) + " s" + (f.stop ? " (safe stop)" : "");
}
slider.addEventListener("input", () => draw(+slider.value));
let timer = null;
const speed = document.getElementById("speed");
function stop() { if (timer) { clearInterval(timer); timer = null; } playBtn.textContent = "play"; }
function play() {
  // Played to the end, it starts again from the beginning.
  if (+slider.value >= +slider.max) { slider.value = 0; draw(0); }
  playBtn.textContent = "pause";
  // Frames are planning cycles, 0.1 s apart at 10 Hz: the interval follows the chosen speed.
  timer = setInterval(() => {
    const i = +slider.value + 1;
    if (i > +slider.max) { stop(); return; }
    slider.value = i; draw(i);
  }, 100 / +speed.value);
}
playBtn.addEventListener("click", () => { if (timer) stop(); else play(); });
speed.addEventListener("change", () => { if (timer) { stop(); play(); } });
document.addEventListener("keydown", e => {
  if (e.code === "Space" && e.target.tagName !== "INPUT") { e.preventDefault(); if (timer) stop(); else play(); }
});
// `#at=0.5` opens the run half-way (0: the start, 1: the end).
const at = /#at=([0-9.]+)/.exec(location.hash);
const first = at ? Math.round(Math.min(1, Math.max(0, +at[1])) * +slider.max) : 0;
slider.value = first;
draw(first);
if (location.hash === "#selftest") {
  // Step the slider as a user would and record what is drawn at the vehicle's position.
  const out = { frames: D.frames.length, steps: [] };
  for (const i of [0, Math.floor(D.frames.length / 2), D.frames.length - 1]) {
    if (i < 0) continue;
    slider.value = i; slider.dispatchEvent(new Event("input"));
    const f = D.frames[i];
    // Inside the footprint, behind its centre (the heading line points forward).
    const r = 0.6 * Math.max(D.radius, 0.1);
    const px = f && f.pose
      ? g.getImageData(Math.round(X(f.pose[0] - r * Math.cos(f.pose[2]))), Math.round(Y(f.pose[1] - r * Math.sin(f.pose[2]))), 1, 1).data
      : [0, 0, 0, 0];
    out.steps.push({ i, slider: +slider.value, label: tl.textContent, vehicle_rgb: [px[0], px[1], px[2]] });
  }
  // The controls: Space plays and pauses; play at the end starts from the beginning.
  const space = () => document.dispatchEvent(new KeyboardEvent("keydown", { code: "Space", bubbles: true }));
  space(); const plays = playBtn.textContent === "pause";
  space(); const pauses = playBtn.textContent === "play";
  slider.value = slider.max; playBtn.click();
  const restarts = +slider.value === 0 && playBtn.textContent === "pause";
  stop();
  out.controls = { space_plays: plays, space_pauses: pauses, restarts_at_end: restarts, speeds: speed.options.length };
  document.getElementById("selftest").textContent = JSON.stringify(out);
}
</script></body></html>
"##;
