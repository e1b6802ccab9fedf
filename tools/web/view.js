// The live view: a client of the Foxglove WebSocket protocol (dafctl
// foxglove serves this page and the protocol on one port). It subscribes to
// the views dafctl foxglove makes (foxglove::RawImage and foxglove::Grid in
// CDR, decoded here by hand; the small ones in JSON)
// and draws the camera, the semantic map with the path, and the belief or
// loss map. Plain JavaScript, no build step. window.dafView holds what was
// drawn, for tests.
"use strict";

const view = (window.dafView = { drawn: { camera: 0, semantic: 0, belief: 0 }, episode: null, outcome: null, pathPoints: 0, pathReach: 0, semanticFloorShare: 0, errors: [] });
const wanted = {
  camera: "rgbd/image", semantic: "semantic/grid", occupancy: "occupancy/grid", belief: "belief/grid",
  loss: "loss_map/grid", pose: "pose/json", candidates: "candidates/json", truth: "truth/json",
  start: "episode_start/json", status: "episode_status/json", candidateScene: "candidates/scene",
};
const state = { grids: {}, path: [], pose: null, candidates: [], truth: null, episodeId: null };

// The channel of each wanted view: the shortest topic ending in its suffix
// (so "ff/loss_map/grid" wins over "ff/modular/loss_map/grid").
const channels = new Map();
const subscribed = {};
let nextSub = 1;
const bySub = new Map();
const params = new URLSearchParams(location.search);
const ws = new WebSocket(params.get("ws") || `ws://${location.host}/`, ["foxglove.websocket.v1"]);
ws.binaryType = "arraybuffer";
ws.onopen = () => setStatus("connected to " + ws.url, true);
ws.onclose = () => setStatus("disconnected (reload to reconnect)", false);
ws.onerror = () => setStatus("connection error", false);
ws.onmessage = (event) => {
  try {
    if (typeof event.data === "string") onControl(JSON.parse(event.data));
    else onData(new DataView(event.data));
  } catch (e) {
    view.errors.push(String(e));
  }
};

function setStatus(text, ok) {
  const el = document.getElementById("status");
  el.textContent = text;
  el.className = ok ? "ok" : "bad";
}

function onControl(m) {
  if (m.op === "advertise") {
    for (const c of m.channels) channels.set(c.id, c);
    subscribeWanted();
  } else if (m.op === "status") {
    view.errors.push(m.message);
  }
}

function subscribeWanted() {
  const subs = [];
  for (const [key, suffix] of Object.entries(wanted)) {
    let best = null;
    for (const c of channels.values())
      if ((c.topic === suffix || c.topic.endsWith("/" + suffix)) && (!best || c.topic.length < best.topic.length)) best = c;
    if (!best || subscribed[key] === best.id) continue;
    subscribed[key] = best.id;
    const id = nextSub++;
    bySub.set(id, key);
    subs.push({ id, channelId: best.id });
  }
  if (subs.length) ws.send(JSON.stringify({ op: "subscribe", subscriptions: subs }));
}

function onData(dv) {
  if (dv.getUint8(0) !== 1) return;  // only Message Data
  const key = bySub.get(dv.getUint32(1, true));
  const payload = new DataView(dv.buffer, dv.byteOffset + 13, dv.byteLength - 13);
  const decode = cdrViews[key];
  handlers[key]?.(decode ? decode(new Cdr(payload)) : JSON.parse(new TextDecoder().decode(payload)));
}

// CDR as dafctl foxglove writes it (XCDR1, little-endian): each value
// aligned to its size, counted from the end of the 4-byte encapsulation header.
class Cdr {
  constructor(dv) {
    if (dv.getUint8(1) !== 1) throw new Error("not little-endian CDR");
    this.dv = dv; this.at = 4;
  }
  align(n) { this.at += (n - ((this.at - 4) % n)) % n; }
  u32() { this.align(4); const v = this.dv.getUint32(this.at, true); this.at += 4; return v; }
  f64() { this.align(8); const v = this.dv.getFloat64(this.at, true); this.at += 8; return v; }
  bytes() { const n = this.u32(); const b = new Uint8Array(this.dv.buffer, this.dv.byteOffset + this.at, n); this.at += n; return b; }
  str() { const b = this.bytes(); return new TextDecoder().decode(b.subarray(0, b.length - 1)); }  // less its NUL
  time() { return { sec: this.u32(), nsec: this.u32() }; }
  vec(...names) { return Object.fromEntries(names.map((k) => [k, this.f64()])); }
}

// foxglove::RawImage and foxglove::Grid, field after field as Foxglove's IDL has them.
const rawImage = (c) => ({ timestamp: c.time(), frame_id: c.str(), width: c.u32(), height: c.u32(), encoding: c.str(), step: c.u32(), data: c.bytes() });
const foxgloveGrid = (c) => {
  const g = { timestamp: c.time(), frame_id: c.str(), pose: { position: c.vec("x", "y", "z"), orientation: c.vec("x", "y", "z", "w") },
    column_count: c.u32(), cell_size: c.vec("x", "y"), row_stride: c.u32(), cell_stride: c.u32(), fields: [] };
  for (let n = c.u32(); n > 0; --n) g.fields.push({ name: c.str(), offset: c.u32(), type: c.u32() });
  g.data = c.bytes();
  return g;
};
const cdrViews = { camera: rawImage, semantic: foxgloveGrid, occupancy: foxgloveGrid, belief: foxgloveGrid, loss: foxgloveGrid };

const handlers = {
  camera(m) {
    const rgb = m.data;
    const img = new ImageData(m.width, m.height);
    for (let i = 0, j = 0; i < m.width * m.height; ++i, j += 3) {
      img.data[4 * i] = rgb[j]; img.data[4 * i + 1] = rgb[j + 1]; img.data[4 * i + 2] = rgb[j + 2]; img.data[4 * i + 3] = 255;
    }
    drawScaled("camera", img);
    view.drawn.camera++;
  },
  semantic(m) { state.grids.semantic = grid(m); drawSemantic(); },
  occupancy(m) { state.grids.occupancy = grid(m); drawSemantic(); },
  belief(m) { state.grids.belief = grid(m); drawBelief(); },
  loss(m) { state.grids.loss = grid(m); if (!state.grids.belief) drawBelief(); },
  pose(m) {
    if (m.header.episode_id !== state.episodeId) newEpisode(m.header.episode_id);
    state.pose = m;
    state.path.push([m.x, m.y]);
    view.pathReach = Math.max(...state.path.map(([x, y]) => Math.hypot(x - m.x, y - m.y)));
    view.pathPoints = state.path.length;
    later(drawBelief);  // its overlay moves with the agent; the belief itself comes once an episode
    later(drawSemantic);  // so does the map's, between two maps
  },
  candidates(m) { state.candidates = m.candidates || []; },
  truth(m) { state.truth = { episode: m.header.episode_id, at: m.global }; },  // global: [x, y] in the world
  start(m) {
    if (m.header.episode_id !== state.episodeId) newEpisode(m.header.episode_id);
    view.episode = m.header.episode_id;
    episodeLine(`episode ${m.header.episode_id}: ${m.room_family} room ${m.scene_id}, searching (at most ${m.max_steps} actions)`);
  },
  status(m) {
    view.episode = m.header.episode_id;
    if (!m.done) return episodeLine(`episode ${m.header.episode_id}: ${m.room_family} room ${m.scene_id}, step ${m.steps}`);
    view.outcome = m.success ? "success" : "failure";
    episodeLine(`episode ${m.header.episode_id}: ${m.success ? "FOUND" : "not found"} after ${m.steps} actions` +
      ` (${m.reason}; SPL ${m.metrics.spl.toFixed(2)})`);
  },
  candidateScene() {},
};

// Latched messages (the truth, the start) can arrive before or after the
// episode's first pose: the truth is kept with its episode and drawn in it only.
function newEpisode(id) {
  state.episodeId = id;
  state.path = [];
  view.pathReach = 0;
  state.candidates = [];  // the belief stays until the episode's own arrives
}

// Runs f once before the next paint, however often it is asked for.
const pending = new Set();
function later(f) {
  if (pending.has(f)) return;
  pending.add(f);
  requestAnimationFrame(() => { pending.delete(f); f(); });
}

function episodeLine(text) { document.getElementById("episode").textContent = text; }

// A foxglove::Grid's fields by name, as arrays of numbers.
function grid(m) {
  const data = m.data;
  const dv = new DataView(data.buffer, data.byteOffset, data.byteLength);
  const cols = m.column_count, rows = Math.floor(data.length / m.row_stride);
  const fields = {};
  for (const f of m.fields) {
    const a = new Float32Array(cols * rows);
    for (let r = 0; r < rows; ++r)
      for (let c = 0; c < cols; ++c) {
        const at = r * m.row_stride + c * m.cell_stride + f.offset;
        a[r * cols + c] = f.type === 1 ? dv.getUint8(at) : f.type === 7 ? dv.getFloat32(at, true) : NaN;
      }
    fields[f.name] = a;
  }
  const q = m.pose.orientation;
  return { cols, rows, res: m.cell_size.x, x0: m.pose.position.x, y0: m.pose.position.y, yaw: 2 * Math.atan2(q.z, q.w), fields };
}

// Rows grow upward in the world; the picture's top row is the grid's last.
function drawGrid(id, g, colour) {
  const img = new ImageData(g.cols, g.rows);
  for (let r = 0; r < g.rows; ++r)
    for (let c = 0; c < g.cols; ++c) {
      const [R, G, B] = colour(r * g.cols + c);
      const o = 4 * ((g.rows - 1 - r) * g.cols + c);
      img.data[o] = R; img.data[o + 1] = G; img.data[o + 2] = B; img.data[o + 3] = 255;
    }
  return drawScaled(id, img);
}

function drawScaled(id, img) {
  const canvas = document.getElementById(id);
  const off = new OffscreenCanvas(img.width, img.height);
  off.getContext("2d").putImageData(img, 0, 0);
  const ctx = canvas.getContext("2d");
  ctx.imageSmoothingEnabled = false;
  ctx.fillStyle = "#000";
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  const s = Math.min(canvas.width / img.width, canvas.height / img.height);
  ctx.drawImage(off, 0, 0, img.width * s, img.height * s);
  return s;
}

function hue(k) {
  const h = (k * 137.508) % 360, s = 0.75, l = 0.55;
  const f = (n) => { const a = s * Math.min(l, 1 - l), t = (n + h / 30) % 12; return 255 * (l - a * Math.max(-1, Math.min(t - 3, 9 - t, 1))); };
  return [f(0), f(8), f(4)];
}

function drawSemantic() {
  const g = state.grids.semantic || state.grids.occupancy;
  if (!g) return;
  const occ = state.grids.occupancy && state.grids.occupancy.cols === g.cols ? state.grids.occupancy.fields.occupancy : null;
  const cat = state.grids.semantic ? state.grids.semantic.fields.category : null;
  let floor = 0;
  const s = drawGrid("semantic", g, (i) => {
    if (cat && cat[i] !== 255) return hue(cat[i]);
    const o = occ ? occ[i] : 255;
    if (o === 0) ++floor;
    return o === 0 ? [150, 150, 150] : o === 100 ? [40, 40, 48] : [8, 8, 10];
  });
  const canvas = document.getElementById("semantic");
  view.semanticFloorShare = (floor * s * s) / (canvas.width * canvas.height);  // the panel's share the floor's cells fill
  overlay("semantic", g);
  view.drawn.semantic++;
}

function viridis(t) {
  const stops = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  const x = Math.max(0, Math.min(1, t)) * (stops.length - 1), i = Math.min(stops.length - 2, Math.floor(x)), f = x - i;
  return stops[i].map((a, k) => a + f * (stops[i + 1][k] - a));
}

function drawBelief() {
  const g = state.grids.belief || state.grids.loss;
  if (!g) return;
  let v = g.fields.probability, name = "the agent's belief";
  if (!v) {  // a loss map: lower loss is likelier
    const loss = g.fields.loss;
    let lo = Infinity, hi = -Infinity;
    for (const x of loss) if (isFinite(x)) { lo = Math.min(lo, x); hi = Math.max(hi, x); }
    v = loss.map((x) => (hi > lo ? (hi - x) / (hi - lo) : 0));
    name = "the DAF loss map (lower loss drawn as likelier)";
  } else {
    let hi = 0;
    for (const x of v) hi = Math.max(hi, x);
    v = v.map((x) => (hi > 0 ? Math.sqrt(x / hi) : 0));  // square root: the tails stay visible
    name = "the agent's belief (square root of the probability, scaled to its peak)";
  }
  document.getElementById("belief_caption").textContent = "Where the object may be: " + name;
  drawGrid("belief", g, (i) => viridis(v[i]));
  overlay("belief", g);
  view.drawn.belief++;
}

// The path, the agent, the candidates and the true object over a map.
function overlay(id, g) {
  const canvas = document.getElementById(id), ctx = canvas.getContext("2d");
  const s = Math.min(canvas.width / g.cols, canvas.height / g.rows);
  const px = ([x, y]) => {
    const dx = x - g.x0, dy = y - g.y0, c = Math.cos(-g.yaw), n = Math.sin(-g.yaw);
    const u = (c * dx - n * dy) / g.res, w = (n * dx + c * dy) / g.res;
    return [u * s, (g.rows - w) * s];
  };
  if (state.path.length > 1) {
    ctx.strokeStyle = "#3af"; ctx.lineWidth = 2; ctx.beginPath();
    state.path.forEach((p, i) => { const [a, b] = px(p); i ? ctx.lineTo(a, b) : ctx.moveTo(a, b); });
    ctx.stroke();
  }
  for (const c of state.candidates) dot(ctx, px([c.x, c.y]), 4, "#f93");
  if (state.truth && state.truth.episode === state.episodeId) dot(ctx, px(state.truth.at), 6, "#2e4");
  if (state.pose) dot(ctx, px([state.pose.x, state.pose.y]), 5, "#fff");
}

function dot(ctx, [x, y], r, colour) {
  ctx.fillStyle = colour; ctx.beginPath(); ctx.arc(x, y, r, 0, 2 * Math.PI); ctx.fill();
}

(function colorbar() {
  const c = document.getElementById("colorbar"), ctx = c.getContext("2d");
  for (let x = 0; x < c.width; ++x) {
    const [r, g, b] = viridis(x / (c.width - 1));
    ctx.fillStyle = `rgb(${r},${g},${b})`;
    ctx.fillRect(x, 0, 1, c.height);
  }
})();
