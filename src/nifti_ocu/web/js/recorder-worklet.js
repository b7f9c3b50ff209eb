// AudioWorklet processor: posts each block of input, mixed to mono, to the page.
class RecorderProcessor extends AudioWorkletProcessor {
  process(inputs) {
    const input = inputs[0];
    if (input && input.length) {
      const n = input[0].length;
      const mono = new Float32Array(n);
      for (const channel of input) {
        for (let i = 0; i < n; i++) mono[i] += channel[i];
      }
      if (input.length > 1) for (let i = 0; i < n; i++) mono[i] /= input.length;
      this.port.postMessage(mono, [mono.buffer]);
    }
    return true;
  }
}
registerProcessor("ocu-recorder", RecorderProcessor);
