// Push-to-talk recording: microphone -> mono float samples (AudioWorklet, or
// ScriptProcessorNode as a fallback) -> 16 kHz -> 16-bit PCM WAV bytes.

const TARGET_RATE = 16000;
const MAX_SECONDS = 60;      // 16 kHz 16-bit mono: about 1.9 MB, under the 2 MB limit
const TAIL_MS = 150;         // keep recording a moment after release

export class Recorder {
  constructor(workletUrl) {
    this.workletUrl = workletUrl;
    this.session = null;
  }

  get available() {
    return !!(navigator.mediaDevices && navigator.mediaDevices.getUserMedia &&
      (window.AudioContext || window.webkitAudioContext));
  }

  get recording() {
    return this.session !== null;
  }

  // Start recording; rejects when there is no microphone or no permission.
  start() {
    if (this.session) return this.session.ready;
    if (!this.available) {
      return Promise.reject(new Error("no microphone here (the browser needs https or localhost and a microphone)"));
    }
    const session = { chunks: [], samples: 0, rate: 0, released: false, parts: null };
    session.ready = this._open(session).catch((e) => {
      if (this.session === session) this.session = null;
      throw e;
    });
    this.session = session;
    return session.ready;
  }

  async _open(session) {
    const stream = await navigator.mediaDevices.getUserMedia({
      audio: { channelCount: 1, echoCancellation: false, noiseSuppression: false, autoGainControl: false },
    });
    const Ctx = window.AudioContext || window.webkitAudioContext;
    const ctx = new Ctx();
    const source = ctx.createMediaStreamSource(stream);
    const collect = (mono) => {
      if (session.samples >= MAX_SECONDS * ctx.sampleRate) return;
      session.chunks.push(mono);
      session.samples += mono.length;
    };
    let node;
    try {
      await ctx.audioWorklet.addModule(this.workletUrl);
      node = new AudioWorkletNode(ctx, "ocu-recorder");
      node.port.onmessage = (e) => collect(e.data);
    } catch (e) {
      node = ctx.createScriptProcessor(4096, 1, 1);
      node.onaudioprocess = (e) => collect(new Float32Array(e.inputBuffer.getChannelData(0)));
    }
    source.connect(node);
    node.connect(ctx.destination);   // outputs silence; keeps the node processing
    session.rate = ctx.sampleRate;
    session.parts = { stream, ctx, source, node };
    if (ctx.state === "suspended") await ctx.resume();
  }

  // Stop; resolves to {wav: Uint8Array, seconds} or null when nothing was recorded.
  async stop() {
    const session = this.session;
    if (!session) return null;
    this.session = null;
    try {
      await session.ready;
    } catch (e) {
      return null;
    }
    await new Promise((r) => setTimeout(r, TAIL_MS));
    const { stream, ctx, source, node } = session.parts;
    source.disconnect();
    node.disconnect();
    stream.getTracks().forEach((t) => t.stop());
    await ctx.close().catch(() => {});
    if (!session.samples) return null;
    const samples = resample(concat(session.chunks, session.samples), session.rate, TARGET_RATE);
    return { wav: encodeWav(samples, TARGET_RATE), seconds: samples.length / TARGET_RATE };
  }
}

function concat(chunks, total) {
  const out = new Float32Array(total);
  let at = 0;
  for (const c of chunks) {
    out.set(c.subarray(0, Math.min(c.length, total - at)), at);
    at += c.length;
    if (at >= total) break;
  }
  return out;
}

// Resample: averaging over each output sample's span when going down (a box
// low-pass against aliasing), linear interpolation when going up.
export function resample(input, fromRate, toRate) {
  if (fromRate === toRate) return input;
  const ratio = fromRate / toRate;
  const n = Math.floor(input.length / ratio);
  const out = new Float32Array(n);
  if (ratio > 1) {
    for (let i = 0; i < n; i++) {
      const a = Math.floor(i * ratio), b = Math.min(input.length, Math.floor((i + 1) * ratio));
      let sum = 0;
      for (let j = a; j < b; j++) sum += input[j];
      out[i] = b > a ? sum / (b - a) : 0;
    }
  } else {
    for (let i = 0; i < n; i++) {
      const p = i * ratio, j = Math.floor(p), f = p - j;
      out[i] = input[j] * (1 - f) + (input[Math.min(j + 1, input.length - 1)] || 0) * f;
    }
  }
  return out;
}

// 16-bit PCM mono WAV.
export function encodeWav(samples, rate) {
  const bytes = new Uint8Array(44 + samples.length * 2);
  const v = new DataView(bytes.buffer);
  const text = (at, s) => { for (let i = 0; i < s.length; i++) v.setUint8(at + i, s.charCodeAt(i)); };
  text(0, "RIFF");
  v.setUint32(4, 36 + samples.length * 2, true);
  text(8, "WAVE");
  text(12, "fmt ");
  v.setUint32(16, 16, true);         // fmt chunk size
  v.setUint16(20, 1, true);          // PCM
  v.setUint16(22, 1, true);          // mono
  v.setUint32(24, rate, true);
  v.setUint32(28, rate * 2, true);   // byte rate
  v.setUint16(32, 2, true);          // block align
  v.setUint16(34, 16, true);         // bits per sample
  text(36, "data");
  v.setUint32(40, samples.length * 2, true);
  for (let i = 0; i < samples.length; i++) {
    const s = Math.max(-1, Math.min(1, samples[i]));
    v.setInt16(44 + i * 2, s < 0 ? s * 0x8000 : s * 0x7fff, true);
  }
  return bytes;
}
