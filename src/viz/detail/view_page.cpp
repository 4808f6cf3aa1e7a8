// SPDX-License-Identifier: MIT
// The viewer page. Its script mirrors magex::viz::EpisodeTimeline (episode_timeline.cpp): keep
// the two in step; the browser test (tests/cli/view_browser_test.cpp) compares them.
#include "viz/detail/view_page.hpp"

namespace magex::viz::detail {
namespace {

constexpr std::string_view kPage = R"PAGE(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>@TITLE@ - magex view</title>
<style>
html, body { margin: 0; padding: 0; background: #fff; color: #111; font: 13px/1.3 sans-serif; }
#bar { position: fixed; left: 0; top: 0; right: 0; box-sizing: border-box; padding: 0 16px;
       background: #f7f7f7; border-bottom: 1px solid #ccc; overflow: hidden; z-index: 2; }
#bar .row { display: flex; align-items: center; gap: 10px; white-space: nowrap; overflow: hidden; }
#title { height: 30px; font-weight: bold; font-size: 15px; }
#controls { height: 40px; }
#legend { height: 30px; font-size: 12px; gap: 14px; }
#slider { flex: 1 1 auto; min-width: 160px; }
#clock { font-family: monospace; min-width: 19em; }
#play { min-width: 6em; }
#panels { position: absolute; left: 0; top: 0; }
.panel { position: absolute; }
.ptitle { height: 26px; line-height: 20px; font-weight: bold; white-space: nowrap; overflow: hidden; }
canvas { display: block; outline: 1px solid #333; }
.stats { padding-top: 6px; font-size: 12px; }
.stats .agents { display: flex; flex-wrap: wrap; gap: 2px 14px; margin-top: 3px; font-family: monospace; }
.sw { display: inline-block; width: 10px; height: 10px; margin-right: 4px; vertical-align: -1px;
      border: 1px solid rgba(0, 0, 0, 0.25); }
.lg { display: inline-flex; align-items: center; gap: 4px; }
.lg svg { display: block; }
</style>
</head>
<body>
<div id="bar">
  <div class="row" id="title">@TITLE@</div>
  <div class="row" id="controls">
    <button id="play" title="play or pause (space)">&#9654; play</button>
    <label>speed <select id="speed" title="cells of episode time per second"></select></label>
    <input id="slider" type="range" min="0" step="any" title="time (arrow keys step, shift for 10)">
    <span id="clock"></span>
    <label><input type="checkbox" id="seg">segments</label>
    <label><input type="checkbox" id="graph">graph</label>
    <label><input type="checkbox" id="paths">paths</label>
    <label><input type="checkbox" id="targets">targets</label>
  </div>
  <div class="row" id="legend"></div>
</div>
<div id="panels"></div>
<noscript>This page draws the episodes with JavaScript; please enable it.</noscript>
<script id="magex-data" type="application/json">@DATA@</script>
<script>
"use strict";
(function () {
  const D = JSON.parse(document.getElementById("magex-data").textContent);
  const L = D.layout, W = D.map.width, H = D.map.height, N = D.agents;
  const STEPS = "qweadzxc";
  const DX = [-1, 0, 1, -1, 1, -1, 0, 1], DY = [-1, -1, -1, 0, 0, 1, 1, 1];
  const SQRT2 = Math.SQRT2;
  const rgb = (hex) => { const v = parseInt(hex.slice(1), 16); return [v >> 16 & 255, v >> 8 & 255, v & 255]; };
  const mix = (a, b, f) => [0, 1, 2].map((k) => Math.round(a[k] + (b[k] - a[k]) * f));
  const clamp = (v, lo, hi) => Math.min(Math.max(v, lo), hi);
  const fmt = (v, d) => (Number.isFinite(v) ? v.toFixed(d) : "-");

  // ---- data -------------------------------------------------------------------------------
  const free = new Uint8Array(W * H);
  { let i = 0, f = 0; for (const r of D.map.runs) { if (f) free.fill(1, i, i + r); i += r; f ^= 1; } }
  const freeIndex = [];
  for (let i = 0; i < W * H; i++) if (free[i]) freeIndex.push(i);
  const label = new Int32Array(W * H).fill(-1);
  if (D.graph) {
    const r = D.graph.labels; let k = 0;
    for (let j = 0; j < r.length; j += 2) for (let c = 0; c < r[j + 1]; c++) label[freeIndex[k++]] = r[j];
  }

  function decodePath(s) {
    const colon = s.indexOf(":"), xy = s.slice(0, colon).split(",");
    let x = +xy[0], y = +xy[1], t = 0, d = 0, over = null;
    const p = { x: [x], y: [y], t: [0], d: [0] };
    for (let i = colon + 1; i < s.length; i++) {
      const c = s[i];
      if (c === "@") { const j = s.indexOf(";", i); over = parseFloat(s.slice(i + 1, j)); i = j; continue; }
      const k = STEPS.indexOf(c), len = DX[k] !== 0 && DY[k] !== 0 ? SQRT2 : 1;
      x += DX[k]; y += DY[k]; d += len; t = over !== null ? over : t + len; over = null;
      p.x.push(x); p.y.push(y); p.t.push(t); p.d.push(d);
    }
    return p;
  }
  function unpack(s, width) {
    const bin = atob(s), n = bin.length / width, out = new Uint32Array(n);
    for (let i = 0; i < n; i++) {
      let v = 0;
      for (let b = width - 1; b >= 0; b--) v = v * 256 + bin.charCodeAt(i * width + b);
      out[i] = v;
    }
    return out;
  }
  const episodes = D.episodes.map((E) => {
    const paths = E.paths.map(decodePath);
    const flat = [];
    for (const p of paths) for (const t of p.t) flat.push(t);
    const det = unpack(E.detected, E.detected_bytes);
    const fd = new Float64Array(W * H).fill(Infinity);
    for (let k = 0; k < freeIndex.length; k++) if (det[k] > 0) fd[freeIndex[k]] = flat[det[k] - 1];
    const times = Float64Array.from(fd.filter(Number.isFinite)).sort();
    const tails = paths.map((p, a) => clamp((E.agent_distance[a] || 0) - p.d[p.d.length - 1], 0, SQRT2));
    const targets = paths.map(() => []);
    for (let j = 0; j < E.targets.length; j += 5) {
      const until = E.targets[j + 1] < 0 ? Infinity : E.targets[j + 1];
      targets[E.targets[j + 2]].push({ from: E.targets[j], until: until, x: E.targets[j + 3], y: E.targets[j + 4] });
    }
    return { E: E, paths: paths, fd: fd, times: times, tails: tails, targets: targets, end: E.end_time };
  });
  const endMax = Math.max(...episodes.map((e) => e.end));

  // ---- the episode at time t (EpisodeTimeline's rules) ------------------------------------
  function entered(p, t) {  // entries at or before t
    let lo = 0, hi = p.t.length;
    while (lo < hi) { const m = (lo + hi) >> 1; if (p.t[m] <= t) lo = m + 1; else hi = m; }
    return lo;
  }
  function stepStart(p, j) { return Math.max(p.t[j - 1], p.t[j] - (p.d[j] - p.d[j - 1])); }
  function pose(p, t) {
    const n = Math.max(1, entered(p, t));
    let x = p.x[n - 1], y = p.y[n - 1];
    if (n < p.t.length) {
      const s = stepStart(p, n);
      if (t > s) { const f = (t - s) / (p.t[n] - s); x += f * (p.x[n] - p.x[n - 1]); y += f * (p.y[n] - p.y[n - 1]); }
    }
    return { x: x, y: y, n: n };
  }
  function distance(ep, a, t) {
    const p = ep.paths[a], n = Math.max(1, entered(p, t)), w = p.d[n - 1];
    if (n < p.t.length) return w + Math.max(0, t - stepStart(p, n));
    const tail = ep.tails[a];
    return w + clamp(t - (ep.end - tail), 0, tail);
  }
  function target(ep, a, t) {
    for (const s of ep.targets[a]) if (s.from <= t && t < s.until) return s;
    return null;
  }
  function coverage(ep, t) {
    let lo = 0, hi = ep.times.length;
    while (lo < hi) { const m = (lo + hi) >> 1; if (ep.times[m] <= t) lo = m + 1; else hi = m; }
    return freeIndex.length ? lo / freeIndex.length : 0;
  }

  // ---- view state, from the URL fragment ---------------------------------------------------
  const hash = new URLSearchParams(location.hash.slice(1));
  const num = (k, d) => { const v = parseFloat(hash.get(k)); return Number.isFinite(v) ? v : d; };
  const flag = (k, d) => (hash.has(k) ? hash.get(k) !== "0" : d);
  // Scale that fits `c` panels across the window; the page scrolls down for more rows.
  const widthScale = (c) => (window.innerWidth - 2 * L.pad - (c - 1) * L.gap) / (c * W);
  const heightScale = (window.innerHeight - L.header - L.panel_title - 90) / H;
  let defaultCols = 1;  // as many across as still get 3 px per cell
  while (defaultCols < episodes.length && widthScale(defaultCols + 1) >= 3) defaultCols++;
  const S = {
    t: clamp(num("t", 0), 0, endMax),
    cols: Math.max(1, Math.round(num("cols", defaultCols))),
    seg: flag("seg", false) && !!D.graph, graph: flag("graph", false) && !!D.graph,
    paths: flag("paths", true), targets: flag("targets", true),
    playing: flag("play", false), speed: 0,
  };
  const rows = Math.ceil(episodes.length / S.cols);
  {
    let s = Math.min(widthScale(S.cols), Math.max(heightScale, 2));
    s = s >= 2 ? Math.floor(s) : Math.max(0.5, s);
    S.s = Math.min(40, num("s", s));
    if (!(S.s > 0)) S.s = s;
  }
  const speeds = [0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500];
  S.speed = num("speed", speeds.reduce((b, v) => (Math.abs(v - endMax / 20) < Math.abs(b - endMax / 20) ? v : b)));

  // ---- colours ----------------------------------------------------------------------------
  const C = {};
  for (const k in D.colours) C[k] = rgb(D.colours[k]);
  const AGENT = D.agent_colours;
  const palette = D.graph ? D.graph.palette.map(rgb) : [];
  const WHITE = [255, 255, 255];
  let cellColours = null, cellColoursSeg = null;
  function baseColours() {  // [detected, not yet detected] per cell, as flat RGB
    if (cellColours && cellColoursSeg === S.seg) return cellColours;
    const det = new Uint8ClampedArray(W * H * 3), und = new Uint8ClampedArray(W * H * 3);
    for (let i = 0; i < W * H; i++) {
      let a, b;
      if (!free[i]) { a = b = C.wall; }
      else if (S.seg) {
        const l = label[i];
        a = l < 0 ? C.unlabelled : palette[D.graph.nodes[l][2]];
        b = mix(a, WHITE, 0.72);
      } else { a = C.detected; b = C.free; }
      det.set(a, 3 * i); und.set(b, 3 * i);
    }
    cellColours = [det, und]; cellColoursSeg = S.seg;
    return cellColours;
  }

  // ---- page -------------------------------------------------------------------------------
  const $ = (id) => document.getElementById(id);
  $("bar").style.height = L.header + "px";
  const dpr = window.devicePixelRatio || 1;
  const panels = episodes.map((ep, i) => {
    const div = document.createElement("div");
    div.className = "panel";
    const title = document.createElement("div");
    title.className = "ptitle";
    title.textContent = ep.E.planner + ": " + fmt(ep.E.mean_distance, 1) + " per agent, makespan " +
      fmt(ep.E.makespan, 1) + " (" + ep.E.status + ")";
    title.style.height = L.panel_title + "px";
    const canvas = document.createElement("canvas");
    const stats = document.createElement("div");
    stats.className = "stats";
    div.append(title, canvas, stats);
    $("panels").append(div);
    const off = document.createElement("canvas");
    off.width = W; off.height = H;
    const octx = off.getContext("2d");
    return { ep: ep, i: i, div: div, canvas: canvas, stats: stats, off: off, octx: octx, img: octx.createImageData(W, H) };
  });

  function layout() {
    const s = S.s, pw = W * s, ph = H * s;
    let top = L.header;
    for (let r = 0; r < rows; r++) {
      let rowH = 0;
      for (let c = 0; c < S.cols; c++) {
        const P = panels[r * S.cols + c];
        if (!P) break;
        P.div.style.left = L.pad + c * (pw + L.gap) + "px";
        P.div.style.top = top + "px";
        P.div.style.width = pw + "px";
        P.canvas.style.width = pw + "px"; P.canvas.style.height = ph + "px";
        P.canvas.width = Math.round(pw * dpr); P.canvas.height = Math.round(ph * dpr);
        rowH = Math.max(rowH, P.div.offsetHeight);
      }
      top += rowH + L.gap;
    }
    $("panels").style.height = top + "px";
  }

  function drawStar(ctx, x, y, r) {
    ctx.beginPath();
    for (let k = 0; k < 10; k++) {
      const rr = k % 2 === 0 ? r : 0.45 * r, a = -Math.PI / 2 + k * Math.PI / 5;
      ctx.lineTo(x + rr * Math.cos(a), y + rr * Math.sin(a));
    }
    ctx.closePath();
  }

  function drawPanel(P, t) {
    const ep = P.ep, s = S.s, ctx = P.canvas.getContext("2d");
    const cx = (x) => (x + 0.5) * s, cy = (y) => (y + 0.5) * s;
    const [det, und] = baseColours();
    const px = P.img.data;
    for (let i = 0; i < W * H; i++) {
      const src = ep.fd[i] <= t ? det : und;
      px[4 * i] = src[3 * i]; px[4 * i + 1] = src[3 * i + 1]; px[4 * i + 2] = src[3 * i + 2]; px[4 * i + 3] = 255;
    }
    P.octx.putImageData(P.img, 0, 0);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(P.off, 0, 0, W * s, H * s);
    ctx.lineCap = "round"; ctx.lineJoin = "round";

    if (S.graph && D.graph) {
      const nodes = D.graph.nodes;
      for (const e of D.graph.edges) {
        const a = nodes[e[0]], b = nodes[e[1]];
        ctx.beginPath(); ctx.moveTo(cx(a[0]), cy(a[1])); ctx.lineTo(cx(b[0]), cy(b[1]));
        ctx.lineWidth = 0.6 + 1.9 * e[2];
        ctx.strokeStyle = D.colours.edge; ctx.globalAlpha = 0.2 + 0.55 * e[2];
        ctx.stroke();
      }
      ctx.globalAlpha = 1;
      const r = clamp(1.1 * s, 4, 10);
      for (const n of nodes) {
        drawStar(ctx, cx(n[0]), cy(n[1]), r);
        ctx.fillStyle = D.colours.star; ctx.fill();
        ctx.strokeStyle = "#fff"; ctx.lineWidth = 1; ctx.stroke();
      }
    }

    const poses = ep.paths.map((p) => pose(p, t));
    if (S.paths) {
      ctx.lineWidth = clamp(0.3 * s, 1.5, 4);
      for (let a = 0; a < N; a++) {
        const p = ep.paths[a], q = poses[a];
        if (p.t.length < 2) continue;
        ctx.beginPath();
        for (let j = 0; j < q.n; j++) ctx.lineTo(cx(p.x[j]), cy(p.y[j]));
        ctx.lineTo(cx(q.x), cy(q.y));
        ctx.strokeStyle = AGENT[a]; ctx.globalAlpha = 0.85; ctx.stroke();
      }
      ctx.globalAlpha = 1;
    }

    const sr = clamp(0.9 * s, 5, 11);
    ctx.beginPath(); ctx.arc(cx(D.start[0]), cy(D.start[1]), sr, 0, 2 * Math.PI);
    ctx.strokeStyle = D.colours.start; ctx.lineWidth = Math.max(2, 0.3 * sr); ctx.stroke();

    if (S.targets) {
      const h = clamp(0.9 * s, 4, 9);
      for (let a = 0; a < N; a++) {
        const g = target(ep, a, t);
        if (!g) continue;
        const q = poses[a];
        ctx.setLineDash([3, 3]); ctx.lineWidth = 1; ctx.strokeStyle = AGENT[a]; ctx.globalAlpha = 0.7;
        ctx.beginPath(); ctx.moveTo(cx(q.x), cy(q.y)); ctx.lineTo(cx(g.x), cy(g.y)); ctx.stroke();
        ctx.setLineDash([]); ctx.globalAlpha = 1;
        ctx.strokeStyle = "#fff"; ctx.lineWidth = 4; ctx.strokeRect(cx(g.x) - h, cy(g.y) - h, 2 * h, 2 * h);
        ctx.strokeStyle = AGENT[a]; ctx.lineWidth = 2; ctx.strokeRect(cx(g.x) - h, cy(g.y) - h, 2 * h, 2 * h);
      }
    }

    const ar = clamp(0.8 * s, 4, 9);
    for (let a = 0; a < N; a++) {
      const q = poses[a];
      ctx.beginPath(); ctx.arc(cx(q.x), cy(q.y), ar, 0, 2 * Math.PI);
      ctx.fillStyle = AGENT[a]; ctx.fill();
      ctx.strokeStyle = "#fff"; ctx.lineWidth = 1.5; ctx.stroke();
    }

    const cov = coverage(ep, t), done = t >= ep.end;
    let total = 0, html = "";
    for (let a = 0; a < N; a++) {
      const d = distance(ep, a, t);
      total += d;
      html += '<span><span class="sw" style="background:' + AGENT[a] + '"></span>' + a + ": " + fmt(d, 1) + "</span>";
    }
    P.stats.innerHTML = "coverage <b>" + fmt(100 * cov, 1) + " %</b> &middot; mean distance <b>" +
      fmt(total / N, 1) + "</b> &middot; " + (done ? "ended at t = " + fmt(ep.end, 1) + ", coverage " +
      fmt(100 * ep.E.coverage, 1) + " %" : "ends at t = " + fmt(ep.end, 1)) +
      '<div class="agents">' + html + "</div>";
  }

  function draw() {
    for (const P of panels) drawPanel(P, S.t);
    $("slider").value = S.t;
    $("clock").textContent = "t = " + fmt(S.t, 1) + " cells (of " + fmt(endMax, 1) + ")";
    $("play").innerHTML = S.playing ? "&#10074;&#10074; pause" : "&#9654; play";
  }

  function saveHash() {
    const p = new URLSearchParams();
    p.set("t", fmt(S.t, 2)); p.set("s", String(S.s)); p.set("cols", String(S.cols));
    p.set("seg", S.seg ? "1" : "0"); p.set("graph", S.graph ? "1" : "0");
    p.set("paths", S.paths ? "1" : "0"); p.set("targets", S.targets ? "1" : "0");
    p.set("speed", String(S.speed));
    try { history.replaceState(null, "", "#" + p.toString()); } catch (e) { /* file:// may refuse */ }
  }

  // ---- legend -----------------------------------------------------------------------------
  function svg(body) {
    return '<svg width="16" height="16" viewBox="0 0 16 16">' + body + "</svg>";
  }
  function legend() {
    let h = '<span class="lg">agents</span>';
    for (let a = 0; a < N; a++) h += '<span class="lg"><span class="sw" style="background:' + AGENT[a] + '"></span>' + a + "</span>";
    const items = [
      [svg('<circle cx="8" cy="8" r="5.5" fill="#777" stroke="#fff" stroke-width="1.5"/>'), "agent"],
      [svg('<path d="M1 12 L8 6 L15 9" fill="none" stroke="#777" stroke-width="2.5"/>'), "path"],
      [svg('<rect x="3" y="3" width="10" height="10" fill="none" stroke="#777" stroke-width="2"/>'), "target"],
      [svg('<circle cx="8" cy="8" r="5.5" fill="none" stroke="#000" stroke-width="2"/>'), "start"],
      ['<span class="sw" style="background:' + D.colours.detected + '"></span>', "detected"],
      ['<span class="sw" style="background:' + D.colours.free + '"></span>', "not yet detected"],
      ['<span class="sw" style="background:' + D.colours.wall + '"></span>', "wall"],
    ];
    if (D.graph) items.push([svg('<path d="M8 1 L9.9 5.6 L14.7 5.8 L11 9 L12.2 13.8 L8 11.2 L3.8 13.8 L5 9 L1.3 5.8 L6.1 5.6 Z" fill="' +
      D.colours.star + '"/>'), "segment centre"]);
    for (const [sym, text] of items) h += '<span class="lg">' + sym + text + "</span>";
    h += '<span class="lg">time and distance in cells</span>';
    $("legend").innerHTML = h;
  }

  // ---- controls ---------------------------------------------------------------------------
  const slider = $("slider");
  slider.max = endMax;
  for (const v of speeds) {
    const o = document.createElement("option");
    o.value = v; o.textContent = v + " cells/s";
    $("speed").append(o);
  }
  if (!speeds.includes(S.speed)) {
    const o = document.createElement("option");
    o.value = S.speed; o.textContent = S.speed + " cells/s";
    $("speed").append(o);
  }
  $("speed").value = S.speed;
  for (const k of ["seg", "graph", "paths", "targets"]) {
    const box = $(k);
    box.checked = S[k];
    box.disabled = (k === "seg" || k === "graph") && !D.graph;
    box.addEventListener("change", () => { S[k] = box.checked; draw(); saveHash(); });
  }
  slider.addEventListener("input", () => { S.t = +slider.value; draw(); saveHash(); });
  $("speed").addEventListener("change", () => { S.speed = +$("speed").value; saveHash(); });
  let last = null;
  function tick(now) {
    if (!S.playing) { last = null; return; }
    if (last !== null) S.t = Math.min(endMax, S.t + S.speed * (now - last) / 1000);
    last = now;
    if (S.t >= endMax) { S.playing = false; saveHash(); }
    draw();
    if (S.playing) requestAnimationFrame(tick);
  }
  function toggle() {
    if (!S.playing && S.t >= endMax) S.t = 0;
    S.playing = !S.playing;
    draw(); saveHash();
    if (S.playing) requestAnimationFrame(tick);
  }
  $("play").addEventListener("click", toggle);
  document.addEventListener("keydown", (e) => {
    if (e.target && e.target.tagName === "SELECT") return;
    if (e.key === " ") { e.preventDefault(); toggle(); }
    else if (e.key === "ArrowRight" || e.key === "ArrowLeft") {
      e.preventDefault();
      S.t = clamp(S.t + (e.key === "ArrowRight" ? 1 : -1) * (e.shiftKey ? 10 : 1), 0, endMax);
      draw(); saveHash();
    }
  });

  legend();
  draw();    // fills the statistics, whose height the layout needs
  layout();  // resizing the canvases clears them
  draw();
  if (S.playing) requestAnimationFrame(tick);
})();
</script>
</body>
</html>
)PAGE";

}  // namespace

std::string_view view_page_template() {
  return kPage;
}

}  // namespace magex::viz::detail
