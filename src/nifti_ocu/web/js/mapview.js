// The map canvas: tiled layer images, graph, robot, trail, path, frontiers,
// objects, waypoint; pan (drag), zoom (wheel), follow the robot.
// View: a map_info for the map layer fits the whole map until the operator
// pans or zooms; follow (on by default) centres the robot, at FOLLOW_SCALE
// when it starts, then at whatever zoom the operator picks.

const FOLLOW_SCALE = 20;      // px/m when follow is switched on
const MIN_SCALE = 0.5;
const MAX_SCALE = 400;
const DRAG_PX = 4;            // a press moving less than this is a click
const ROBOT_LENGTH_M = 0.6;

export const COLORS = {
  background: "#15191f",
  edge: "rgba(40, 60, 90, 0.55)",
  approach: "#00897b",
  regionText: "#ffffff",
  halo: "rgba(0, 0, 0, 0.85)",
  trail: "#ff9800",
  path: "#d500f9",
  frontier: "#00c853",
  object: "#ffd600",
  selected: "#00e5ff",
  robot: "#2979ff",
  waypoint: "#ff1744",
};

// One layer image (map or regions), filled tile by tile.
class Layer {
  constructor(info) {
    this.info = info;
    this.canvas = document.createElement("canvas");
    this.canvas.width = info.width;
    this.canvas.height = info.height;
    this.ctx = this.canvas.getContext("2d");
    this.chain = Promise.resolve();   // tiles are drawn in arrival order
  }
}

export class MapView {
  // callbacks: onClick(x, y, objectId) for a press without drag,
  // onFollowChange(on), onDraw()
  constructor(canvas, callbacks) {
    this.canvas = canvas;
    this.ctx = canvas.getContext("2d");
    this.cb = callbacks;
    this.layers = {};
    this.pose = null;
    this.trail = [];
    this.graph = null;
    this.path = [];
    this.frontiers = [];
    this.objects = [];
    this.selection = null;
    this.waypoint = null;       // {x, y, label}
    this.view = { x: 0, y: 0, scale: FOLLOW_SCALE };
    this.follow = true;
    this.userMoved = false;     // the operator panned or zoomed
    this.followZoomSet = false; // follow has set its zoom once
    this.needsFit = false;
    this.cssW = 0;
    this.cssH = 0;
    this.dirty = true;
    this.frame = null;
    this._bindInput();
    new ResizeObserver(() => this._resize()).observe(canvas);
    this._resize();
  }

  // ---- coordinates (CSS px relative to the canvas' top-left) ----

  worldToCanvas(x, y) {
    const v = this.view;
    return [this.cssW / 2 + (x - v.x) * v.scale, this.cssH / 2 - (y - v.y) * v.scale];
  }

  canvasToWorld(px, py) {
    const v = this.view;
    return [v.x + (px - this.cssW / 2) / v.scale, v.y - (py - this.cssH / 2) / v.scale];
  }

  // ---- data ----

  setMapInfo(info) {
    this.layers[info.layer] = new Layer(info);
    if (info.layer === "map" && !this.userMoved) this.needsFit = true;
    this.invalidate();
  }

  // A tile frame: decode the PNG, then draw it into its layer if that layer
  // has not been replaced meanwhile. Returns a promise.
  addTile(h, payload) {
    const layer = this.layers[h.layer];
    if (!layer) return Promise.resolve(false);
    const decoding = createImageBitmap(new Blob([payload], { type: "image/png" }));
    layer.chain = layer.chain.then(() => decoding).then((bitmap) => {
      if (this.layers[h.layer] !== layer) { bitmap.close(); return false; }
      const top = layer.info.height - h.y0 - h.h;
      layer.ctx.clearRect(h.x0, top, h.w, h.h);
      layer.ctx.drawImage(bitmap, h.x0, top);
      bitmap.close();
      this.invalidate();
      return true;
    }, () => false);
    return layer.chain;
  }

  setPose(p) { this.pose = p; this.invalidate(); }
  setTrail(points) { this.trail = points || []; this.invalidate(); }
  setGraph(g) { this.graph = g; this.invalidate(); }
  setPath(points) { this.path = points || []; this.invalidate(); }
  setFrontiers(points) { this.frontiers = points || []; this.invalidate(); }
  setObjects(list) { this.objects = list || []; this.invalidate(); }
  setSelection(id) { this.selection = id; this.invalidate(); }
  setWaypoint(wp) { this.waypoint = wp; this.invalidate(); }

  setFollow(on) {
    if (on === this.follow) return;
    this.follow = on;
    if (on) {
      this.view.scale = FOLLOW_SCALE;
      this.followZoomSet = true;
      this.userMoved = true;
    }
    this.cb.onFollowChange?.(on);
    this.invalidate();
  }

  // Show the whole map (stops following).
  fitMap() {
    this.setFollow(false);
    this.userMoved = true;
    this.needsFit = true;
    this.invalidate();
  }

  // The object box under a canvas point (CSS px), or null.
  objectAt(px, py) {
    const [wx, wy] = this.canvasToWorld(px, py);
    const margin = 5 / this.view.scale;   // a few pixels of slack for small boxes
    for (let i = this.objects.length - 1; i >= 0; i--) {
      const o = this.objects[i];
      const c = Math.cos(o.yaw || 0), s = Math.sin(o.yaw || 0);
      const dx = wx - o.x, dy = wy - o.y;
      const u = dx * c + dy * s, w = -dx * s + dy * c;
      if (Math.abs(u) <= (o.length || 0) / 2 + margin && Math.abs(w) <= (o.width || 0) / 2 + margin) {
        return o.id;
      }
    }
    return null;
  }

  // ---- view ----

  _fit() {
    const layer = this.layers.map;
    if (!layer || this.cssW < 2 || this.cssH < 2) return;
    const { width, height, resolution, origin } = layer.info;
    const wm = width * resolution, hm = height * resolution;
    this.view.scale = clamp(0.95 * Math.min(this.cssW / wm, this.cssH / hm), MIN_SCALE, MAX_SCALE);
    this.view.x = origin[0] + wm / 2;
    this.view.y = origin[1] + hm / 2;
    this.needsFit = false;
  }

  _resize() {
    const r = this.canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    this.cssW = r.width;
    this.cssH = r.height;
    this.canvas.width = Math.max(1, Math.round(r.width * dpr));
    this.canvas.height = Math.max(1, Math.round(r.height * dpr));
    this.invalidate();
  }

  _bindInput() {
    const c = this.canvas;
    let press = null;
    c.addEventListener("pointerdown", (e) => {
      if (e.button !== 0) return;
      press = { id: e.pointerId, x: e.offsetX, y: e.offsetY, vx: this.view.x, vy: this.view.y, drag: false };
      c.setPointerCapture(e.pointerId);
    });
    c.addEventListener("pointermove", (e) => {
      if (!press || e.pointerId !== press.id) return;
      const dx = e.offsetX - press.x, dy = e.offsetY - press.y;
      if (!press.drag && Math.hypot(dx, dy) < DRAG_PX) return;
      if (!press.drag) {
        press.drag = true;
        c.classList.add("dragging");
        this.userMoved = true;
        this.setFollow(false);
        // follow may have moved the view centre since the press
        press.vx = this.view.x;
        press.vy = this.view.y;
      }
      this.view.x = press.vx - dx / this.view.scale;
      this.view.y = press.vy + dy / this.view.scale;
      this.invalidate();
    });
    const end = (e, cancelled) => {
      if (!press || e.pointerId !== press.id) return;
      const wasDrag = press.drag;
      press = null;
      c.classList.remove("dragging");
      if (wasDrag || cancelled) return;
      const [x, y] = this.canvasToWorld(e.offsetX, e.offsetY);
      this.cb.onClick?.(x, y, this.objectAt(e.offsetX, e.offsetY));
    };
    c.addEventListener("pointerup", (e) => end(e, false));
    c.addEventListener("pointercancel", (e) => end(e, true));
    c.addEventListener("wheel", (e) => {
      e.preventDefault();
      const factor = Math.exp(-e.deltaY * (e.deltaMode === 1 ? 0.05 : 0.0015));
      this.zoom(factor, e.offsetX, e.offsetY);
    }, { passive: false });
  }

  // Zoom by factor keeping the world point under (px, py) fixed; while
  // following, zoom about the robot (the centre) instead.
  zoom(factor, px, py) {
    const v = this.view;
    const scale = clamp(v.scale * factor, MIN_SCALE, MAX_SCALE);
    if (!this.follow) {
      const [wx, wy] = this.canvasToWorld(px, py);
      v.scale = scale;
      const [nx, ny] = this.canvasToWorld(px, py);
      v.x += wx - nx;
      v.y += wy - ny;
    } else {
      v.scale = scale;
    }
    this.userMoved = true;
    this.followZoomSet = true;
    this.needsFit = false;
    this.invalidate();
  }

  // ---- drawing ----

  invalidate() {
    this.dirty = true;
    if (this.frame === null) this.frame = requestAnimationFrame(() => this._draw());
  }

  _draw() {
    this.frame = null;
    if (!this.dirty) return;
    this.dirty = false;
    const following = this.follow && this.pose;
    if (this.needsFit && !following) this._fit();
    if (following) {
      if (!this.followZoomSet) this.view.scale = FOLLOW_SCALE;
      this.followZoomSet = true;
      this.view.x = this.pose.x;
      this.view.y = this.pose.y;
    }
    const ctx = this.ctx;
    const dpr = this.canvas.width / Math.max(1, this.cssW);
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = COLORS.background;
    ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    this._drawLayer(this.layers.map, false);
    this._drawLayer(this.layers.regions, true);
    this._drawEdges();
    this._drawFrontiers();
    this._drawPolyline(this.trail, COLORS.trail, 2);
    this._drawPolyline(this.path, COLORS.path, 3);
    this._drawNodes();
    this._drawObjects();
    this._drawWaypoint();
    this._drawRobot();
    this.cb.onDraw?.();
  }

  // Layer image: pixel (px, py) is cell corner (px, height - py) of the grid.
  _drawLayer(layer, smooth) {
    if (!layer) return;
    const { height, resolution, origin } = layer.info;
    const ctx = this.ctx;
    ctx.save();
    const [sx, sy] = this.worldToCanvas(origin[0], origin[1]);
    const s = this.view.scale;
    ctx.translate(sx, sy);
    ctx.scale(s, -s);
    ctx.rotate(origin[2] || 0);
    ctx.scale(resolution, -resolution);
    ctx.translate(0, -height);
    ctx.imageSmoothingEnabled = smooth && s * resolution < 2;
    ctx.drawImage(layer.canvas, 0, 0);
    ctx.restore();
  }

  _drawPolyline(points, color, width) {
    if (!points || points.length < 2) return;
    const ctx = this.ctx;
    ctx.beginPath();
    points.forEach((p, i) => {
      const [x, y] = this.worldToCanvas(p[0], p[1]);
      if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
    });
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.lineJoin = "round";
    ctx.lineCap = "round";
    ctx.stroke();
  }

  _nodeMap() {
    const m = new Map();
    for (const n of this.graph?.nodes || []) m.set(n.id, n);
    return m;
  }

  _drawEdges() {
    if (!this.graph) return;
    const nodes = this._nodeMap();
    const ctx = this.ctx;
    ctx.beginPath();
    for (const [a, b] of this.graph.edges || []) {
      const na = nodes.get(a), nb = nodes.get(b);
      if (!na || !nb) continue;
      const [x1, y1] = this.worldToCanvas(na.x, na.y);
      const [x2, y2] = this.worldToCanvas(nb.x, nb.y);
      ctx.moveTo(x1, y1);
      ctx.lineTo(x2, y2);
    }
    ctx.strokeStyle = COLORS.edge;
    ctx.lineWidth = 1;
    ctx.stroke();
  }

  _drawNodes() {
    if (!this.graph) return;
    const ctx = this.ctx;
    for (const n of this.graph.nodes || []) {
      if (n.kind !== "approach") continue;
      const [x, y] = this.worldToCanvas(n.x, n.y);
      const r = 4;
      ctx.beginPath();
      ctx.moveTo(x, y - r); ctx.lineTo(x + r, y); ctx.lineTo(x, y + r); ctx.lineTo(x - r, y);
      ctx.closePath();
      ctx.fillStyle = COLORS.approach;
      ctx.fill();
      ctx.strokeStyle = "#ffffff";
      ctx.lineWidth = 1;
      ctx.stroke();
    }
    ctx.font = "bold 12px system-ui, sans-serif";
    ctx.textAlign = "center";
    ctx.textBaseline = "middle";
    for (const n of this.graph.nodes || []) {
      if (n.kind !== "region") continue;
      const [x, y] = this.worldToCanvas(n.x, n.y);
      haloText(ctx, String(n.id), x, y, COLORS.regionText);
    }
  }

  _drawFrontiers() {
    const ctx = this.ctx;
    ctx.strokeStyle = COLORS.frontier;
    ctx.lineWidth = 2;
    for (const f of this.frontiers) {
      const [x, y] = this.worldToCanvas(f[0], f[1]);
      // size is taken as a count of frontier cells: radius grows with its root
      const r = clamp(2 + Math.sqrt(Math.max(0, f[2] || 0)), 3, 14);
      ctx.beginPath();
      ctx.arc(x, y, r, 0, 2 * Math.PI);
      ctx.stroke();
    }
  }

  _drawObjects() {
    const ctx = this.ctx;
    const s = this.view.scale;
    ctx.font = "12px system-ui, sans-serif";
    ctx.textAlign = "left";
    ctx.textBaseline = "bottom";
    for (const o of this.objects) {
      const selected = o.id === this.selection;
      const [x, y] = this.worldToCanvas(o.x, o.y);
      const l = Math.max(4, (o.length || 0) * s), w = Math.max(4, (o.width || 0) * s);
      ctx.save();
      ctx.translate(x, y);
      ctx.rotate(-(o.yaw || 0));   // screen y points down
      ctx.fillStyle = selected ? "rgba(0, 229, 255, 0.25)" : "rgba(255, 214, 0, 0.18)";
      ctx.fillRect(-l / 2, -w / 2, l, w);
      ctx.strokeStyle = COLORS.halo;
      ctx.lineWidth = selected ? 5 : 4;
      ctx.strokeRect(-l / 2, -w / 2, l, w);
      ctx.strokeStyle = selected ? COLORS.selected : COLORS.object;
      ctx.lineWidth = selected ? 3 : 2;
      ctx.strokeRect(-l / 2, -w / 2, l, w);
      ctx.restore();
      const label = [o.id, o.label, o.color].filter((t) => t !== undefined && t !== null && t !== "").join(" ");
      const top = y - Math.hypot(l, w) / 2 - 3;
      haloText(ctx, label, x - Math.hypot(l, w) / 2, top, selected ? COLORS.selected : COLORS.object);
    }
  }

  _drawWaypoint() {
    const wp = this.waypoint;
    if (!wp) return;
    const ctx = this.ctx;
    const [x, y] = this.worldToCanvas(wp.x, wp.y);
    ctx.beginPath();
    ctx.arc(x, y, 8, 0, 2 * Math.PI);
    ctx.moveTo(x - 13, y); ctx.lineTo(x + 13, y);
    ctx.moveTo(x, y - 13); ctx.lineTo(x, y + 13);
    ctx.strokeStyle = COLORS.halo;
    ctx.lineWidth = 5;
    ctx.stroke();
    ctx.strokeStyle = COLORS.waypoint;
    ctx.lineWidth = 2.5;
    ctx.stroke();
    if (wp.label) {
      ctx.font = "bold 13px system-ui, sans-serif";
      ctx.textAlign = "left";
      ctx.textBaseline = "middle";
      haloText(ctx, wp.label, x + 16, y, "#ffffff");
    }
  }

  _drawRobot() {
    const p = this.pose;
    if (!p) return;
    const ctx = this.ctx;
    const len = Math.max(20, ROBOT_LENGTH_M * this.view.scale);   // visible when zoomed out
    const [x, y] = this.worldToCanvas(p.x, p.y);
    ctx.save();
    ctx.translate(x, y);
    ctx.rotate(-(p.yaw || 0));
    ctx.beginPath();
    ctx.moveTo(len * 0.6, 0);
    ctx.lineTo(-len * 0.4, len * 0.3);
    ctx.lineTo(-len * 0.4, -len * 0.3);
    ctx.closePath();
    ctx.fillStyle = COLORS.robot;
    ctx.fill();
    ctx.strokeStyle = "#ffffff";
    ctx.lineWidth = 2;
    ctx.stroke();
    ctx.restore();
  }
}

function haloText(ctx, text, x, y, color) {
  ctx.lineWidth = 3;
  ctx.strokeStyle = COLORS.halo;
  ctx.lineJoin = "round";
  ctx.strokeText(text, x, y);
  ctx.fillStyle = color;
  ctx.fillText(text, x, y);
}

function clamp(v, lo, hi) {
  return Math.min(hi, Math.max(lo, v));
}
