// Plan, dialogue and status panels, rebuilt from the latest messages.

import { el, formatArgs, formatClock } from "./dom.js";

// ---- plan ----

export class PlanPanel {
  constructor(root) {
    this.current = root.querySelector("#plan-current");
    this.queued = root.querySelector("#plan-queued");
    this.history = root.querySelector("#plan-history");
    this.render(null);
  }

  render(msg) {
    const plan = msg?.current || null;
    const cur = this.current;
    cur.replaceChildren();
    cur.dataset.task = plan ? String(plan.task ?? "") : "";
    cur.dataset.status = plan ? String(plan.status ?? "") : "";
    if (!plan) {
      cur.append(el("div", "empty", "no plan"));
    } else {
      cur.append(planHead(plan));
      if (plan.reason) cur.append(el("div", "reason", plan.reason));
      const steps = el("ol", "steps");
      for (const s of plan.steps || []) {
        const li = el("li", "step");
        li.dataset.status = String(s.status ?? "");
        li.append(el("span", "badge", s.status));
        li.append(el("span", "action", s.action));
        const args = formatArgs(s.arguments);
        if (args) li.append(el("span", "args", args));
        if (s.reason) li.append(el("span", "reason", s.reason));
        steps.append(li);
      }
      cur.append(steps);
    }
    fillList(this.queued, msg?.queued || [], (p) => planHead(p), "none");
    const history = (msg?.history || []).slice().reverse();   // newest first
    fillList(this.history, history, (p) => {
      const item = planHead(p);
      if (p.reason) item.append(el("span", "reason", p.reason));
      return item;
    }, "none yet");
  }
}

function planHead(p) {
  const head = el("div", "plan-head");
  head.dataset.status = String(p.status ?? "");
  head.append(el("span", "badge", p.status));
  head.append(el("span", "task", p.task));
  const args = formatArgs(p.arguments);
  if (args) head.append(el("span", "args", args));
  return head;
}

function fillList(list, items, make, emptyText) {
  list.replaceChildren();
  if (!items.length) {
    list.append(el("li", "empty", emptyText));
    return;
  }
  for (const p of items) {
    const li = el("li", "plan-item");
    li.dataset.status = String(p.status ?? "");
    li.append(make(p));
    list.append(li);
  }
}

// ---- dialogue ----

export class DialoguePanel {
  constructor(root) {
    this.list = root.querySelector("#turns");
    this.last = "";
  }

  render(msg) {
    const turns = msg?.turns || [];
    const key = JSON.stringify(turns);
    if (key === this.last) return;
    this.last = key;
    this.list.replaceChildren(...turns.map(renderTurn));
    this.list.scrollTop = this.list.scrollHeight;
  }
}

function renderTurn(t) {
  const speaker = t.speaker === "operator" ? "operator" : "robot";
  const div = el("div", `turn ${speaker}`);
  if (t.kind === "report") div.classList.add("report");
  if (t.kind === "error") div.classList.add("error");
  if (t.kind) div.dataset.kind = t.kind;
  const meta = el("div", "meta");
  meta.append(el("span", "time", formatClock(t.time)));
  meta.append(el("span", "who", speaker === "operator" ? "you" : "robot"));
  if (t.source === "speech") meta.append(el("span", "source", "spoken"));
  if (t.kind && t.kind !== "report") meta.append(el("span", "kind", t.kind));
  if (t.kind === "report") meta.append(el("span", "kind", "report"));
  div.append(meta);
  div.append(el("div", "text", t.text || (speaker === "operator" ? "(click on the map)" : "")));
  if (speaker === "operator" && t.interpretation) {
    const interp = typeof t.interpretation === "string" ? t.interpretation : JSON.stringify(t.interpretation);
    div.append(el("div", "interpretation", interp));
  }
  return div;
}

// ---- status line ----

export function statusLine(status, pose) {
  const parts = [];
  if (status) {
    const c = status.components || {};
    for (const name of ["slam", "navigation", "vision"]) {
      parts.push(`${name}: ${c[name] ? c[name] : "idle"}`);
    }
    parts.push(`planner ${status.planner ? "up" : "down"}`);
  } else {
    parts.push("no status yet");
  }
  if (pose) {
    const v = Math.abs(Number(pose.linear) || 0);
    const w = Number(pose.angular) || 0;
    parts.push(`speed ${v.toFixed(2)} m/s, ${w.toFixed(2)} rad/s`);
  }
  return parts.join("  ·  ");
}
