//! `replay.html`: one self-contained page (no network, no external scripts) that plays a run —
//! play/pause (also Space; from the start again at the end), playback speed, a time slider,
//! zoom (wheel) and pan (drag), follow-the-robot and fit, a metre grid and a scale bar, start and
//! goal (the xy_goal_tolerance ring) with their headings, the Navigator's mode and reason,
//! `#at=F` to open at a fraction F of the run, the vehicle footprint, the obstacles with their safety circles and
//! predicted paths, the selected band and the candidates, walls, and the metrics. Opened with
//! `#selftest` it steps the slider itself and writes what it drew into `<pre id="selftest">`
//! (used by the headless-Chromium test).

use crate::sim::RunLog;
use serde_json::json;

/// A coordinate (m), angle (rad) or speed (m/s) rounded to a thousandth: millimetres are finer
/// than anything the page draws, and 17-digit floats made the page several times larger.
pub(crate) fn milli(v: f64) -> f64 {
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
    // One frame per planning cycle, with the vehicle and obstacles at that time; the mode in
    // force (in words) as an index into `modes`, each distinct text once.
    let mut frames = Vec::with_capacity(log.cycles.len());
    let mut modes: Vec<String> = Vec::new();
    let mut k = 0;
    for c in &log.cycles {
        while k + 1 < log.steps.len() && log.steps[k].t < c.t {
            k += 1;
        }
        let r = log.steps.get(k);
        let mode = r.map(|r| r.mode.to_string()).unwrap_or_default();
        let m = modes.iter().position(|x| *x == mode).unwrap_or_else(|| {
            modes.push(mode);
            modes.len() - 1
        });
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
            "m": m,
        }));
    }
    let radii: Vec<f64> = log.shapes.iter().map(crate::obstacle::Shape::extent).collect();
    let start = log
        .steps
        .first()
        .map(|r| [r.state.pose.x, r.state.pose.y, r.state.pose.theta].map(milli));
    let data = json!({
        "metrics": log.metrics,
        "frames": frames,
        "modes": modes,
        "walls": milli_points(walls),
        "radius": radius,
        "safety": safety,
        "radii": radii,
        "labels": log.labels,
        "start": start,
        "goal": log.limits.goal.map(milli),
        "tolerance": milli(log.limits.xy_goal_tolerance),
        "path": log.steps.iter().step_by(5).map(|r| [milli(r.state.pose.x), milli(r.state.pose.y)]).collect::<Vec<_>>(),
    });
    page(&data)
}

/// The replay page of `data` (the JSON [`replay_html`] makes; optionally also `road`: polygons
/// drawn as the road surface, and per frame `ego`: the vehicle's outline and `outlines`: each
/// obstacle's, null when absent — world polygons (m) drawn instead of circles).
pub fn page(data: &serde_json::Value) -> String {
    // `</` cannot appear inside the script element.
    let data = data.to_string().replace("</", "<\\/");
    format!("{HEAD}{}{TAIL}", data, HEAD = HEAD, TAIL = TAIL)
}

const HEAD: &str = r##"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>navband replay</title>
<style>
body{font:14px system-ui,sans-serif;margin:12px;color:#222}
#bar{display:flex;gap:10px;align-items:center;margin:6px 0;flex-wrap:wrap}
#t{min-width:7em}
.hint{color:#777;font-size:12px}
canvas{border:1px solid #ccc;background:#fff;cursor:grab}
table{border-collapse:collapse;margin-top:8px}td{padding:2px 10px;border-bottom:1px solid #eee}
</style></head><body>
<h2 id="title">navband replay</h2>
<div id="bar"><button id="play" title="Space">play</button><select id="speed" title="playback speed"><option value="0.5">0.5x</option><option value="1" selected>1x</option><option value="2">2x</option><option value="4">4x</option></select><input id="slider" type="range" min="0" max="0" value="0" style="width:560px"><span id="t"></span>
<label><input id="follow" type="checkbox"> follow the robot</label><button id="fit" title="show the whole run">fit</button><span class="hint">wheel: zoom · drag: pan</span></div>
<canvas id="view" width="960" height="560"></canvas>
<div id="mode" class="hint"></div>
<table id="metrics"></table>
<pre id="selftest"></pre>
<script type="application/json" id="data">"##;

const TAIL: &str = r##"</script>
<script>
"use strict";
const D = JSON.parse(document.getElementById("data").textContent);
const cv = document.getElementById("view"), g = cv.getContext("2d", { willReadFrequently: true });
const slider = document.getElementById("slider"), tl = document.getElementById("t");
const playBtn = document.getElementById("play"), followBox = document.getElementById("follow");
const modeLine = document.getElementById("mode");
slider.max = Math.max(0, D.frames.length - 1);
document.getElementById("title").textContent = "navband replay: " + D.metrics.scenario + " (" + D.metrics.outcome + ")";
const mt = document.getElementById("metrics");
for (const [k, v] of Object.entries(D.metrics)) {
  const tr = document.createElement("tr");
  const a = document.createElement("td"), b = document.createElement("td");
  a.textContent = k; b.textContent = typeof v === "number" ? (Math.round(v * 1000) / 1000).toString() : JSON.stringify(v);
  tr.append(a, b); mt.append(tr);
}
// The run's extent: the driven path, the bands, start and goal, and the obstacles while they are
// near it (one that walks off the map does not shrink the view to nothing).
let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
const grow = (p) => { x0 = Math.min(x0, p[0]); x1 = Math.max(x1, p[0]); y0 = Math.min(y0, p[1]); y1 = Math.max(y1, p[1]); };
D.path.forEach(grow);
if (D.start) grow(D.start);
if (D.goal) grow(D.goal);
D.frames.forEach(f => { f.band.forEach(grow); (f.ego || []).forEach(grow); });
if (!isFinite(x0)) { x0 = -1; x1 = 1; y0 = -1; y1 = 1; }
const near = 3 + D.safety, bx = [x0 - near, y0 - near, x1 + near, y1 + near];
D.frames.forEach(f => (f.obstacles || []).forEach(o => {
  if (o && o[0] > bx[0] && o[0] < bx[2] && o[1] > bx[1] && o[1] < bx[3]) grow(o);
}));
const pad = D.safety + 0.6; x0 -= pad; y0 -= pad; x1 += pad; y1 += pad;
cv.height = Math.max(240, Math.min(720, Math.round(cv.width * (y1 - y0) / (x1 - x0))));
// The view: the world point at the canvas centre and pixels per metre.
function fitView() { return { cx: (x0 + x1) / 2, cy: (y0 + y1) / 2, s: Math.min(cv.width / (x1 - x0), cv.height / (y1 - y0)) }; }
let view = fitView();
const X = (x) => (x - view.cx) * view.s + cv.width / 2, Y = (y) => cv.height / 2 - (y - view.cy) * view.s;
const WX = (px) => (px - cv.width / 2) / view.s + view.cx, WY = (py) => (cv.height / 2 - py) / view.s + view.cy;
function line(pts, color, w, dash) {
  if (!pts.length) return;
  g.beginPath(); g.strokeStyle = color; g.lineWidth = w; g.setLineDash(dash || []);
  pts.forEach((p, i) => i ? g.lineTo(X(p[0]), Y(p[1])) : g.moveTo(X(p[0]), Y(p[1])));
  g.stroke(); g.setLineDash([]);
}
function circle(x, y, r, fill, stroke) {
  g.beginPath(); g.arc(X(x), Y(y), Math.max(r * view.s, 2), 0, 2 * Math.PI);
  if (fill) { g.fillStyle = fill; g.fill(); }
  if (stroke) { g.strokeStyle = stroke; g.lineWidth = 1.5; g.stroke(); }
}
// A round step (1, 2 or 5 times a power of ten) near `span` / `n`.
function niceStep(span, n) {
  const raw = span / n, p = Math.pow(10, Math.floor(Math.log10(raw)));
  return [1, 2, 5, 10].map(m => m * p).find(v => v >= raw) || 10 * p;
}
const fmt = (v, step) => (Math.abs(v) < 1e-9 ? 0 : v).toFixed(Math.max(0, -Math.floor(Math.log10(step) + 1e-9)));
// A faint metre grid with labelled ticks on the left and bottom edges.
function axes() {
  const step = niceStep(cv.width / view.s, 8);
  const [wx0, wx1, wy0, wy1] = [WX(0), WX(cv.width), WY(cv.height), WY(0)];
  g.strokeStyle = "#eee"; g.lineWidth = 1; g.beginPath();
  for (let x = Math.ceil(wx0 / step) * step; x <= wx1; x += step) { g.moveTo(Math.round(X(x)) + 0.5, 0); g.lineTo(Math.round(X(x)) + 0.5, cv.height); }
  for (let y = Math.ceil(wy0 / step) * step; y <= wy1; y += step) { g.moveTo(0, Math.round(Y(y)) + 0.5); g.lineTo(cv.width, Math.round(Y(y)) + 0.5); }
  g.stroke();
  g.fillStyle = "#888"; g.font = "10px sans-serif";
  for (let x = Math.ceil(wx0 / step) * step; x <= wx1; x += step) g.fillText(fmt(x, step), X(x) + 2, cv.height - 3);
  for (let y = Math.ceil(wy0 / step) * step; y <= wy1; y += step) g.fillText(fmt(y, step), 2, Y(y) - 2);
  g.fillText("x, y [m]", cv.width - 52, cv.height - 16);
}
// A scale bar in the top-right corner.
function scaleBar() {
  const len = niceStep(cv.width / view.s, 9), px = len * view.s, xr = cv.width - 14, yb = 18;
  g.strokeStyle = "#222"; g.lineWidth = 3; g.beginPath(); g.moveTo(xr - px, yb); g.lineTo(xr, yb); g.stroke();
  g.fillStyle = "#222"; g.font = "11px sans-serif"; g.fillText(fmt(len, len) + " m", xr - px, yb + 14);
}
// A closed polygon of world points (a car's outline, a lanelet).
function polygon(pts, fill, stroke) {
  if (!pts || !pts.length) return;
  g.beginPath(); pts.forEach((p, i) => i ? g.lineTo(X(p[0]), Y(p[1])) : g.moveTo(X(p[0]), Y(p[1]))); g.closePath();
  if (fill) { g.fillStyle = fill; g.fill(); }
  if (stroke) { g.strokeStyle = stroke; g.lineWidth = 1.5; g.stroke(); }
}
// Walls as one path: adjacent cells fill as one shape, with no seams between rows.
function walls() {
  const [wx0, wx1, wy0, wy1] = [WX(0), WX(cv.width), WY(cv.height), WY(0)];
  g.fillStyle = "#555"; g.beginPath();
  for (const w of D.walls) {
    if (w[0] > wx1 || w[0] + w[2] < wx0 || w[1] > wy1 || w[1] + w[3] < wy0) continue;
    g.rect(X(w[0]), Y(w[1] + w[3]), w[2] * view.s, w[3] * view.s);
  }
  g.fill();
}
function arrow(p, len, color) {
  const [x, y, th] = p, ex = x + len * Math.cos(th), ey = y + len * Math.sin(th);
  g.strokeStyle = color; g.fillStyle = color; g.lineWidth = 2; g.beginPath();
  g.moveTo(X(x), Y(y)); g.lineTo(X(ex), Y(ey)); g.stroke();
  const a = Math.atan2(Y(ey) - Y(y), X(ex) - X(x)), h = 7;
  g.beginPath(); g.moveTo(X(ex), Y(ey));
  g.lineTo(X(ex) - h * Math.cos(a - 0.45), Y(ey) - h * Math.sin(a - 0.45));
  g.lineTo(X(ex) - h * Math.cos(a + 0.45), Y(ey) - h * Math.sin(a + 0.45)); g.closePath(); g.fill();
}
function markers() {
  g.font = "11px sans-serif";
  if (D.start) {
    circle(D.start[0], D.start[1], 0.08, "#1a9641", null); arrow(D.start, 0.5, "#1a9641");
    g.fillStyle = "#0b5d1e"; g.fillText("start", X(D.start[0]) + 6, Y(D.start[1]) + 14);
  }
  if (D.goal) {
    circle(D.goal[0], D.goal[1], Math.max(D.tolerance || 0, 0.05), "rgba(215,25,28,0.08)", "#d7191c");
    arrow(D.goal, 0.5, "#d7191c");
    g.fillStyle = "#a50f15"; g.fillText("goal", X(D.goal[0]) + 6, Y(D.goal[1]) + 14);
  }
}
function draw(i) {
  const f = D.frames[i];
  if (f && f.pose && followBox.checked) { view.cx = f.pose[0]; view.cy = f.pose[1]; }
  g.fillStyle = "#fff"; g.fillRect(0, 0, cv.width, cv.height);
  axes();
  (D.road || []).forEach(p => polygon(p, "#e6e6e6", null));
  walls();
  line(D.path, "#bbb", 1.5);
  markers();
  scaleBar();
  if (!f) return;
  f.candidates.forEach(c => line(c, "#8c8c8c", 1.2, [5, 3]));
  line(f.band.map(q => [q[0], q[1]]), "#d7191c", 2.2);
  f.predictions.forEach(p => line(p, "#2b83ba", 1.2, [2, 3]));
  (f.obstacles || []).forEach((o, j) => {
    if (!o) return;
    if (f.outlines && f.outlines[j]) polygon(f.outlines[j], "rgba(43,131,186,0.55)", "#2b83ba");
    else {
      circle(o[0], o[1], D.safety + (D.radii[j] || 0), "rgba(43,131,186,0.12)", "#2b83ba");
      circle(o[0], o[1], D.radii[j] || 0.05, "#2b83ba", null);
    }
    if (D.labels && D.labels[j]) {
      g.fillStyle = "#1b4f72"; g.font = "11px sans-serif";
      g.fillText(D.labels[j], X(o[0]) + (D.radii[j] || 0.05) * view.s + 3, Y(o[1]) - 3);
    }
  });
  if (f.pose) {
    if (f.ego) polygon(f.ego, f.stop ? "#fdae61" : "#1a9641", "#0b5d1e");
    else circle(f.pose[0], f.pose[1], Math.max(D.radius, 0.1), f.stop ? "#fdae61" : "#1a9641", "#0b5d1e");
    g.beginPath(); g.strokeStyle = "#000"; g.lineWidth = 2;
    g.moveTo(X(f.pose[0]), Y(f.pose[1]));
    g.lineTo(X(f.pose[0] + 0.4 * Math.cos(f.pose[2])), Y(f.pose[1] + 0.4 * Math.sin(f.pose[2]))); g.stroke();
  }
  // What the Navigator is doing, on the canvas and below it.
  // The last frame also says how the run ended.
  const end = i === D.frames.length - 1 ? " · end: " + D.metrics.outcome + " (" + D.metrics.reason + ")" : "";
  const mode = ((D.modes || [])[f.m] || "") + end;
  const text = "t = " + f.t.toFixed(1) + " s · v = " + (f.v || 0).toFixed(2) + " m/s · " + mode;
  g.font = "bold 12px sans-serif"; const w = g.measureText(text).width;
  g.fillStyle = "rgba(255,255,255,0.85)"; g.fillRect(4, 4, w + 10, 20);
  g.fillStyle = f.stop ? "#b35806" : "#222"; g.fillText(text, 9, 18);
  tl.textContent = "t = " + f.t.toFixed(1) + " s" + (f.stop ? " (safe stop)" : "");
  modeLine.textContent = "Navigator: " + mode;
}
const redraw = () => draw(+slider.value);
slider.addEventListener("input", redraw);
// Zoom about the cursor with the wheel, pan by dragging; fit shows the whole run again.
cv.addEventListener("wheel", e => {
  e.preventDefault();
  const r = cv.getBoundingClientRect(), mx = e.clientX - r.left, my = e.clientY - r.top;
  const wx = WX(mx), wy = WY(my);
  view.s = Math.min(2000, Math.max(0.5, view.s * Math.exp(-e.deltaY * 0.0015)));
  view.cx = wx - (mx - cv.width / 2) / view.s; view.cy = wy + (my - cv.height / 2) / view.s;
  redraw();
}, { passive: false });
let drag = null;
cv.addEventListener("mousedown", e => { drag = [e.clientX, e.clientY]; cv.style.cursor = "grabbing"; });
window.addEventListener("mouseup", () => { drag = null; cv.style.cursor = "grab"; });
window.addEventListener("mousemove", e => {
  if (!drag) return;
  view.cx -= (e.clientX - drag[0]) / view.s; view.cy += (e.clientY - drag[1]) / view.s;
  drag = [e.clientX, e.clientY]; followBox.checked = false; redraw();
});
document.getElementById("fit").addEventListener("click", () => { view = fitView(); followBox.checked = false; redraw(); });
followBox.addEventListener("change", redraw);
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
  const pixel = (px, py) => { const d = g.getImageData(Math.round(px), Math.round(py), 1, 1).data; return [d[0], d[1], d[2]]; };
  for (const i of [0, Math.floor(D.frames.length / 2), D.frames.length - 1]) {
    if (i < 0) continue;
    slider.value = i; slider.dispatchEvent(new Event("input"));
    const f = D.frames[i];
    // Inside the footprint, behind its centre (the heading line points forward).
    const r = 0.6 * Math.max(D.radius, 0.1);
    const px = f && f.pose ? pixel(X(f.pose[0] - r * Math.cos(f.pose[2])), Y(f.pose[1] - r * Math.sin(f.pose[2]))) : [0, 0, 0];
    out.steps.push({ i, slider: +slider.value, label: tl.textContent, mode: modeLine.textContent, vehicle_rgb: px });
  }
  // The goal ring is drawn in red where the goal is.
  const gr = Math.max(D.tolerance || 0, 0.05);
  out.goal_ring_rgb = D.goal ? pixel(X(D.goal[0] + gr), Y(D.goal[1])) : null;
  // The controls: Space plays and pauses; play at the end starts from the beginning.
  const space = () => document.dispatchEvent(new KeyboardEvent("keydown", { code: "Space", bubbles: true }));
  space(); const plays = playBtn.textContent === "pause";
  space(); const pauses = playBtn.textContent === "play";
  slider.value = slider.max; playBtn.click();
  const restarts = +slider.value === 0 && playBtn.textContent === "pause";
  stop();
  // The wheel zooms in about the cursor, a drag pans, follow centres the robot, fit restores.
  const s0 = view.s, r = cv.getBoundingClientRect();
  // Whole pixels: a mouse event's position is rounded.
  const mx = Math.round(r.left + cv.width / 3), my = Math.round(r.top + cv.height / 3);
  const px = mx - r.left, py = my - r.top, under = [WX(px), WY(py)];
  cv.dispatchEvent(new WheelEvent("wheel", { deltaY: -300, clientX: mx, clientY: my, bubbles: true, cancelable: true }));
  const zooms = view.s > s0 * 1.2 && Math.hypot(WX(px) - under[0], WY(py) - under[1]) < 1e-6;
  const c0 = [view.cx, view.cy];
  cv.dispatchEvent(new MouseEvent("mousedown", { clientX: mx, clientY: my, bubbles: true }));
  window.dispatchEvent(new MouseEvent("mousemove", { clientX: mx + 40, clientY: my, bubbles: true }));
  window.dispatchEvent(new MouseEvent("mouseup", { bubbles: true }));
  const pans = Math.abs(view.cx - (c0[0] - 40 / view.s)) < 1e-6 && view.cy === c0[1];
  slider.value = Math.floor(D.frames.length / 2); followBox.checked = true; followBox.dispatchEvent(new Event("change"));
  const fm = D.frames[+slider.value];
  const follows = !fm || !fm.pose || (view.cx === fm.pose[0] && view.cy === fm.pose[1]);
  document.getElementById("fit").click();
  const fits = Math.abs(view.s - s0) < 1e-9 && !followBox.checked;
  out.controls = { space_plays: plays, space_pauses: pauses, restarts_at_end: restarts, speeds: speed.options.length, zooms, pans, follows, fits };
  document.getElementById("selftest").textContent = JSON.stringify(out);
}
</script></body></html>
"##;
