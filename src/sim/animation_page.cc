#include "sim/animation_page.h"

#include <cmath>

#include "controller/fsm_controller.h"

namespace hoptune::sim {
namespace {

/// `v` rounded to a multiple of 1/scale, or null when it is not finite.
nlohmann::json rounded(double v, double scale) {
  if (!std::isfinite(v)) return nullptr;
  const double r = std::round(v * scale) / scale;
  return r == 0 ? 0.0 : r;  // no "-0.0"
}

constexpr double kPositionScale = 1e4;  // 0.1 mm
constexpr double kTimeScale = 1e6;      // 1 µs
constexpr double kForceScale = 10;      // 0.1 N
constexpr double kSpeedScale = 1e4;     // 0.1 mm/s
constexpr double kAngleScale = 1e5;     // 10 µrad
constexpr double kCurrentScale = 1e6;   // 1 µA

nlohmann::json pointsJson(const LinkPoints& p) {
  nlohmann::json a = nlohmann::json::array();
  for (const SimTK::Vec2* v : {&p.p_WTail, &p.p_WNose, &p.p_WH, &p.p_WK, &p.p_WA, &p.p_WT,
                               &p.p_WHeel, &p.p_WS}) {
    a.push_back(rounded((*v)[0], kPositionScale));
    a.push_back(rounded((*v)[1], kPositionScale));
  }
  return a;
}

/// `text` with the characters that are markup in HTML escaped.
std::string htmlEscaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

/// JSON that is safe inside <script>: every '<' (which can only occur inside
/// a string) as \u003c, so no "</script>" or "<!--" can end the element.
std::string scriptSafe(const std::string& json) {
  std::string out;
  for (char c : json) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

// The page. @TITLE@ and @DATA@ are replaced once each, in that order.
const char* const kPage = R"PAGE(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>@TITLE@</title>
<style>
body { font: 13px sans-serif; margin: 10px; color: #222; background: #fff; }
h1 { font-size: 15px; margin: 0 0 6px 0; }
#views { display: flex; gap: 10px; align-items: flex-start; }
canvas { border: 1px solid #bbb; background: #fff; }
#controls { display: flex; gap: 10px; align-items: center; margin: 6px 0; }
#scrub { width: 560px; }
#frame-state { font-size: 11px; color: #555; margin: 2px 0; white-space: pre-wrap; }
</style>
</head>
<body>
<h1 id="title"></h1>
<div id="views">
<canvas id="robot" width="740" height="440"></canvas>
<canvas id="plots" width="470" height="440"></canvas>
</div>
<div id="controls">
<button id="play" type="button">Play</button>
<label>speed <select id="speed">
<option value="0.1">0.1×</option><option value="0.25">0.25×</option>
<option value="0.5">0.5×</option><option value="1" selected>1×</option>
<option value="2">2×</option></select></label>
<input id="scrub" type="range" min="0" max="0" step="1" value="0">
<span id="clock"></span>
</div>
<pre id="frame-state"></pre>
<script id="animation-data" type="application/json">@DATA@</script>
<script>
"use strict";
// The data holds every position in the world frame W (x forward, z up) in
// metres, computed by hoptune from the model; this script only scales,
// draws and plays it back.
const D = JSON.parse(document.getElementById("animation-data").textContent);
const N = D.t.length;
const IDX = {};
D.points.forEach((name, i) => { IDX[name] = 2 * i; });
function pt(k, name) { const p = D.p[k]; return [p[IDX[name]], p[IDX[name] + 1]]; }
function phaseName(ph) { return ph < 0 ? "open loop" : (D.phase_names[ph] || "phase " + ph); }
const PHASE_COLOURS = ["#7f7f7f", "#9467bd", "#d62728", "#ff7f0e", "#1f77b4", "#000000"];
function phaseColour(ph) { return ph < 0 ? "#999999" : PHASE_COLOURS[ph % PHASE_COLOURS.length]; }

document.getElementById("title").textContent = D.title;
const robot = document.getElementById("robot"), rc = robot.getContext("2d");
const plots = document.getElementById("plots"), pc = plots.getContext("2d");
const scrub = document.getElementById("scrub");
scrub.max = Math.max(0, N - 1);

// World view: a fixed scale that shows z from ZMIN to ZMAX; the camera stays
// put when the whole run fits the width, otherwise it follows the hip (held
// at 40 % of the width), clamped to the run's extent.
const RW = robot.width, RH = robot.height, ZMIN = -0.08, ZMAX = 0.92;
const S = RH / (ZMAX - ZMIN);  // px per m
const VIEW = RW / S;           // visible width [m]
let XMIN = Infinity, XMAX = -Infinity;
for (let k = 0; k < N; ++k)
  for (let i = 0; i < D.p[k].length; i += 2)
    if (D.p[k][i] !== null) { XMIN = Math.min(XMIN, D.p[k][i]); XMAX = Math.max(XMAX, D.p[k][i]); }
if (!isFinite(XMIN)) { XMIN = 0; XMAX = 1; }
function cameraLeft(k) {
  const margin = 0.1;
  if (XMAX - XMIN + 2 * margin <= VIEW) return (XMIN + XMAX) / 2 - VIEW / 2;
  const left = pt(k, "hip")[0] - 0.4 * VIEW;
  return Math.min(Math.max(left, XMIN - margin), XMAX + margin - VIEW);
}

function line(c, a, b) { c.beginPath(); c.moveTo(a[0], a[1]); c.lineTo(b[0], b[1]); c.stroke(); }
function dot(c, p, r, fill) { c.beginPath(); c.arc(p[0], p[1], r, 0, 2 * Math.PI); c.fillStyle = fill; c.fill(); }
function finite(p) { return p[0] !== null && p[1] !== null; }
function zigzag(c, a, b, turns, amp) {
  const dx = b[0] - a[0], dy = b[1] - a[1], len = Math.hypot(dx, dy);
  if (len < 1e-9) return;
  const nx = -dy / len, ny = dx / len, end = 0.12;
  c.beginPath(); c.moveTo(a[0], a[1]);
  c.lineTo(a[0] + dx * end, a[1] + dy * end);
  for (let i = 0; i < 2 * turns; ++i) {
    const f = end + (1 - 2 * end) * (i + 0.5) / (2 * turns), s = i % 2 ? -amp : amp;
    c.lineTo(a[0] + dx * f + nx * s, a[1] + dy * f + ny * s);
  }
  c.lineTo(a[0] + dx * (1 - end), a[1] + dy * (1 - end)); c.lineTo(b[0], b[1]); c.stroke();
}
function arrow(c, a, b) {
  line(c, a, b);
  const ang = Math.atan2(b[1] - a[1], b[0] - a[0]), h = 8;
  if (Math.hypot(b[0] - a[0], b[1] - a[1]) < 2) return;
  c.beginPath(); c.moveTo(b[0], b[1]);
  c.lineTo(b[0] - h * Math.cos(ang - 0.4), b[1] - h * Math.sin(ang - 0.4));
  c.lineTo(b[0] - h * Math.cos(ang + 0.4), b[1] - h * Math.sin(ang + 0.4));
  c.closePath(); c.fill();
}

const GRF_SCALE = 1 / 4000;  // m per N: 1 mm per 4 N, as in stick_figures.png

// Draws frame k into the robot view; returns what was drawn.
function drawRobot(k) {
  const left = cameraLeft(k);
  const X = p => [(p[0] - left) * S, RH - (p[1] - ZMIN) * S];
  rc.clearRect(0, 0, RW, RH);
  // Ground, with a tick every 0.1 m and the world x every 0.5 m.
  const g = X([0, 0])[1];
  rc.fillStyle = "#eeeae2"; rc.fillRect(0, g, RW, RH - g);
  rc.strokeStyle = "#333"; rc.lineWidth = 1.5; line(rc, [0, g], [RW, g]);
  rc.fillStyle = "#555"; rc.font = "11px sans-serif"; rc.textAlign = "center";
  for (let i = Math.ceil(left * 10); i <= Math.floor((left + VIEW) * 10); ++i) {
    const x = X([i / 10, 0])[0], major = i % 5 === 0;
    rc.lineWidth = 1; line(rc, [x, g], [x, g + (major ? 9 : 4)]);
    if (major) rc.fillText((i / 10).toFixed(1) + " m", x, g + 21);
  }
  // Scale bar: 0.2 m, top right.
  rc.textAlign = "right"; rc.lineWidth = 3; rc.strokeStyle = "#000"; rc.fillStyle = "#000";
  line(rc, [RW - 12 - 0.2 * S, 46], [RW - 12, 46]);
  rc.fillText("0.2 m", RW - 12, 62);
  // The phase colours.
  rc.textAlign = "left"; rc.font = "11px sans-serif";
  D.phase_names.forEach((name, i) => { rc.fillStyle = phaseColour(i); rc.fillText(name, 12 + 62 * i, 48); });

  let segments = 0;
  const seg = (a, b, colour, width) => {
    if (!finite(a) || !finite(b)) return;
    rc.strokeStyle = colour; rc.lineWidth = width; rc.lineCap = "round";
    line(rc, X(a), X(b)); ++segments;
  };
  const hip = pt(k, "hip"), knee = pt(k, "knee"), ankle = pt(k, "ankle"), toe = pt(k, "toe");
  const heel = pt(k, "heel"), anchor = pt(k, "spring_anchor");
  // Leg spring, thigh anchor to heel, drawn as a zig-zag.
  if (finite(anchor) && finite(heel)) {
    rc.strokeStyle = "#d62728"; rc.lineWidth = 1.6; rc.lineCap = "butt";
    zigzag(rc, X(anchor), X(heel), 6, 5);
  }
  seg(pt(k, "tail"), pt(k, "nose"), "#444444", 9);  // body
  seg(hip, knee, "#1f77b4", 6);                     // thigh
  seg(knee, ankle, "#2a9df4", 5);                   // shank
  seg(ankle, toe, "#17becf", 4);                    // foot
  if (finite(heel) && finite(ankle)) { rc.strokeStyle = "#17becf"; rc.lineWidth = 4; line(rc, X(ankle), X(heel)); }
  for (const j of [hip, knee, ankle]) if (finite(j)) dot(rc, X(j), 4, "#222");
  // Toe contact and the ground reaction force.
  const contact = D.contact[k] === 1;
  if (finite(toe)) {
    if (contact) {
      dot(rc, X(toe), 7, "#2ca02c");
      const f = D.grf[k];
      if (f[0] !== null && f[1] !== null) {
        rc.strokeStyle = "#2ca02c"; rc.fillStyle = "#2ca02c"; rc.lineWidth = 2.5;
        arrow(rc, X(toe), X([toe[0] + f[0] * GRF_SCALE, toe[1] + f[1] * GRF_SCALE]));
      }
    } else {
      rc.strokeStyle = "#2ca02c"; rc.lineWidth = 1.5;
      rc.beginPath(); rc.arc(X(toe)[0], X(toe)[1], 5, 0, 2 * Math.PI); rc.stroke();
    }
  }
  // Time, phase and speed.
  const ph = D.phase[k];
  rc.textAlign = "left"; rc.font = "bold 14px sans-serif"; rc.fillStyle = "#000";
  rc.fillText("t = " + D.t[k].toFixed(3) + " s", 12, 22);
  rc.fillStyle = phaseColour(ph); rc.fillRect(130, 8, 110, 20);
  rc.fillStyle = "#fff"; rc.textAlign = "center"; rc.fillText(phaseName(ph), 185, 23);
  rc.textAlign = "left"; rc.font = "12px sans-serif"; rc.fillStyle = "#000";
  const xd = D.xd[k] === null ? "–" : D.xd[k].toFixed(2);
  rc.fillText("x = " + (hip[0] === null ? "–" : hip[0].toFixed(2)) + " m   ẋ = " + xd + " m/s" +
              (contact ? "   contact (GRF arrow 1 mm per 4 N)" : "   flight"), 252, 22);
  const r1 = v => Math.round(v * 10) / 10;
  const hp = finite(hip) ? X(hip) : [null, null], tp = finite(toe) ? X(toe) : [null, null];
  return { hip_px: [r1(hp[0]), r1(hp[1])], toe_px: [r1(tp[0]), r1(tp[1])],
           hip_x_m: hip[0], camera_left_m: Math.round(left * 1e4) / 1e4, segments: segments,
           contact: contact, phase: phaseName(ph) };
}

// Plots: forward speed (and the desired speed), pitch, valve currents, and
// a strip of the phase; drawn once into a background, with the cursor on top.
const PW = plots.width, PH = plots.height, PL = 52, PR = 10;
const T0 = D.t[0], T1 = N > 1 ? D.t[N - 1] : D.t[0] + 1;
const tx = t => PL + (t - T0) / (T1 - T0) * (PW - PL - PR);
const PANELS = [
  { label: "forward speed [m/s]", series: [{ y: D.xd, colour: "#1f77b4", name: "ẋ" }],
    extra: D.desired_speed, extraName: "ẋ_d" },
  { label: "pitch φ [deg]", series: [{ y: D.phi.map(v => v === null ? null : v * 180 / Math.PI),
                                       colour: "#9467bd", name: "φ" }] },
  { label: "valve currents [mA]",
    series: [{ y: D.i1.map(v => v === null ? null : v * 1000), colour: "#d62728", name: "i1 (hip)" },
             { y: D.i2.map(v => v === null ? null : v * 1000), colour: "#2ca02c", name: "i2 (knee)" }] },
];
function niceStep(range) {
  const raw = range / 4, p = Math.pow(10, Math.floor(Math.log10(raw))), f = raw / p;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}
const background = document.createElement("canvas");
background.width = PW; background.height = PH;
function drawPlotBackground() {
  const c = background.getContext("2d"), top0 = 8, h = 118, gap = 20;
  c.fillStyle = "#fff"; c.fillRect(0, 0, PW, PH);
  c.font = "11px sans-serif";
  PANELS.forEach((panel, n) => {
    const top = top0 + n * (h + gap), bottom = top + h;
    let lo = Infinity, hi = -Infinity;
    for (const s of panel.series) for (const v of s.y) if (v !== null) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    if (panel.extra !== undefined && panel.extra !== null) { lo = Math.min(lo, panel.extra); hi = Math.max(hi, panel.extra); }
    if (!isFinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-9) { lo -= 1; hi += 1; }
    const pad = 0.08 * (hi - lo); lo -= pad; hi += pad;
    const y = v => bottom - (v - lo) / (hi - lo) * h;
    panel.top = top; panel.bottom = bottom;
    c.strokeStyle = "#ddd"; c.lineWidth = 1; c.fillStyle = "#444"; c.textAlign = "right";
    const step = niceStep(hi - lo);
    for (let v = Math.ceil(lo / step) * step; v <= hi; v += step) {
      line(c, [PL, y(v)], [PW - PR, y(v)]);
      c.fillText(Math.abs(v) < 1e-12 ? "0" : +v.toPrecision(3) + "", PL - 4, y(v) + 4);
    }
    c.strokeStyle = "#888"; c.strokeRect(PL, top, PW - PL - PR, h);
    c.textAlign = "left"; c.fillStyle = "#000"; c.fillText(panel.label, PL + 4, top + 12);
    if (panel.extra !== undefined && panel.extra !== null) {
      c.strokeStyle = "#000"; c.setLineDash([5, 4]); line(c, [PL, y(panel.extra)], [PW - PR, y(panel.extra)]);
      c.setLineDash([]); c.fillText(panel.extraName + " = " + panel.extra, PW - PR - 70, top + 12);
    }
    panel.series.forEach((s, m) => {
      c.strokeStyle = s.colour; c.lineWidth = 1.4; c.beginPath();
      let pen = false;
      for (let k = 0; k < N; ++k) {
        if (s.y[k] === null) { pen = false; continue; }
        if (pen) c.lineTo(tx(D.t[k]), y(s.y[k])); else c.moveTo(tx(D.t[k]), y(s.y[k]));
        pen = true;
      }
      c.stroke();
      if (panel.series.length > 1) { c.fillStyle = s.colour; c.fillText(s.name, PL + 150 + 70 * m, top + 12); }
    });
  });
  // Phase strip and the time axis under the last panel.
  const last = PANELS[PANELS.length - 1], strip = last.bottom + 4;
  for (let k = 0; k + 1 < N; ++k) {
    c.fillStyle = phaseColour(D.phase[k]);
    c.fillRect(tx(D.t[k]), strip, Math.max(1, tx(D.t[k + 1]) - tx(D.t[k])), 6);
  }
  c.fillStyle = "#444"; c.textAlign = "center"; c.strokeStyle = "#888";
  const step = niceStep(T1 - T0);
  for (let t = Math.ceil(T0 / step) * step; t <= T1 + 1e-9; t += step) {
    line(c, [tx(t), strip + 7], [tx(t), strip + 11]);
    c.fillText(+t.toPrecision(4) + "", tx(t), strip + 22);
  }
  c.textAlign = "right"; c.fillText("t [s]", PL - 6, strip + 22);
}
function drawPlots(k) {
  pc.drawImage(background, 0, 0);
  const x = tx(D.t[k]);
  pc.strokeStyle = "#000"; pc.lineWidth = 1;
  line(pc, [x, PANELS[0].top], [x, PANELS[PANELS.length - 1].bottom + 10]);
}

// Playback state: the animation time, whether it plays, and how fast.
let current = 0, playing = false, speed = 1, simTime = D.t[0], lastWall = null;
const playButton = document.getElementById("play");
function frameAt(t) {  // the last frame at or before t
  let lo = 0, hi = N - 1;
  if (t <= D.t[0]) return 0;
  while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (D.t[mid] <= t + 1e-9) lo = mid; else hi = mid - 1; }
  return lo;
}
function show(k) {
  current = k;
  const drawn = drawRobot(k);
  drawPlots(k);
  scrub.value = k;
  document.getElementById("clock").textContent = D.t[k].toFixed(3) + " / " + D.t[N - 1].toFixed(3) + " s";
  const state = Object.assign({ t: D.t[k], frame: k, frames: N, paused: !playing,
                                canvas: [RW, RH] }, drawn);
  document.getElementById("frame-state").textContent = JSON.stringify(state);
}
function setPlaying(on) {
  playing = on && N > 1;
  playButton.textContent = playing ? "Pause" : "Play";
  lastWall = null;
  if (playing) requestAnimationFrame(tick);
  show(current);
}
function tick(wall) {
  if (!playing) return;
  if (lastWall !== null) simTime += (wall - lastWall) / 1000 * speed;
  lastWall = wall;
  if (simTime >= D.t[N - 1]) { simTime = D.t[N - 1]; current = N - 1; setPlaying(false); return; }
  show(frameAt(simTime));
  requestAnimationFrame(tick);
}
playButton.addEventListener("click", () => {
  if (!playing && current === N - 1) { current = 0; simTime = D.t[0]; }
  setPlaying(!playing);
});
document.getElementById("speed").addEventListener("change", e => { speed = +e.target.value; });
scrub.addEventListener("input", () => { current = +scrub.value; simTime = D.t[current]; setPlaying(false); });
plots.addEventListener("click", e => {
  const r = plots.getBoundingClientRect(), t = T0 + (e.clientX - r.left - PL) / (PW - PL - PR) * (T1 - T0);
  current = frameAt(t); simTime = D.t[current]; setPlaying(false);
});
// URL hash: #t=0.5 starts at 0.5 s, &paused holds it there, &speed=0.5 sets
// the playback speed; with no hash the page plays from the start.
function applyHash() {
  const params = {};
  for (const part of location.hash.replace(/^#/, "").split("&"))
    if (part) { const [key, value] = part.split("="); params[decodeURIComponent(key)] = value === undefined ? "" : decodeURIComponent(value); }
  if (params.speed !== undefined && isFinite(+params.speed) && +params.speed > 0) speed = +params.speed;
  const sel = document.getElementById("speed");
  if ([...sel.options].some(o => +o.value === speed)) sel.value = String(speed);
  simTime = params.t !== undefined && isFinite(+params.t) ? +params.t : D.t[0];
  current = frameAt(simTime);
  setPlaying(params.paused === undefined);
}
window.addEventListener("hashchange", applyHash);
drawPlotBackground();
if (N > 0) applyHash();
</script>
</body>
</html>
)PAGE";

}  // namespace

nlohmann::json animationJson(const std::vector<AnimationFrame>& frames, const AnimationInfo& info) {
  nlohmann::json j;
  j["format"] = "hoptune-animation-1";
  j["title"] = info.title;
  j["desired_speed"] = rounded(info.desired_speed, kSpeedScale);
  j["points"] = {"tail", "nose", "hip", "knee", "ankle", "toe", "heel", "spring_anchor"};
  nlohmann::json names = nlohmann::json::array();
  for (auto ph : {controller::Phase::kHold, controller::Phase::kPitch, controller::Phase::kExtend,
                  controller::Phase::kPose, controller::Phase::kSwing, controller::Phase::kFallen})
    names.push_back(controller::toString(ph));
  j["phase_names"] = names;  // indexed by the phase number; −1 is open loop
  nlohmann::json t = nlohmann::json::array(), p = nlohmann::json::array(),
                 contact = nlohmann::json::array(), grf = nlohmann::json::array(),
                 phase = nlohmann::json::array(), xd = nlohmann::json::array(),
                 phi = nlohmann::json::array(), i1 = nlohmann::json::array(),
                 i2 = nlohmann::json::array();
  for (const AnimationFrame& f : frames) {
    t.push_back(rounded(f.t, kTimeScale));
    p.push_back(pointsJson(f.points));
    contact.push_back(f.contact ? 1 : 0);
    grf.push_back({rounded(f.grf_x, kForceScale), rounded(f.grf_z, kForceScale)});
    phase.push_back(f.phase);
    xd.push_back(rounded(f.xd, kSpeedScale));
    phi.push_back(rounded(f.phi, kAngleScale));
    i1.push_back(rounded(f.i1, kCurrentScale));
    i2.push_back(rounded(f.i2, kCurrentScale));
  }
  j["t"] = t;
  j["p"] = p;
  j["contact"] = contact;
  j["grf"] = grf;
  j["phase"] = phase;
  j["xd"] = xd;
  j["phi"] = phi;
  j["i1"] = i1;
  j["i2"] = i2;
  return j;
}

std::string animationHtml(const std::vector<AnimationFrame>& frames, const AnimationInfo& info) {
  const std::string page = kPage;
  const size_t title = page.find("@TITLE@"), data = page.find("@DATA@");
  // A title that is not valid UTF-8 gets U+FFFD, as in summary.json.
  const std::string json = animationJson(frames, info).dump(
      -1, ' ', false, nlohmann::json::error_handler_t::replace);
  const std::string title_utf8 =
      nlohmann::json::parse(
          nlohmann::json(info.title).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace))
          .get<std::string>();
  return page.substr(0, title) + htmlEscaped(title_utf8) +
         page.substr(title + 7, data - title - 7) + scriptSafe(json) + page.substr(data + 6);
}

}  // namespace hoptune::sim
