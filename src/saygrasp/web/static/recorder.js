// Push-to-talk: the microphone is opened while the button is held and closed when it is let go; the
// samples are written as a 16-bit mono WAV, which the server checks like any recording. WAV rather than
// MediaRecorder's WebM/Opus: the server's audio reader (libsndfile) reads WAV on every platform.

export const MAX_SECONDS = 59; // the server takes at most 60 s

export class Recorder {
  constructor() { this.chunks = []; this.rate = 48000; this.stream = null; }

  // Resolves once the microphone is open; rejects with the browser's error (NotAllowedError when the
  // user or the browser denied it, NotFoundError when there is none, TypeError outside a secure page).
  async start() {
    if (!navigator.mediaDevices || !navigator.mediaDevices.getUserMedia) {
      const err = new Error("this page has no microphone access (it needs http://127.0.0.1 or https)");
      err.name = "NoMediaDevices";
      throw err;
    }
    this.stream = await navigator.mediaDevices.getUserMedia({ audio: { channelCount: 1, echoCancellation: false } });
    this.context = new AudioContext();
    this.rate = this.context.sampleRate;
    const source = this.context.createMediaStreamSource(this.stream);
    // ScriptProcessor is deprecated but needs no extra module file and is in every browser.
    this.node = this.context.createScriptProcessor(4096, 1, 1);
    this.chunks = [];
    this.node.onaudioprocess = (e) => this.chunks.push(new Float32Array(e.inputBuffer.getChannelData(0)));
    source.connect(this.node);
    this.node.connect(this.context.destination);
    this.started = performance.now();
  }

  seconds() { return this.started ? (performance.now() - this.started) / 1000 : 0; }

  // Stops the microphone; the recording as a WAV Blob.
  async stop() {
    if (this.node) { this.node.disconnect(); this.node.onaudioprocess = null; }
    if (this.stream) this.stream.getTracks().forEach((t) => t.stop());
    if (this.context) await this.context.close();
    this.stream = null; this.node = null; this.context = null; this.started = 0;
    return wavBlob(this.chunks, this.rate);
  }
}

function wavBlob(chunks, rate) {
  const n = chunks.reduce((sum, c) => sum + c.length, 0);
  const view = new DataView(new ArrayBuffer(44 + 2 * n));
  const text = (at, s) => [...s].forEach((ch, i) => view.setUint8(at + i, ch.charCodeAt(0)));
  text(0, "RIFF"); view.setUint32(4, 36 + 2 * n, true); text(8, "WAVE");
  text(12, "fmt "); view.setUint32(16, 16, true); view.setUint16(20, 1, true); view.setUint16(22, 1, true);
  view.setUint32(24, rate, true); view.setUint32(28, 2 * rate, true); view.setUint16(32, 2, true); view.setUint16(34, 16, true);
  text(36, "data"); view.setUint32(40, 2 * n, true);
  let at = 44;
  for (const c of chunks) {
    for (let i = 0; i < c.length; i++, at += 2) view.setInt16(at, Math.max(-1, Math.min(1, c[i])) * 0x7fff, true);
  }
  return new Blob([view], { type: "audio/wav" });
}
