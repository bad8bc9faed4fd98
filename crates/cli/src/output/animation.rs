//! `animation.html`: a self-contained page (inline script and style, no network) that plays
//! the gait as a stick figure in 3D perspective on a `<canvas>`: links from every body to
//! its parent (`GaitResult::body_parents`), coloured by side, with its shadow, the
//! footprints with their sole polygons, the CoM and ZMP traces, play/pause, a time slider,
//! a speed selector and an orbiting camera (drag to orbit, wheel to zoom).
//!
//! The data are embedded as compact JSON: at most [`frame_budget`] frames (samples taken at
//! a uniform stride, the last one always kept: at most [`MAX_FRAMES`], [`MAX_FRAME_RATE`]
//! per second of motion, [`MAX_BODY_POSITIONS`] body positions), every coordinate rounded to
//! 4 decimals (0.1 mm), non-finite values written `null`. Twelve steps of 0.5 s at 1 ms
//! (6012 samples, ROMEO's 32 bodies: 721 frames) make a page of about 0.5 MB, and no sample
//! count makes it much larger.
//!
//! A walk (standing to standing) is shown with its phases: in double support both feet are
//! stance feet (highlighted, drawn to their ankles) and the page says "double support"; the
//! footprints are both feet's of every phase, each highlighted while it is on the ground;
//! each foot's CoP is a dot in its colour; a strip at the bottom of the view shows the phases
//! (double supports grey, single supports in the stance foot's colour) and the time.
//!
//! The page can be opened at a given time, paused: `animation.html#t=1.25`. Once it has
//! drawn its first frame it sets `data-status="ok ..."` on `<body>` (or `"error: ..."`,
//! shown on the page too), which the rendering test reads.

use super::feet::{cop_world, phase_kind_name, phase_stance_name, walk_footprints};
use super::{OutputError, write_text};
use egait_gait::{GaitResult, Stance, Support};
use std::fmt::Write;
use std::path::Path;

use egait_gait::Side;

/// The largest number of frames embedded in the page.
pub const MAX_FRAMES: usize = 2000;

/// The most frames per second of motion: the page interpolates between frames, so more
/// would only grow the file.
pub const MAX_FRAME_RATE: f64 = 120.0;

/// The most body positions embedded (frames x bodies): a robot with many bodies gets fewer
/// frames, so the page stays near a megabyte or two.
pub const MAX_BODY_POSITIONS: usize = 64_000;

/// How many frames the page of `result` embeds at most: [`MAX_FRAMES`], at most
/// [`MAX_FRAME_RATE`] per second of motion and [`MAX_BODY_POSITIONS`] body positions in
/// all, never fewer than 2 (the two ends).
pub fn frame_budget(result: &GaitResult) -> usize {
    let t = |s: Option<&egait_gait::Sample>| s.map_or(0.0, |s| s.t);
    let duration = t(result.samples.last()) - t(result.samples.first());
    let by_rate = if duration.is_finite() && duration >= 0.0 {
        (duration * MAX_FRAME_RATE).ceil().min(MAX_FRAMES as f64) as usize + 1
    } else {
        MAX_FRAMES
    };
    let by_bodies = MAX_BODY_POSITIONS / result.body_parents.len().max(1);
    MAX_FRAMES.min(by_rate).min(by_bodies).max(2)
}

/// Writes `animation.html` at `path`.
pub fn write_animation(result: &GaitResult, spec_name: &str, path: &Path) -> Result<(), OutputError> {
    let nb = result.body_parents.len();
    if let Some((k, s)) = result.samples.iter().enumerate().find(|(_, s)| s.body_positions.len() != nb) {
        return Err(OutputError::Inconsistent {
            path: path.to_owned(),
            message: format!(
                "sample {k} (t = {}) has {} body positions, expected {nb} (one per body of `body_parents`)",
                s.t,
                s.body_positions.len()
            ),
        });
    }
    if result.body_names.len() != nb {
        return Err(OutputError::Inconsistent {
            path: path.to_owned(),
            message: format!("{} body names for {nb} bodies in `body_parents`", result.body_names.len()),
        });
    }
    write_text(path, &animation_html(result, spec_name))
}

/// The sample indices shown as frames: a uniform stride, first and last included.
pub fn frame_indices(n_samples: usize, max_frames: usize) -> Vec<usize> {
    if n_samples == 0 {
        return Vec::new();
    }
    let stride = (n_samples - 1).div_ceil(max_frames.max(2) - 1).max(1);
    let mut idx: Vec<usize> = (0..n_samples).step_by(stride).collect();
    if *idx.last().unwrap() != n_samples - 1 {
        idx.push(n_samples - 1);
    }
    idx
}

/// The most footprints embedded in the page.
pub const MAX_FOOTPRINTS: usize = 1000;

/// The footprints the page shows: those of the steps its frames are in, and of the step
/// after each (where the swing foot lands); at most [`MAX_FOOTPRINTS`], evenly thinned (a
/// walk of thousands of steps would otherwise grow the page and the drawing of each frame).
pub fn shown_footprints<'a>(r: &'a GaitResult, frames: &[usize]) -> Vec<&'a egait_gait::Footprint> {
    let mut steps: Vec<usize> =
        frames.iter().flat_map(|&k| [r.samples[k].step, r.samples[k].step + 1]).collect();
    steps.sort_unstable();
    steps.dedup();
    let kept: Vec<&egait_gait::Footprint> =
        r.footprints.iter().filter(|f| steps.binary_search(&f.step).is_ok()).collect();
    let stride = kept.len().div_ceil(MAX_FOOTPRINTS).max(1);
    kept.into_iter().step_by(stride).collect()
}

/// The whole page.
pub fn animation_html(result: &GaitResult, spec_name: &str) -> String {
    let data = data_json(result, spec_name);
    let title = format!("{spec_name} — {} walking (egait)", result.robot);
    TEMPLATE.replace("__TITLE__", &html_escape(&title)).replace("__DATA__", &data)
}

/// A number rounded to 4 decimals, shortest form; `null` if not finite.
fn num(out: &mut String, x: f64) {
    if !x.is_finite() {
        out.push_str("null");
        return;
    }
    let r = (x * 1e4).round() / 1e4;
    if r == 0.0 {
        out.push('0');
    } else {
        let _ = write!(out, "{r}");
    }
}

fn nums(out: &mut String, xs: impl IntoIterator<Item = f64>) {
    out.push('[');
    for (i, x) in xs.into_iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        num(out, x);
    }
    out.push(']');
}

/// A JSON string that is also safe inside `<script>` (no `<`, `>` or `&`).
fn string(out: &mut String, s: &str) {
    let json = serde_json::to_string(s).unwrap_or_else(|_| "\"\"".to_owned());
    out.push_str(&json.replace('<', "\\u003c").replace('>', "\\u003e").replace('&', "\\u0026"));
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn data_json(r: &GaitResult, spec_name: &str) -> String {
    let frames = frame_indices(r.samples.len(), frame_budget(r));
    let nb = r.body_parents.len();
    let mut o = String::with_capacity(frames.len() * (nb * 3 + 8) * 8 + 4096);
    o.push_str("{\"spec\":");
    string(&mut o, spec_name);
    o.push_str(",\"robot\":");
    string(&mut o, &r.robot);
    o.push_str(",\"model\":");
    string(&mut o, r.model.name());
    o.push_str(",\"phase\":");
    string(&mut o, r.phase.name());
    let _ = write!(o, ",\"steps\":{},\"samples\":{}", r.steps, r.samples.len());
    o.push_str(",\"converged\":");
    let converged =
        r.periodic.as_ref().map_or_else(|| r.walk.as_ref().is_some_and(|w| w.converged), |p| p.converged);
    o.push_str(if converged { "true" } else { "false" });
    o.push_str(",\"method\":");
    let method = r
        .periodic
        .as_ref()
        .map_or_else(|| "walk from standing to standing".to_owned(), |p| p.method_description());
    string(&mut o, &method);
    o.push_str(",\"zmp_max_error\":");
    let e = r.feasibility.zmp_max_error;
    if e.is_finite() {
        let _ = write!(o, "{e:e}");
    } else {
        o.push_str("null");
    }
    o.push_str(",\"names\":[");
    for (i, n) in r.body_names.iter().enumerate() {
        if i > 0 {
            o.push(',');
        }
        string(&mut o, n);
    }
    o.push_str("],\"parents\":[");
    for (i, &p) in r.body_parents.iter().enumerate() {
        if i > 0 {
            o.push(',');
        }
        if p < nb {
            let _ = write!(o, "{p}");
        } else {
            o.push_str("-1");
        }
    }
    o.push_str("],\"side\":\"");
    for side in &r.body_sides {
        o.push(match side {
            Side::Left => 'L',
            Side::Right => 'R',
            Side::Centre => 'C',
        });
    }
    o.push_str("\",\"t\":");
    let s = |k: usize| &r.samples[k];
    nums(&mut o, frames.iter().map(|&k| s(k).t));
    o.push_str(",\"step\":[");
    for (i, &k) in frames.iter().enumerate() {
        if i > 0 {
            o.push(',');
        }
        let _ = write!(o, "{}", s(k).step);
    }
    o.push_str("],\"stance\":\"");
    for &k in &frames {
        o.push(if s(k).stance == egait_gait::Stance::Left { 'L' } else { 'R' });
    }
    o.push_str("\",\"support\":\"");
    for &k in &frames {
        o.push(if s(k).support == Support::Double { 'D' } else { 'S' });
    }
    o.push_str("\",\"bodies\":");
    nums(&mut o, frames.iter().flat_map(|&k| s(k).body_positions.iter().flatten().copied()));
    o.push_str(",\"com\":");
    nums(&mut o, frames.iter().flat_map(|&k| s(k).com));
    o.push_str(",\"zmp\":");
    nums(&mut o, frames.iter().flat_map(|&k| s(k).zmp));
    o.push_str(",\"zmp_des\":");
    nums(&mut o, frames.iter().flat_map(|&k| s(k).zmp_desired));
    match &r.walk {
        Some(_) => walk_json(&mut o, r, &frames),
        None => periodic_feet_json(&mut o, r, &frames),
    }
    o.push('}');
    o
}

/// The footprints of a periodic gait: `"feet": [{"step", "stance", "sole", "poly"}, ...]`,
/// and `"walk": null`.
fn periodic_feet_json(o: &mut String, r: &GaitResult, frames: &[usize]) {
    o.push_str(",\"walk\":null,\"feet\":[");
    for (i, f) in shown_footprints(r, frames).into_iter().enumerate() {
        if i > 0 {
            o.push(',');
        }
        let _ = write!(o, "{{\"step\":{},\"stance\":\"{}\",\"sole\":", f.step, f.stance.name());
        nums(o, [f.sole.x, f.sole.y, f.sole.yaw]);
        o.push_str(",\"poly\":");
        nums(o, f.polygon.iter().flatten().copied());
        o.push('}');
    }
    o.push(']');
}

/// A walk's phases, footprints and each foot's CoP per frame:
/// `"walk": {"phases": [{"kind", "stance", "t0", "t1"}, ...]}`, `"feet": [{"n", "stance",
/// "sole", "poly", "on", "off"}, ...]` (every place a foot stood, numbered in order, on the
/// ground from `on` to `off`; at most [`MAX_FOOTPRINTS`], evenly thinned), `"cop_left"`,
/// `"cop_right"` (x, y per frame, `null` when the foot carries no load).
fn walk_json(o: &mut String, r: &GaitResult, frames: &[usize]) {
    let Some(walk) = &r.walk else { return };
    o.push_str(",\"walk\":{\"phases\":[");
    for (i, p) in walk.phases.iter().enumerate() {
        if i > 0 {
            o.push(',');
        }
        let _ = write!(
            o,
            "{{\"kind\":\"{}\",\"stance\":\"{}\",\"t0\":",
            phase_kind_name(p.support),
            phase_stance_name(p.support)
        );
        num(o, p.t0);
        o.push_str(",\"t1\":");
        num(o, p.t1);
        o.push('}');
    }
    o.push_str("]},\"feet\":[");
    let all = walk_footprints(r, walk);
    let stride = all.len().div_ceil(MAX_FOOTPRINTS).max(1);
    for (i, (n, f)) in all.iter().enumerate().step_by(stride).enumerate() {
        if i > 0 {
            o.push(',');
        }
        let _ = write!(o, "{{\"n\":{n},\"stance\":\"{}\",\"sole\":", f.foot.name());
        nums(o, [f.sole.x, f.sole.y, f.sole.yaw]);
        o.push_str(",\"poly\":");
        nums(o, f.polygon.iter().flatten().copied());
        o.push_str(",\"on\":");
        num(o, f.t_on);
        o.push_str(",\"off\":");
        num(o, f.t_off);
        o.push('}');
    }
    o.push(']');
    for (key, foot) in [("cop_left", Stance::Left), ("cop_right", Stance::Right)] {
        let _ = write!(o, ",\"{key}\":");
        let nan = [f64::NAN; 2];
        nums(o, frames.iter().flat_map(|&k| cop_world(&r.samples[k], foot).unwrap_or(nan)));
    }
}

const TEMPLATE: &str = r##"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>__TITLE__</title>
<style>
  html, body { margin: 0; height: 100%; background: #eef2f6; color: #1d2733;
    font: 14px/1.35 system-ui, -apple-system, "Segoe UI", Roboto, Helvetica, Arial, sans-serif; }
  body { display: flex; flex-direction: column; overflow: hidden; }
  #view { position: relative; flex: 1; min-height: 0; }
  #c { position: absolute; inset: 0; width: 100%; height: 100%; cursor: grab; touch-action: none; }
  #c.dragging { cursor: grabbing; }
  .panel { position: absolute; background: rgba(255,255,255,0.86); border: 1px solid #c9d3de;
    border-radius: 6px; padding: 6px 10px; pointer-events: none; }
  #hud { left: 10px; top: 10px; }
  #hud h1 { font-size: 15px; margin: 0 0 2px 0; }
  #hud .now { font-variant-numeric: tabular-nums; }
  #legend { right: 10px; top: 10px; }
  #legend div { white-space: nowrap; }
  .sw { display: inline-block; width: 18px; height: 0; border-top: 3px solid; vertical-align: middle;
    margin-right: 6px; }
  .dot { display: inline-block; width: 9px; height: 9px; border-radius: 50%; vertical-align: middle;
    margin: 0 10px 0 4px; }
  .box { display: inline-block; width: 14px; height: 9px; vertical-align: middle; margin: 0 6px 0 2px;
    border: 1px solid; }
  #help { left: 10px; bottom: 10px; font-size: 12px; color: #4a5868; }
  #error { display: none; left: 50%; top: 40%; transform: translate(-50%, -50%); background: #fde8e8;
    border-color: #d33; color: #900; font-weight: 600; pointer-events: auto; }
  #bar { display: flex; align-items: center; gap: 12px; padding: 8px 12px; background: #fff;
    border-top: 1px solid #c9d3de; }
  #bar button { font: inherit; min-width: 84px; padding: 4px 10px; border: 1px solid #8a99ab;
    border-radius: 5px; background: #f5f8fb; cursor: pointer; }
  #bar button:hover { background: #e6edf5; }
  #slider { flex: 1; min-width: 120px; }
  #time { font-variant-numeric: tabular-nums; min-width: 150px; }
  #bar label { white-space: nowrap; }
  select { font: inherit; }
</style>
</head>
<body data-status="loading">
<div id="view">
  <canvas id="c"></canvas>
  <div id="hud" class="panel"><h1 id="title"></h1><div id="info"></div><div class="now" id="now"></div></div>
  <div id="legend" class="panel">
    <div><span class="sw" style="border-color:#2f6fdf"></span>left side
      <span class="sw" style="border-color:#e0503a; margin-left:8px"></span>right side</div>
    <div><span class="sw" style="border-color:#1f77b4"></span>CoM path
      <span class="dot" style="background:#ff9f1c"></span>CoM</div>
    <div><span class="sw" style="border-color:#d62728"></span>ZMP (complete model)</div>
    <div><span class="sw" style="border-color:#2ca02c"></span>ZMP desired</div>
    <div><span class="box" style="background:rgba(47,111,223,0.25); border-color:#2f6fdf"></span>left footprint
      <span class="box" style="background:rgba(224,80,58,0.25); border-color:#e0503a"></span>right</div>
    <div id="legend-walk" style="display:none"><span class="box" style="background:#143c96; border-color:#143c96"></span>left foot CoP
      <span class="box" style="background:#c46e00; border-color:#c46e00"></span>right</div>
  </div>
  <div id="help" class="panel">drag: orbit &middot; wheel: zoom &middot; space: play/pause &middot; &larr; &rarr;: step a frame</div>
  <div id="error" class="panel"></div>
</div>
<div id="bar">
  <button id="play" type="button">Pause</button>
  <input id="slider" type="range" min="0" max="10000" value="0" step="1" aria-label="time">
  <span id="time"></span>
  <label>speed <select id="speed">
    <option value="0.1">0.1&times;</option><option value="0.25">0.25&times;</option>
    <option value="0.5">0.5&times;</option><option value="1" selected>1&times;</option>
    <option value="2">2&times;</option></select></label>
  <label><input id="follow" type="checkbox" checked> follow</label>
  <button id="reset" type="button">Reset view</button>
</div>
<script type="application/json" id="gait-data">__DATA__</script>
<script>
"use strict";
(function () {
function fail(msg) {
  const e = document.getElementById("error");
  e.style.display = "block";
  e.textContent = "animation error: " + msg;
  document.body.setAttribute("data-status", "error: " + msg);
}
window.addEventListener("error", function (ev) { fail(ev.message); });
try {
const D = JSON.parse(document.getElementById("gait-data").textContent);
const NB = D.parents.length, NF = D.t.length;
if (NF === 0) throw new Error("no samples");
const num = function (x) { return x === null ? NaN : x; };
const T0 = D.t[0], T1 = D.t[NF - 1];
const SIDE_COLOR = { L: "#2f6fdf", R: "#e0503a", C: "#56606c" };
const canvas = document.getElementById("c"), ctx = canvas.getContext("2d");

// Scene extent, from the footprints and the CoM path.
let xmin = Infinity, xmax = -Infinity, ymin = Infinity, ymax = -Infinity;
function grow(x, y) { if (isFinite(x) && isFinite(y)) { xmin = Math.min(xmin, x); xmax = Math.max(xmax, x);
  ymin = Math.min(ymin, y); ymax = Math.max(ymax, y); } }
for (const f of D.feet) for (let i = 0; i < f.poly.length; i += 2) grow(num(f.poly[i]), num(f.poly[i + 1]));
for (let k = 0; k < NF; k++) grow(num(D.com[3 * k]), num(D.com[3 * k + 1]));
if (!isFinite(xmin)) { xmin = -0.5; xmax = 0.5; ymin = -0.5; ymax = 0.5; }
const G = 0.1, gx0 = Math.floor((xmin - 0.6) / G) * G, gx1 = Math.ceil((xmax + 0.6) / G) * G,
      gy0 = Math.floor((ymin - 0.6) / G) * G, gy1 = Math.ceil((ymax + 0.6) / G) * G;

// Camera: orbit about a target, perspective projection.
const VIEW0 = { az: -0.95, el: 0.28, dist: 2.6 };
const TZ = 0.55;
let view = Object.assign({}, VIEW0), target = [0, 0, TZ];
let cam = null, W = 1, H = 1, focal = 1;
function setCamera() {
  const ce = Math.cos(view.el), se = Math.sin(view.el), ca = Math.cos(view.az), sa = Math.sin(view.az);
  const eye = [target[0] + view.dist * ce * ca, target[1] + view.dist * ce * sa, target[2] + view.dist * se];
  const f = [-ce * ca, -ce * sa, -se];
  const rn = Math.hypot(f[1], f[0]) || 1;
  const r = [f[1] / rn, -f[0] / rn, 0];
  const u = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]];
  cam = { eye: eye, f: f, r: r, u: u };
  focal = 1.05 * Math.min(H, 1.2 * W);
}
function project(x, y, z) {
  const dx = x - cam.eye[0], dy = y - cam.eye[1], dz = z - cam.eye[2];
  const d = dx * cam.f[0] + dy * cam.f[1] + dz * cam.f[2];
  if (!(d > 0.05)) return null;
  const px = dx * cam.r[0] + dy * cam.r[1] + dz * cam.r[2];
  const py = dx * cam.u[0] + dy * cam.u[1] + dz * cam.u[2];
  return [W / 2 + focal * px / d, H * 0.55 - focal * py / d, d];
}
function resize() {
  const dpr = window.devicePixelRatio || 1, rect = canvas.getBoundingClientRect();
  W = Math.max(1, rect.width); H = Math.max(1, rect.height);
  canvas.width = Math.round(W * dpr); canvas.height = Math.round(H * dpr);
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
}

// The state at time tau: frame index and interpolation weight.
function locate(tau) {
  let lo = 0, hi = NF - 1;
  if (tau <= D.t[0]) return [0, 0];
  if (tau >= D.t[hi]) return [hi, 0];
  while (hi - lo > 1) { const m = (lo + hi) >> 1; if (D.t[m] <= tau) lo = m; else hi = m; }
  const span = D.t[hi] - D.t[lo];
  return [lo, span > 0 ? (tau - D.t[lo]) / span : 0];
}
function lerp(arr, dim, k, a, c) {
  const p = num(arr[dim * k + c]);
  if (a === 0 || k + 1 >= NF) return p;
  return p + a * (num(arr[dim * (k + 1) + c]) - p);
}
function bodyAt(k, a, b, c) {
  const i = (k * NB + b) * 3 + c, p = num(D.bodies[i]);
  if (a === 0 || k + 1 >= NF) return p;
  return p + a * (num(D.bodies[i + NB * 3]) - p);
}

function line(p, q, color, width) {
  if (!p || !q) return;
  ctx.strokeStyle = color; ctx.lineWidth = width;
  ctx.beginPath(); ctx.moveTo(p[0], p[1]); ctx.lineTo(q[0], q[1]); ctx.stroke();
}
function polyline(pts, color, width, dash) {
  ctx.strokeStyle = color; ctx.lineWidth = width; ctx.setLineDash(dash || []);
  ctx.beginPath();
  let pen = false;
  for (const p of pts) {
    if (!p) { pen = false; continue; }
    if (pen) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]);
    pen = true;
  }
  ctx.stroke(); ctx.setLineDash([]);
}
// A ground trace (dim 2) or a 3D trace (dim 3) from frame k0 to k1, broken at step changes.
function trace(arr, dim, k0, k1, breakAtSteps) {
  const pts = [];
  for (let k = k0; k <= k1; k++) {
    if (breakAtSteps && k > k0 && D.step[k] !== D.step[k - 1]) pts.push(null);
    const z = dim === 3 ? num(arr[3 * k + 2]) : 0.002;
    pts.push(project(num(arr[dim * k]), num(arr[dim * k + 1]), z));
  }
  return pts;
}

// Whether footprint f is under a stance foot at time tau: for a walk while it stands on
// the ground (both feet in double support), for a periodic gait the current step's.
function standing(f, tau, stepNow) {
  if (!D.walk) return f.step === stepNow;
  return tau >= num(f.on) - 1e-9 && tau <= num(f.off) + 1e-9;
}
// The index of the walk's phase at tau (the later one at a boundary).
function phaseAt(tau) {
  const ph = D.walk.phases;
  let i = 0;
  while (i + 1 < ph.length && tau >= num(ph[i + 1].t0)) i++;
  return i;
}
const COP_COLOR = { left: "#143c96", right: "#c46e00" };
const PHASE_COLOR = { both: "#8c96a8", left: "#2f6fdf", right: "#e0503a" };
// The walk's phases along the bottom of the view (above the help line): double supports grey, single supports in
// the stance foot's colour, the current time a dark tick.
function drawPhaseStrip(tau) {
  const x0 = 0.1 * W, x1 = 0.9 * W, y = H - 50, h = 8, span = T1 > T0 ? T1 - T0 : 1;
  const at = function (t) { return x0 + (x1 - x0) * (num(t) - T0) / span; };
  ctx.fillStyle = "#ffffff"; ctx.fillRect(x0 - 1, y - 1, x1 - x0 + 2, h + 2);
  for (const p of D.walk.phases) {
    ctx.fillStyle = PHASE_COLOR[p.stance] || "#8c96a8";
    ctx.fillRect(at(p.t0), y, Math.max(1, at(p.t1) - at(p.t0)), h);
  }
  ctx.fillStyle = "#1d2733"; ctx.fillRect(at(tau) - 1, y - 4, 3, h + 8);
  ctx.font = "11px system-ui, sans-serif"; ctx.textBaseline = "bottom"; ctx.textAlign = "left";
  ctx.fillText("phases (grey: double support)", x0, y - 3);
}

function draw(tau) {
  const [k, a] = locate(tau);
  const comX = lerp(D.com, 3, k, a, 0), comY = lerp(D.com, 3, k, a, 1), comZ = lerp(D.com, 3, k, a, 2);
  if (follow.checked && isFinite(comX) && isFinite(comY)) target = [comX, comY, TZ];
  setCamera();
  ctx.fillStyle = "#eef2f6"; ctx.fillRect(0, 0, W, H);

  // Ground grid: 10 cm, every 50 cm darker.
  for (let gx = gx0; gx <= gx1 + 1e-9; gx += G) {
    const major = Math.abs(gx / 0.5 - Math.round(gx / 0.5)) < 1e-6;
    const pts = []; for (let gy = gy0; gy <= gy1 + 1e-9; gy += G) pts.push(project(gx, gy, 0));
    polyline(pts, major ? "#b5c1ce" : "#d5dde6", major ? 1.2 : 0.8);
  }
  for (let gy = gy0; gy <= gy1 + 1e-9; gy += G) {
    const major = Math.abs(gy / 0.5 - Math.round(gy / 0.5)) < 1e-6;
    const pts = []; for (let gx = gx0; gx <= gx1 + 1e-9; gx += G) pts.push(project(gx, gy, 0));
    polyline(pts, major ? "#b5c1ce" : "#d5dde6", major ? 1.2 : 0.8);
  }
  // World axes at the origin.
  const o = project(0, 0, 0);
  line(o, project(0.2, 0, 0), "#d62728", 2); line(o, project(0, 0.2, 0), "#2ca02c", 2);
  line(o, project(0, 0, 0.2), "#1f77b4", 2);

  // Footprints: the current stance sole stronger.
  const stepNow = D.step[k];
  for (const f of D.feet) {
    const pts = [];
    for (let i = 0; i < f.poly.length; i += 2) pts.push(project(num(f.poly[i]), num(f.poly[i + 1]), 0.001));
    if (pts.some(function (p) { return !p; }) || pts.length < 3) continue;
    const left = f.stance === "left", cur = standing(f, tau, stepNow);
    ctx.beginPath(); ctx.moveTo(pts[0][0], pts[0][1]);
    for (const p of pts.slice(1)) ctx.lineTo(p[0], p[1]);
    ctx.closePath();
    ctx.fillStyle = left ? (cur ? "rgba(47,111,223,0.45)" : "rgba(47,111,223,0.16)")
                         : (cur ? "rgba(224,80,58,0.45)" : "rgba(224,80,58,0.16)");
    ctx.fill();
    ctx.strokeStyle = left ? "#2f6fdf" : "#e0503a"; ctx.lineWidth = cur ? 2 : 1; ctx.stroke();
  }

  // The stance feet (both in double support): from the body nearest each sole origin (the
  // ankle) to the sole's corners.
  const stanceFeet = [];
  for (const foot of D.feet) {
    if (!standing(foot, tau, stepNow)) continue;
    let ankle = -1, best = Infinity;
    for (let b = 0; b < NB; b++) {
      const d = Math.hypot(bodyAt(k, a, b, 0) - num(foot.sole[0]), bodyAt(k, a, b, 1) - num(foot.sole[1]), bodyAt(k, a, b, 2));
      if (d < best) { best = d; ankle = b; }
    }
    stanceFeet.push({ foot: foot, ankle: ankle, best: best });
    if (!D.walk) break;
  }

  // Traces: all of it faint, the past strong.
  polyline(trace(D.zmp_des, 2, 0, NF - 1, true), "rgba(44,160,44,0.35)", 3);
  polyline(trace(D.zmp, 2, 0, NF - 1, true), "rgba(214,39,40,0.25)", 1.5);
  polyline(trace(D.zmp, 2, 0, k, true), "#d62728", 2);
  const comGround = []; for (let j = 0; j <= k; j++) comGround.push(project(num(D.com[3 * j]), num(D.com[3 * j + 1]), 0.001));
  polyline(comGround, "rgba(31,119,180,0.45)", 1.2, [5, 4]);

  // Shadow of the robot on the ground.
  ctx.lineCap = "round";
  for (let b = 0; b < NB; b++) {
    const p = D.parents[b]; if (p < 0) continue;
    line(project(bodyAt(k, a, b, 0), bodyAt(k, a, b, 1), 0.001), project(bodyAt(k, a, p, 0), bodyAt(k, a, p, 1), 0.001),
         "rgba(60,70,85,0.16)", 5);
  }
  polyline(trace(D.com, 3, 0, NF - 1, false), "rgba(31,119,180,0.25)", 1.5);
  polyline(trace(D.com, 3, 0, k, false), "#1f77b4", 2.2);

  // The robot: links far to near.
  const P = new Array(NB);
  for (let b = 0; b < NB; b++) P[b] = project(bodyAt(k, a, b, 0), bodyAt(k, a, b, 1), bodyAt(k, a, b, 2));
  const links = [];
  for (let b = 0; b < NB; b++) {
    const p = D.parents[b];
    if (p >= 0 && P[b] && P[p]) links.push([b, p, (P[b][2] + P[p][2]) / 2]);
  }
  links.sort(function (x, y) { return y[2] - x[2]; });
  for (const [b, p, d] of links) {
    const side = D.side[b] !== "C" ? D.side[b] : D.side[p];
    const w = Math.max(2, Math.min(14, 0.028 * focal / d));
    line(P[b], P[p], "#28313b", w + 2);
    line(P[b], P[p], SIDE_COLOR[side], w);
  }
  for (const sf of stanceFeet) {
    const foot = sf.foot, ankle = sf.ankle;
    if (!(ankle >= 0 && sf.best < 0.25 && P[ankle])) continue;
    const col = SIDE_COLOR[foot.stance === "left" ? "L" : "R"];
    for (let i = 0; i < foot.poly.length; i += 2) {
      line(P[ankle], project(num(foot.poly[i]), num(foot.poly[i + 1]), 0.001), col, 2.5);
    }
  }
  for (let b = 0; b < NB; b++) {
    if (!P[b]) continue;
    const head = /head/i.test(D.names[b]) && !D.parents.includes(b);
    const r = head ? Math.max(4, 0.07 * focal / P[b][2]) : Math.max(2, 0.012 * focal / P[b][2]);
    ctx.beginPath(); ctx.arc(P[b][0], P[b][1], r, 0, 2 * Math.PI);
    ctx.fillStyle = head ? "rgba(230,235,242,0.95)" : "#f4f6f8"; ctx.fill();
    ctx.strokeStyle = "#28313b"; ctx.lineWidth = 1.2; ctx.stroke();
  }

  // CoM ball with its plumb line, ZMP dots.
  const c = project(comX, comY, comZ), c0 = project(comX, comY, 0);
  if (c && c0) {
    ctx.setLineDash([4, 4]); line(c, c0, "#ff9f1c", 1.5); ctx.setLineDash([]);
    ctx.beginPath(); ctx.arc(c[0], c[1], Math.max(4, 0.025 * focal / c[2]), 0, 2 * Math.PI);
    ctx.fillStyle = "#ff9f1c"; ctx.fill(); ctx.strokeStyle = "#7a4a00"; ctx.lineWidth = 1.5; ctx.stroke();
  }
  const zd = project(lerp(D.zmp_des, 2, k, a, 0), lerp(D.zmp_des, 2, k, a, 1), 0.002);
  if (zd) { ctx.beginPath(); ctx.arc(zd[0], zd[1], 7, 0, 2 * Math.PI); ctx.strokeStyle = "#2ca02c"; ctx.lineWidth = 2.5; ctx.stroke(); }
  const z = project(lerp(D.zmp, 2, k, a, 0), lerp(D.zmp, 2, k, a, 1), 0.002);
  if (z) { ctx.beginPath(); ctx.arc(z[0], z[1], 4, 0, 2 * Math.PI); ctx.fillStyle = "#d62728"; ctx.fill(); }
  // Each foot's CoP (a walk): a square in the foot's colour.
  if (D.walk) for (const [arr, col] of [[D.cop_left, COP_COLOR.left], [D.cop_right, COP_COLOR.right]]) {
    const p = project(lerp(arr, 2, k, a, 0), lerp(arr, 2, k, a, 1), 0.002);
    if (!p || !isFinite(p[0]) || !isFinite(p[1])) continue;
    ctx.fillStyle = col; ctx.fillRect(p[0] - 4, p[1] - 4, 8, 8);
    ctx.strokeStyle = "#ffffff"; ctx.lineWidth = 1; ctx.strokeRect(p[0] - 4, p[1] - 4, 8, 8);
  }
  if (D.walk) drawPhaseStrip(tau);

  const support = D.support[k] === "D" ? "double support" : (D.stance[k] === "L" ? "left" : "right") + " stance";
  const phase = D.walk ? " \u00b7 phase " + (phaseAt(tau) + 1) + "/" + D.walk.phases.length : "";
  document.getElementById("now").textContent =
    "t = " + tau.toFixed(3) + " s \u00b7 step " + stepNow + phase + " \u00b7 " + support;
}

// Controls and playback.
const play = document.getElementById("play"), slider = document.getElementById("slider"),
      speed = document.getElementById("speed"), follow = document.getElementById("follow"),
      timeLabel = document.getElementById("time");
document.getElementById("title").textContent = D.spec + " \u2014 " + D.robot;
if (D.walk) document.getElementById("legend-walk").style.display = "block";
document.getElementById("info").textContent = D.model + " model, phase " + D.phase + ", " + D.steps + " steps, " +
  (D.walk ? D.walk.phases.length + " phases, " + (D.converged ? D.method : "NOT converged")
          : (D.converged ? "periodic (" + D.method + ")" : "NOT converged")) +
  (D.zmp_max_error !== null ? ", max ZMP error " + Number(D.zmp_max_error).toExponential(1) + " m" : "");
let tNow = T0, playing = true, last = null;
const hash = /[#&]t=([0-9.eE+-]+)/.exec(window.location.hash);
if (hash) { tNow = Math.min(T1, Math.max(T0, parseFloat(hash[1]))); playing = false; }
function show() {
  draw(tNow);
  slider.value = String(Math.round(10000 * (T1 > T0 ? (tNow - T0) / (T1 - T0) : 0)));
  timeLabel.textContent = tNow.toFixed(3) + " / " + T1.toFixed(3) + " s";
  play.textContent = playing ? "\u275a\u275a Pause" : "\u25b6 Play";
}
function tick(now) {
  if (playing) {
    if (last !== null) { tNow += (now - last) / 1000 * parseFloat(speed.value); if (tNow > T1) tNow = T0; }
    last = now; show();
  } else last = null;
  window.requestAnimationFrame(tick);
}
function toggle() { playing = !playing; last = null; show(); }
play.addEventListener("click", toggle);
slider.addEventListener("input", function () { tNow = T0 + (T1 - T0) * slider.value / 10000; show(); });
speed.addEventListener("change", show);
follow.addEventListener("change", show);
document.getElementById("reset").addEventListener("click", function () { view = Object.assign({}, VIEW0); show(); });
window.addEventListener("keydown", function (ev) {
  if (ev.code === "Space") { ev.preventDefault(); toggle(); }
  const [k] = locate(tNow);
  if (ev.code === "ArrowRight") { playing = false; tNow = D.t[Math.min(NF - 1, k + 1)]; show(); }
  if (ev.code === "ArrowLeft") { playing = false; tNow = D.t[Math.max(0, k - 1)]; show(); }
});
let drag = null;
canvas.addEventListener("pointerdown", function (ev) { drag = [ev.clientX, ev.clientY]; canvas.classList.add("dragging");
  canvas.setPointerCapture(ev.pointerId); });
canvas.addEventListener("pointermove", function (ev) {
  if (!drag) return;
  view.az -= (ev.clientX - drag[0]) * 0.008;
  view.el = Math.max(-0.05, Math.min(1.5, view.el + (ev.clientY - drag[1]) * 0.006));
  drag = [ev.clientX, ev.clientY]; show();
});
function endDrag() { drag = null; canvas.classList.remove("dragging"); }
canvas.addEventListener("pointerup", endDrag); canvas.addEventListener("pointercancel", endDrag);
canvas.addEventListener("wheel", function (ev) { ev.preventDefault();
  view.dist = Math.max(0.4, Math.min(30, view.dist * Math.exp(ev.deltaY * 0.001))); show(); }, { passive: false });
window.addEventListener("resize", function () { resize(); show(); });

resize(); show();
document.body.setAttribute("data-status", "ok frames=" + NF + " bodies=" + NB);
window.requestAnimationFrame(tick);
} catch (e) { fail(e && e.message ? e.message : String(e)); }
})();
</script>
</body>
</html>
"##;
