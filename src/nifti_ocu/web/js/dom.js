// Small DOM and formatting helpers. Text always goes in through textContent.

export function el(tag, className, text) {
  const e = document.createElement(tag);
  if (className) e.className = className;
  if (text !== undefined && text !== null) e.textContent = String(text);
  return e;
}

// Arguments of a task or step, compactly: ["car", "behind"] -> "car behind",
// {object: "car1"} -> "object=car1".
export function formatArgs(args) {
  if (args === undefined || args === null || args === "") return "";
  if (Array.isArray(args)) return args.map(formatValue).join(" ");
  if (typeof args === "object") {
    return Object.entries(args).map(([k, v]) => `${k}=${formatValue(v)}`).join(" ");
  }
  return String(args);
}

function formatValue(v) {
  if (typeof v === "number") return Number.isInteger(v) ? String(v) : v.toFixed(2);
  if (typeof v === "string") return v;
  if (Array.isArray(v)) return "[" + v.map(formatValue).join(", ") + "]";
  return JSON.stringify(v);
}

// mm:ss of a time in seconds (ROS time), or of the clock when there is none.
export function formatClock(seconds) {
  let t = Number(seconds);
  if (!Number.isFinite(t) || t <= 0) t = Date.now() / 1000;
  const s = Math.floor(t) % 3600;
  return `${String(Math.floor(s / 60)).padStart(2, "0")}:${String(s % 60).padStart(2, "0")}`;
}
