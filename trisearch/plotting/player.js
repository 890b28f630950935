// The HTML player of trisearch/plotting/player.py (inlined into each page; no network).
(function () {
"use strict";
const D = JSON.parse(document.getElementById("run-data").textContent);
const COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2",
                 "#17becf", "#bcbd22", "#d62728", "#7f7f7f"];
const KINDS = ["to an unvisited vertex", "to a visited vertex", "BFS route", "waits", "other",
               "a step", "failed"];
const N = D.start.length, R = D.robots;
const [OMEGA, ALPHA, VMAX, ACC] = D.limits;
const canvas = document.getElementById("view"), ctx = canvas.getContext("2d");
const [minx, miny, maxx, maxy] = D.bounds;
const pad = 0.03 * Math.max(maxx - minx, maxy - miny);
const W = canvas.width;
const scale = (W - 2) / (maxx - minx + 2 * pad);
canvas.height = Math.round((maxy - miny + 2 * pad) * scale) + 2;
const X = x => (x - minx + pad) * scale + 1, Y = y => canvas.height - 1 - (y - miny + pad) * scale;

// -- the motion of §3.3 (trisearch/algorithm/motion.py) ---------------------------------
function kind(d, v, a) { return d <= 0 ? "none" : (d >= v * v / a ? "trap" : "tri"); }
function ptime(d, v, a) {
  const k = kind(d, v, a);
  return k === "none" ? 0 : (k === "tri" ? 2 * Math.sqrt(d / a) : d / v + v / a);
}
function ppos(d, v, a, t) {
  const T = ptime(d, v, a);
  if (T === 0 || t <= 0) return 0;
  if (t >= T) return d;
  if (kind(d, v, a) === "tri") {
    if (t <= T / 2) return 0.5 * a * t * t;
    const r = T - t; return d - 0.5 * a * r * r;
  }
  const t1 = v / a, d1 = 0.5 * a * t1 * t1;
  if (t <= t1) return 0.5 * a * t * t;
  if (t <= T - t1) return d1 + v * (t - t1);
  const r = T - t; return d - 0.5 * a * r * r;
}
function turn(h0, h1) {
  let d = h1 - h0; const tau = 2 * Math.PI;
  d = d - tau * Math.round(d / tau);
  if (d <= -Math.PI + 1e-12) d = Math.PI;
  return d;
}
// headings: 0 at the start; a robot that rotates ends facing its move
const H0 = [], H1 = [];
{ const h = new Array(R).fill(0);
  for (let k = 0; k < N; k++) {
    H0.push(h.slice());
    for (let i = 0; i < R; i++) {
      const p = D.vertices[D.pos[k][i]], q = D.vertices[D.ch[k][i]];
      if (D.pos[k][i] !== D.ch[k][i] && D.rot[k][i] > 0) h[i] = Math.atan2(q[1] - p[1], q[0] - p[0]);
    }
    H1.push(h.slice());
  } }
function poseAt(i, k, t) {
  if (N === 0) { const v = D.vertices[D.final[i]]; return [v[0], v[1], 0]; }
  const p = D.vertices[D.pos[k][i]], q = D.vertices[D.ch[k][i]];
  const h0 = H0[k][i], h1 = H1[k][i], tr = D.rot[k][i];
  const s = t - D.t_c;
  if (s <= 0 || D.pos[k][i] === D.ch[k][i]) return [p[0], p[1], h0];
  if (s <= tr) {
    const a = turn(h0, h1), done = ppos(Math.abs(a), OMEGA, ALPHA, s);
    return [p[0], p[1], h0 + Math.sign(a) * done];
  }
  const L = Math.hypot(q[0] - p[0], q[1] - p[1]);
  const f = L > 0 ? ppos(L, VMAX, ACC, s - tr) / L : 0;
  return [p[0] + f * (q[0] - p[0]), p[1] + f * (q[1] - p[1]), h1];
}
// first visits and finds
const firstVisit = new Array(D.vertices.length).fill(Infinity);
for (let k = 0; k < N; k++) for (let i = 0; i < R; i++) {
  const v = D.pos[k][i]; if (firstVisit[v] > k) firstVisit[v] = k; }
for (const v of D.final) if (firstVisit[v] > N) firstVisit[v] = N;
const foundAt = new Map(D.found.map(f => [f[0], f]));

// -- the static layer ---------------------------------------------------------------------
const base = document.createElement("canvas");
base.width = canvas.width; base.height = canvas.height;
{ const b = base.getContext("2d");
  b.fillStyle = "#d9d9d9"; b.fillRect(0, 0, base.width, base.height);
  function ring(r) { r.forEach((p, n) => n ? b.lineTo(X(p[0]), Y(p[1])) : b.moveTo(X(p[0]), Y(p[1]))); b.closePath(); }
  b.beginPath(); D.area.forEach(ring); b.fillStyle = "#fff"; b.fill("evenodd");
  b.strokeStyle = "#000"; b.lineWidth = 1.5; b.stroke();
  b.fillStyle = "#000"; for (const ob of D.obstacles) { b.beginPath(); ob.forEach(ring); b.fill("evenodd"); }
  b.fillStyle = "#cfcfcf";
  for (const v of D.accessible) { const p = D.vertices[v]; b.fillRect(X(p[0]) - 1, Y(p[1]) - 1, 2, 2); }
}
function circle(x, y, r) { ctx.beginPath(); ctx.arc(X(x), Y(y), r * scale, 0, 2 * Math.PI); }

// -- state and drawing --------------------------------------------------------------------
let u = 0, playing = false, last = null, frames = 0;
const $ = id => document.getElementById(id);
const slider = $("slider"); slider.max = String(N);
function split(v) { const k = Math.min(Math.floor(v), Math.max(N - 1, 0));
  return [k, N ? Math.min(v - k, 1) * D.dur[k] : 0]; }
function draw() {
  const [k, t] = split(u), kk = Math.floor(u);
  ctx.drawImage(base, 0, 0);
  ctx.fillStyle = "#6baed6";
  for (let v = 0; v < firstVisit.length; v++) if (firstVisit[v] <= kk) {
    const p = D.vertices[v]; ctx.beginPath(); ctx.arc(X(p[0]), Y(p[1]), Math.max(1.2, 0.09 * D.a * scale), 0, 2 * Math.PI); ctx.fill(); }
  if ($("trail").checked) for (let i = 0; i < R; i++) {
    ctx.strokeStyle = COLOURS[i % COLOURS.length]; ctx.lineWidth = 1.5; ctx.beginPath();
    for (let j = Math.max(0, k - 12); j <= Math.min(k, N - 1); j++) {
      const p = D.vertices[D.pos[j][i]]; j === Math.max(0, k - 12) ? ctx.moveTo(X(p[0]), Y(p[1])) : ctx.lineTo(X(p[0]), Y(p[1])); }
    const now = poseAt(i, k, t); ctx.lineTo(X(now[0]), Y(now[1])); ctx.stroke(); }
  D.targets.forEach((p, n) => {
    const f = foundAt.get(n), lit = f && f[1] <= kk;
    ctx.fillStyle = lit ? "#ffc800" : "#969696"; ctx.strokeStyle = "#000"; ctx.lineWidth = 1;
    circle(p[0], p[1], Math.max(0.22 * D.a, 3 / scale)); ctx.fill(); ctx.stroke();
    if (lit) { ctx.strokeStyle = "#e6550d"; circle(p[0], p[1], D.r_st); ctx.stroke(); } });
  for (let i = 0; i < R; i++) {
    const [x, y, h] = poseAt(i, k, t), c = COLOURS[i % COLOURS.length];
    ctx.lineWidth = 1;
    if ($("sense").checked) { ctx.strokeStyle = c; ctx.setLineDash([3, 3]); circle(x, y, D.r_so); ctx.stroke(); ctx.setLineDash([]); }
    if ($("comm").checked) { ctx.strokeStyle = c; ctx.globalAlpha = 0.5; circle(x, y, D.r_c); ctx.stroke(); ctx.globalAlpha = 1; }
    ctx.fillStyle = c; ctx.strokeStyle = "#000"; circle(x, y, D.r_rob); ctx.fill(); ctx.stroke();
    ctx.beginPath(); ctx.moveTo(X(x), Y(y));
    ctx.lineTo(X(x + D.r_rob * Math.cos(h)), Y(y + D.r_rob * Math.sin(h))); ctx.stroke(); }
  const clock = N ? D.start[k] + t : 0;
  const found = D.found.filter(f => f[1] <= kk).length;
  const kinds = N && kk < N ? D.kind[kk].map(c => KINDS[c] || "other").join(", ") : "stopped";
  $("label").textContent = `loop ${kk} / ${N}  ·  t = ${clock.toFixed(1)} s  ·  targets ${found}/${D.targets.length}`;
  $("label").title = kinds;
  slider.value = String(kk);
  frames++;
}
function tick(now) {
  if (!playing) { last = null; return; }
  if (last !== null) u = Math.min(N, u + (now - last) / 1000 * Number($("speed").value));
  last = now;
  if (u >= N) { playing = false; $("play").textContent = "\u25B6 play"; }
  draw();
  if (playing) requestAnimationFrame(tick);
}
const api = {
  play() { if (u >= N) u = 0; playing = true; $("play").textContent = "\u275A\u275A pause"; requestAnimationFrame(tick); },
  pause() { playing = false; $("play").textContent = "\u25B6 play"; draw(); },
  step(n) { playing = false; $("play").textContent = "\u25B6 play"; u = Math.max(0, Math.min(N, Math.floor(u) + n)); draw(); },
  seek(k) { u = Math.max(0, Math.min(N, Number(k))); draw(); },
  state() { return {u: u, loops: N, playing: playing, frames: frames}; },
  poseAt: poseAt,
};
$("play").onclick = () => playing ? api.pause() : api.play();
$("back").onclick = () => api.step(-1);
$("fwd").onclick = () => api.step(1);
slider.oninput = () => { playing = false; api.seek(Number(slider.value)); };
for (const id of ["sense", "comm", "trail"]) $(id).onchange = draw;
$("title").textContent = D.title;
$("legend").innerHTML = Array.from({length: Math.min(R, COLOURS.length)}, (_, i) =>
  `<span><i style="background:${COLOURS[i]}"></i>robot ${i}</span>`).join("") +
  `<span><i style="background:#6baed6"></i>visited</span><span><i style="background:#ffc800"></i>found target</span>` +
  `<span><i style="background:#969696"></i>target not yet found</span>` +
  `<span>discs: r_rob = ${D.r_rob} m, to scale</span>`;
window.trisearchPlayer = api;
draw();
})();
