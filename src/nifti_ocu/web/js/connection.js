// Websocket to the OCU node: JSON text messages, binary frames
// [uint32 LE N][N bytes JSON header][payload], reconnect with backoff.

const BACKOFF_MIN_MS = 500;
const BACKOFF_MAX_MS = 5000;

// Split a binary frame into its JSON header and payload bytes.
export function parseFrame(buffer) {
  if (buffer.byteLength < 4) throw new Error("binary frame shorter than its length field");
  const n = new DataView(buffer).getUint32(0, true);
  if (4 + n > buffer.byteLength) throw new Error("binary frame header longer than the frame");
  const header = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, 4, n)));
  return { header, payload: new Uint8Array(buffer, 4 + n) };
}

// Build a binary frame from a header object and payload bytes.
export function buildFrame(header, payload) {
  const head = new TextEncoder().encode(JSON.stringify(header));
  const bytes = payload instanceof Uint8Array ? payload : new Uint8Array(payload);
  const out = new Uint8Array(4 + head.length + bytes.length);
  new DataView(out.buffer).setUint32(0, head.length, true);
  out.set(head, 4);
  out.set(bytes, 4 + head.length);
  return out;
}

// The websocket URL: same host, /ws, carrying the page's ?token= if it has one
// (otherwise the ocu_token cookie set by the server goes with the request).
export function socketUrl(loc = window.location) {
  const scheme = loc.protocol === "https:" ? "wss:" : "ws:";
  const token = new URLSearchParams(loc.search).get("token");
  const query = token ? "?token=" + encodeURIComponent(token) : "";
  return `${scheme}//${loc.host}/ws${query}`;
}

export class Connection {
  // handlers: onMessage(msg), onBinary(header, payload), onState(state) where
  // state is "connected", "reconnecting" or "disconnected"; onSent(record).
  constructor(url, handlers) {
    this.url = url;
    this.h = handlers;
    this.ws = null;
    this.nextId = 1;
    this.backoff = BACKOFF_MIN_MS;
    this.timer = null;
    this.everConnected = false;
    this.connected = false;
  }

  start() {
    this._open();
  }

  _open() {
    this.timer = null;
    let ws;
    try {
      ws = new WebSocket(this.url);
    } catch (e) {
      this._scheduleReconnect();
      return;
    }
    ws.binaryType = "arraybuffer";
    this.ws = ws;
    ws.onopen = () => {
      this.connected = true;
      this.everConnected = true;
      this.backoff = BACKOFF_MIN_MS;
      this.h.onState("connected");
    };
    ws.onmessage = (ev) => this._receive(ev.data);
    ws.onclose = () => {
      if (this.ws !== ws) return;
      this.ws = null;
      this.connected = false;
      this.h.onState(this.everConnected ? "reconnecting" : "disconnected");
      this._scheduleReconnect();
    };
    // An error is always followed by close; nothing to do here.
    ws.onerror = () => {};
  }

  _scheduleReconnect() {
    if (this.timer !== null) return;
    const delay = this.backoff;
    this.backoff = Math.min(this.backoff * 2, BACKOFF_MAX_MS);
    this.timer = setTimeout(() => this._open(), delay);
  }

  _receive(data) {
    try {
      if (typeof data === "string") {
        this.h.onMessage(JSON.parse(data));
      } else {
        const { header, payload } = parseFrame(data);
        this.h.onBinary(header, payload);
      }
    } catch (e) {
      this.h.onBadMessage?.(String(e && e.message ? e.message : e));
    }
  }

  // Send a text message; returns its id, or null when not connected.
  send(msg) {
    if (!this.ws || this.ws.readyState !== WebSocket.OPEN) return null;
    const out = { ...msg, id: this.nextId++ };
    this.ws.send(JSON.stringify(out));
    this.h.onSent?.(out);
    return out.id;
  }

  // Send a binary frame; the header gets the id. Returns the id or null.
  sendBinary(header, payload) {
    if (!this.ws || this.ws.readyState !== WebSocket.OPEN) return null;
    const head = { ...header, id: this.nextId++ };
    this.ws.send(buildFrame(head, payload));
    this.h.onSent?.({ ...head, bytes: payload.byteLength });
    return head.id;
  }
}
