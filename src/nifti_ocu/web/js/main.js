// Wiring: connection -> views and panels; operator input -> commands;
// window.ocu hooks for automated tests.

import { Connection, socketUrl } from "./connection.js";
import { MapView, COLORS } from "./mapview.js";
import { CameraView } from "./camera.js";
import { PlanPanel, DialoguePanel, statusLine } from "./panels.js";
import { Operator } from "./operator.js";
import { Recorder } from "./talk.js";

const $ = (sel) => document.querySelector(sel);
const SENT_KEPT = 50;
const MIN_SPEECH_S = 0.3;

const state = {
  pose: null, plan: null, dialogue: null, objects: null, graph: null,
  path: null, frontiers: null, status: null, hello: null,
};
const stats = { messages: 0, tiles: 0, camera_frames: 0, last_camera_ms: 0, map_draws: 0 };
const sent = [];

// ---- views ----

const mapView = new MapView($("#map"), {
  onDraw: () => { stats.map_draws++; },
  onClick: (x, y, objectId) => operator.clickMap(x, y, objectId),
  onFollowChange: (on) => showFollow(on),
});
const camera = new CameraView($("#camera"), {
  onFrameDrawn: () => { stats.camera_frames++; stats.last_camera_ms = Date.now(); },
  onSelect: (id) => operator.select(id),
});
const planPanel = new PlanPanel($("#plan"));
const dialoguePanel = new DialoguePanel($("#dialogue"));

// ---- connection ----

const conn = new Connection(socketUrl(), {
  onState: showConnection,
  onMessage: handleMessage,
  onBinary: handleBinary,
  onBadMessage: (why) => operator.notice(`unreadable message from the server: ${why}`, "error"),
  onSent: (msg) => {
    sent.push({ ...msg, t: Date.now() });
    if (sent.length > SENT_KEPT) sent.splice(0, sent.length - SENT_KEPT);
  },
});

const operator = new Operator(conn, mapView, {
  selection: $("#selection"), hint: $("#hint"), notice: $("#notice"),
});

function showConnection(s) {
  const c = $("#conn");
  c.textContent = s === "connected" ? "connected" : s === "reconnecting" ? "reconnecting…" : "disconnected";
  c.className = s === "connected" ? "ok" : s;
}

function handleMessage(msg) {
  stats.messages++;
  switch (msg.type) {
    case "hello":
      state.hello = msg;
      applyHello(msg);
      break;
    case "map_info":
      mapView.setMapInfo(msg);
      break;
    case "pose":
      state.pose = msg;
      mapView.setPose(msg);
      showStatus();
      break;
    case "trail":
      mapView.setTrail(msg.points);
      break;
    case "graph":
      state.graph = msg;
      mapView.setGraph(msg);
      break;
    case "objects":
      state.objects = msg;
      mapView.setObjects(msg.objects);
      operator.setObjects(msg.objects);
      break;
    case "path":
      state.path = msg;
      mapView.setPath(msg.points);
      break;
    case "frontiers":
      state.frontiers = msg;
      mapView.setFrontiers(msg.points);
      break;
    case "plan":
      state.plan = msg;
      planPanel.render(msg);
      break;
    case "dialogue":
      state.dialogue = msg;
      dialoguePanel.render(msg);
      break;
    case "status":
      state.status = msg;
      showStatus();
      break;
    case "ack":
      operator.onAck(msg);
      break;
    case "recognized":
      showRecognized(msg);
      break;
    case "error":
      operator.onError(msg);
      break;
    default:
      break;   // unknown types are ignored: the server may be newer
  }
}

function handleBinary(header, payload) {
  stats.messages++;
  if (header.type === "tile") {
    stats.tiles++;
    mapView.addTile(header, payload);
  } else if (header.type === "camera") {
    camera.addFrame(header, payload);
  }
}

function applyHello(h) {
  const input = $("#utterance");
  if (Number.isInteger(h.max_text) && h.max_text > 0) input.maxLength = h.max_text;
  operator.setGrace(Number(h.click_grace_s));
  if (Number.isFinite(h.direct_step_m)) {
    for (const d of ["forward", "back", "left", "right"]) {
      $(`#btn-${d}`).title = `move ${d} ${h.direct_step_m} m`;
    }
  }
}

function showStatus() {
  const s = $("#status");
  s.textContent = statusLine(state.status, state.pose);
  s.title = state.status?.line || "";
}

function showRecognized(msg) {
  const r = $("#recognized");
  const conf = typeof msg.confidence === "number" ? ` (confidence ${msg.confidence.toFixed(2)})` : "";
  if (msg.accepted) {
    r.textContent = `heard: ${msg.text}${conf}`;
    r.className = "ok";
  } else {
    const what = msg.message || msg.text || "nothing recognized";
    r.textContent = `not understood: ${what}${msg.message && msg.text ? ` (heard "${msg.text}")` : ""}${conf}`;
    r.className = "bad";
  }
}

// ---- operator input ----

const input = $("#utterance");

function sendUtterance() {
  const text = input.value.trim();
  if (!text) return;
  if (operator.say(text) !== null) input.value = "";
}

input.addEventListener("keydown", (e) => {
  if (e.key === "Enter" && !e.isComposing) {
    e.preventDefault();
    sendUtterance();
  }
});
input.addEventListener("focus", () => operator.holdWaypoint());
input.addEventListener("input", () => operator.holdWaypoint());
$("#send").addEventListener("click", sendUtterance);

for (const name of ["explore", "stop", "resume"]) {
  $(`#btn-${name}`).addEventListener("click", () => operator.button(name));
}
for (const d of ["forward", "back", "left", "right"]) {
  $(`#btn-${d}`).addEventListener("click", () => operator.direct(d));
}

function showFollow(on) {
  const b = $("#btn-follow");
  b.classList.toggle("on", on);
  b.setAttribute("aria-pressed", String(on));
}
$("#btn-follow").addEventListener("click", () => mapView.setFollow(!mapView.follow));
showFollow(mapView.follow);
$("#btn-fit").addEventListener("click", () => mapView.fitMap());

// ---- push-to-talk ----

const recorder = new Recorder("/static/js/recorder-worklet.js");
const ptt = $("#ptt");
let talking = false;

function talkStart() {
  if (talking) return;
  talking = true;
  operator.holdWaypoint();
  ptt.classList.add("active");
  $("#recognized").textContent = "listening…";
  $("#recognized").className = "";
  recorder.start().catch((e) => {
    talking = false;
    ptt.classList.remove("active");
    $("#recognized").textContent = "";
    operator.notice(`cannot record: ${e && e.message ? e.message : e}`, "error");
  });
}

async function talkStop() {
  if (!talking) return;
  talking = false;
  ptt.classList.remove("active");
  const result = await recorder.stop();
  if (!result || result.seconds < MIN_SPEECH_S) {
    $("#recognized").textContent = "";
    if (result) operator.notice("too short: hold Talk while you speak", "info");
    return;
  }
  $("#recognized").textContent = `recognizing ${result.seconds.toFixed(1)} s…`;
  operator.recognize(result.wav);
}

ptt.addEventListener("pointerdown", (e) => {
  if (e.button !== 0) return;
  e.preventDefault();
  talkStart();
});
ptt.addEventListener("pointerup", talkStop);
ptt.addEventListener("pointerleave", talkStop);
ptt.addEventListener("pointercancel", talkStop);
ptt.addEventListener("contextmenu", (e) => e.preventDefault());
window.addEventListener("blur", talkStop);

// Space bar holds push-to-talk unless typing; Escape clears the waypoint.
const typing = () => {
  const a = document.activeElement;
  return a && (a.tagName === "INPUT" || a.tagName === "TEXTAREA" || a.isContentEditable);
};
document.addEventListener("keydown", (e) => {
  if (e.key === "Escape") {
    operator.clearWaypoint();
    return;
  }
  if (e.code === "Space" && !typing()) {
    e.preventDefault();   // also keeps a focused button from being pressed
    if (!e.repeat) talkStart();
  }
});
document.addEventListener("keyup", (e) => {
  if (e.code === "Space" && !typing()) {
    e.preventDefault();
    talkStop();
  }
});

// ---- test hooks ----

window.ocu = {
  get connected() { return conn.connected; },
  stats,
  state,
  sent,
  get selection() { return operator.selection; },
  get pending_point() { return operator.point ? [operator.point[0], operator.point[1]] : null; },
  style: Object.freeze({ ...COLORS }),   // map colours, e.g. style.robot "#2979ff"
  worldToCanvas: (x, y) => mapView.worldToCanvas(x, y),
  canvasToWorld: (px, py) => mapView.canvasToWorld(px, py),
};

showConnection("disconnected");
showStatus();
conn.start();
