// What the operator is pointing at and saying: the selected object, the
// pending waypoint with its "go here" countdown, and the commands sent.

import { el } from "./dom.js";

const DEFAULT_GRACE_S = 2;

export class Operator {
  // conn: Connection; map: MapView; ui: {selection, hint, notice}
  constructor(conn, map, ui) {
    this.conn = conn;
    this.map = map;
    this.ui = ui;
    this.graceS = DEFAULT_GRACE_S;
    this.selection = null;
    this.point = null;          // [x, y] waiting for an utterance or the countdown
    this.deadline = null;       // ms timestamp when the point becomes "go here"
    this.ticker = null;
    this.objects = [];
    this.pendingAcks = new Map();
    this.noticeTimer = null;
    ui.selection.querySelector(".clear").addEventListener("click", () => this.select(null));
  }

  setGrace(seconds) {
    if (Number.isFinite(seconds) && seconds >= 0) this.graceS = seconds;
  }

  setObjects(list) {
    this.objects = list || [];
    this._showSelection();
  }

  // ---- selection ----

  select(id) {
    this.selection = id || null;
    this.map.setSelection(this.selection);
    this._showSelection();
  }

  _showSelection() {
    const chip = this.ui.selection;
    chip.hidden = !this.selection;
    if (!this.selection) return;
    const o = this.objects.find((x) => x.id === this.selection);
    const text = o ? [o.id, o.label, o.color].filter(Boolean).join(" ") : this.selection;
    chip.querySelector(".label").textContent = text;
  }

  // ---- waypoint ----

  // A map click: on an object selects it, elsewhere sets a waypoint that
  // becomes "go here" after the grace time unless the operator speaks first.
  clickMap(x, y, objectId) {
    if (objectId) {
      this.select(objectId);
      return;
    }
    this.point = [x, y];
    if (this.graceS <= 0) {
      this._goHere();
      return;
    }
    this.deadline = Date.now() + this.graceS * 1000;
    clearInterval(this.ticker);
    this.ticker = setInterval(() => this._tick(), 100);
    this._tick();
  }

  _tick() {
    if (this.deadline === null) return;
    const left = (this.deadline - Date.now()) / 1000;
    if (left <= 0) {
      this._goHere();
      return;
    }
    const s = Math.ceil(left);
    this.map.setWaypoint({ x: this.point[0], y: this.point[1], label: `${s} s` });
    this._hint(`going there in ${s} s — type or hold Talk to say what to do there (Esc cancels)`);
  }

  _goHere() {
    const [x, y] = this.point;
    this.clearWaypoint();
    this._send({ type: "click", x, y }, "go here");
  }

  // The operator starts typing or talking: the point waits for the utterance.
  holdWaypoint() {
    if (this.deadline === null) return;
    this._stopCountdown();
    this.map.setWaypoint({ x: this.point[0], y: this.point[1], label: "here" });
    this._hint("the point goes with what you say next (Esc clears it)");
  }

  clearWaypoint() {
    this._stopCountdown();
    this.point = null;
    this.map.setWaypoint(null);
    this._hint("");
  }

  _stopCountdown() {
    clearInterval(this.ticker);
    this.ticker = null;
    this.deadline = null;
  }

  // ---- commands ----

  // Fields that go with an utterance: the pending point, the selection.
  _context() {
    const extra = {};
    if (this.point) extra.point = [this.point[0], this.point[1]];
    if (this.selection) extra.object_id = this.selection;
    return extra;
  }

  say(text) {
    const id = this._send({ type: "say", text, ...this._context() }, "say");
    if (id !== null) this.clearWaypoint();
    return id;
  }

  recognize(wav) {
    const header = { type: "recognize", ...this._context() };
    const id = this.conn.sendBinary(header, wav);
    if (id === null) {
      this.notice("not connected: the recording was not sent", "error");
      return null;
    }
    this.pendingAcks.set(id, "speech");
    this.clearWaypoint();
    return id;
  }

  button(name) {
    if (name === "stop") this.clearWaypoint();
    return this._send({ type: "button", name }, name);
  }

  direct(direction) {
    return this._send({ type: "direct", direction }, `move ${direction}`);
  }

  _send(msg, what) {
    const id = this.conn.send(msg);
    if (id === null) {
      this.notice(`not connected: ${what} was not sent`, "error");
      return null;
    }
    this.pendingAcks.set(id, what);
    if (this.pendingAcks.size > 200) this.pendingAcks.delete(this.pendingAcks.keys().next().value);
    return id;
  }

  // ---- answers ----

  onAck(msg) {
    const what = this.pendingAcks.get(msg.id) || "command";
    this.pendingAcks.delete(msg.id);
    if (!msg.ok) this.notice(`${what} refused: ${msg.reason || "no reason given"}`, "error");
  }

  onError(msg) {
    this.notice(`server: ${msg.reason || "error"}`, "error");
  }

  notice(text, kind = "info") {
    const n = this.ui.notice;
    n.replaceChildren(el("span", kind, text));
    clearTimeout(this.noticeTimer);
    this.noticeTimer = setTimeout(() => n.replaceChildren(), 8000);
  }

  _hint(text) {
    this.ui.hint.textContent = text;
  }
}
