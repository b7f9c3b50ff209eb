// The camera canvas: newest JPEG with its detection boxes; a click in a box
// of a localized object selects that object.

const CAR_COLOR = "#ff9100";
const OTHER_COLOR = "#40c4ff";
const STALE_DRAW_MS = 500;   // draw an older frame anyway if nothing was drawn this long

export class CameraView {
  // callbacks: onSelect(objectId), onFrameDrawn()
  constructor(canvas, callbacks) {
    this.canvas = canvas;
    this.ctx = canvas.getContext("2d");
    this.cb = callbacks;
    this.bitmap = null;       // the drawn frame
    this.header = null;
    this.lastDrawMs = 0;
    this.decoding = false;
    this.fresh = false;       // a new frame waits to be drawn
    this.pending = null;      // newest frame waiting for the decoder
    this.frame = null;
    canvas.addEventListener("click", (e) => this._click(e));
    new ResizeObserver(() => this._resize()).observe(canvas);
    this._resize();
  }

  // A camera frame; decodes one at a time, keeping only the newest waiting.
  addFrame(header, payload) {
    this.pending = { header, blob: new Blob([payload], { type: "image/jpeg" }) };
    if (!this.decoding) this._decodeNext();
  }

  async _decodeNext() {
    const job = this.pending;
    this.pending = null;
    if (!job) return;
    this.decoding = true;
    let bitmap = null;
    try {
      bitmap = await createImageBitmap(job.blob);
    } catch (e) {
      bitmap = null;   // a broken JPEG: skip it
    }
    this.decoding = false;
    const newer = this.pending !== null;
    const starving = Date.now() - this.lastDrawMs > STALE_DRAW_MS;
    if (bitmap && (!newer || starving)) {
      this.bitmap?.close();
      this.bitmap = bitmap;
      this.header = job.header;
      this.fresh = true;
      this._schedule();
    } else {
      bitmap?.close();
    }
    if (this.pending) this._decodeNext();
  }

  _resize() {
    const r = this.canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    this.canvas.width = Math.max(1, Math.round(r.width * dpr));
    this.canvas.height = Math.max(1, Math.round(r.height * dpr));
    this._schedule();
  }

  _schedule() {
    if (this.frame !== null) return;
    this.frame = requestAnimationFrame(() => {
      this.frame = null;
      this._draw();
    });
  }

  // Where the JPEG lies on the canvas (CSS px): letterboxed, centred.
  _layout() {
    const cw = this.canvas.clientWidth, ch = this.canvas.clientHeight;
    const iw = this.header?.width || this.bitmap?.width || 1;
    const ih = this.header?.height || this.bitmap?.height || 1;
    const k = Math.min(cw / iw, ch / ih);
    return { k, ox: (cw - iw * k) / 2, oy: (ch - ih * k) / 2, iw, ih };
  }

  _draw() {
    const ctx = this.ctx;
    const dpr = this.canvas.width / Math.max(1, this.canvas.clientWidth);
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = "#000000";
    ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    if (!this.bitmap) {
      ctx.fillStyle = "#8a94a6";
      ctx.font = "14px system-ui, sans-serif";
      ctx.textAlign = "center";
      ctx.textBaseline = "middle";
      ctx.fillText("no camera image", this.canvas.clientWidth / 2, this.canvas.clientHeight / 2);
      return;
    }
    const { k, ox, oy, iw, ih } = this._layout();
    ctx.drawImage(this.bitmap, ox, oy, iw * k, ih * k);
    ctx.font = "12px system-ui, sans-serif";
    ctx.textAlign = "left";
    ctx.textBaseline = "bottom";
    for (const d of this.header.detections || []) {
      const [x, y, w, h] = d.box || [0, 0, 0, 0];
      const color = isCar(d) ? CAR_COLOR : OTHER_COLOR;
      const bx = ox + x * k, by = oy + y * k;
      ctx.lineWidth = 2;
      ctx.strokeStyle = color;
      ctx.strokeRect(bx, by, w * k, h * k);
      const conf = typeof d.confidence === "number" ? " " + d.confidence.toFixed(2) : "";
      const label = `${d.label || d.detector || "?"}${conf}${d.object_id ? " · " + d.object_id : ""}`;
      const tw = ctx.measureText(label).width + 6;
      const ty = by >= 16 ? by : by + 16;
      ctx.fillStyle = color;
      ctx.fillRect(bx - 1, ty - 16, tw, 16);
      ctx.fillStyle = "#000000";
      ctx.fillText(label, bx + 2, ty - 2);
    }
    if (this.fresh) {
      this.fresh = false;
      this.lastDrawMs = Date.now();
      this.cb.onFrameDrawn?.();
    }
  }

  _click(e) {
    if (!this.header) return;
    const { k, ox, oy } = this._layout();
    const ix = (e.offsetX - ox) / k, iy = (e.offsetY - oy) / k;
    // the smallest box containing the point wins
    let best = null, bestArea = Infinity;
    for (const d of this.header.detections || []) {
      if (!d.object_id) continue;
      const [x, y, w, h] = d.box || [0, 0, 0, 0];
      if (ix >= x && ix <= x + w && iy >= y && iy <= y + h && w * h < bestArea) {
        best = d;
        bestArea = w * h;
      }
    }
    if (best) this.cb.onSelect?.(best.object_id);
  }
}

function isCar(d) {
  return d.detector === "car" || d.label === "car";
}
