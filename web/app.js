// The page: scene picker, sliders, play/pause/step/reset, the particles
// (WebGL2 on a GPU, else drawn pixel by pixel into a 2D canvas), live plots and "download this scene".
// The physics is core/ in WebAssembly (particlebox.js, web/pb_web.cpp); every
// slider goes through the scene parser as `--set key=value` would.
"use strict";

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const state = {
  lab: null, playing: params.get("paused") !== "1", speed: 1,
  history: { t: [], ubar: [], ke: [], pe: [] },
  speedScale: 0, msPerStep: 0.05, lastFrame: 0, plotted: 0,
  window: { since: 0, sim: 0, frames: 0 },  // the last second: wall ms, simulated s, frames
  stats: { fps: 0, rate: 0, frames: 0 },
};
window.pb = state;  // for the tests (tests/web)

function message(text) { $("message").textContent = text || ""; }

// ---- drawing the particles -------------------------------------------------

const view = (() => {
  let canvas = $("box");
  // WebGL2 on a GPU. On a software GL (SwiftShader, llvmpipe: a machine
  // without a GPU, a headless browser) presenting a WebGL canvas each frame
  // costs far more than the drawing, so there the page rasterises the disks
  // itself into one ImageData (measured in headless chromium: 26 fps against
  // 9.5 with WebGL2, 2000 particles); canvas2d=1 asks for that path anywhere.
  let gl = params.get("canvas2d") === "1" ? null : canvas.getContext("webgl2", { antialias: false });
  let software = false;
  if (gl) {
    const info = gl.getExtension("WEBGL_debug_renderer_info");
    const renderer = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
    software = /swiftshader|llvmpipe|softpipe|software/i.test(renderer) && params.get("webgl") !== "1";
  }
  if (software) {
    // a canvas keeps the kind of its first context: draw on a fresh one
    const fresh = canvas.cloneNode(false);
    canvas.replaceWith(fresh);
    canvas = fresh;
    gl = null;
  }
  const overlay = document.createElement("canvas");
  overlay.width = canvas.width; overlay.height = canvas.height;
  overlay.style.cssText = "position:absolute;left:0;top:0;width:100%;height:100%;pointer-events:none";
  canvas.parentElement.style.position = "relative";
  canvas.parentElement.appendChild(overlay);
  const octx = overlay.getContext("2d");
  const ctx2d = gl ? null : canvas.getContext("2d");

  let program = null, buffer = null, vao = null, uniforms = {};
  if (gl) {
    const vs = `#version 300 es
      layout(location = 0) in vec2 corner;
      layout(location = 1) in vec4 particle;  // x, y, radius, speed
      uniform vec2 scale; uniform vec2 offset; uniform float vmax;
      out vec2 local; out float level;
      void main() {
        local = corner;
        level = clamp(particle.w / vmax, 0.0, 1.0);
        vec2 p = particle.xy + corner * particle.z;
        gl_Position = vec4(p * scale + offset, 0.0, 1.0);
      }`;
    const fs = `#version 300 es
      precision mediump float;
      in vec2 local; in float level; out vec4 colour;
      // viridis, a cubic through its ends and middle
      vec3 viridis(float t) {
        vec3 a = vec3(0.267, 0.005, 0.329), b = vec3(0.128, 0.567, 0.551), c = vec3(0.993, 0.906, 0.144);
        return t < 0.5 ? mix(a, b, t * 2.0) : mix(b, c, t * 2.0 - 1.0);
      }
      void main() {
        float r = length(local);
        if (r > 1.0) discard;
        vec3 c = viridis(level) * (r > 0.82 ? 0.75 : 1.0);
        colour = vec4(c, 1.0);
      }`;
    const compile = (type, src) => {
      const s = gl.createShader(type);
      gl.shaderSource(s, src); gl.compileShader(s);
      if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
      return s;
    };
    program = gl.createProgram();
    gl.attachShader(program, compile(gl.VERTEX_SHADER, vs));
    gl.attachShader(program, compile(gl.FRAGMENT_SHADER, fs));
    gl.linkProgram(program);
    for (const u of ["scale", "offset", "vmax"]) uniforms[u] = gl.getUniformLocation(program, u);
    vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    const quad = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, quad);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 1, -1, -1, 1, 1, 1]), gl.STATIC_DRAW);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 2, gl.FLOAT, false, 0, 0);
    buffer = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
    gl.enableVertexAttribArray(1);
    gl.vertexAttribPointer(1, 4, gl.FLOAT, false, 0, 0);
    gl.vertexAttribDivisor(1, 1);
  }

  // the shader's colour map as 32-bit pixels (little-endian ABGR), fill then rim
  const palette = new Uint32Array(512);
  for (let k = 0; k < 256; ++k) {
    const t = k / 255, a = [0.267, 0.005, 0.329], b = [0.128, 0.567, 0.551], c = [0.993, 0.906, 0.144];
    const rgb = t < 0.5 ? a.map((v, j) => v + (b[j] - v) * t * 2) : b.map((v, j) => v + (c[j] - v) * (t * 2 - 1));
    const pack = (f) => ((0xff << 24) | (Math.round(255 * rgb[2] * f) << 16) | (Math.round(255 * rgb[1] * f) << 8) |
                         Math.round(255 * rgb[0] * f)) >>> 0;
    palette[k] = pack(1.0);
    palette[256 + k] = pack(0.75);
  }
  let image = null, pixels = null;
  let outline = "";  // what the overlay shows: drawn again only when it changes

  let vmax = 0;
  function draw(lab, M) {
    const W = canvas.width, H = canvas.height, pad = 12;
    const bw = lab.boxWidth(), bh = lab.boxHeight();
    const s = Math.min((W - 2 * pad) / bw, (H - 2 * pad) / bh);  // px per m
    const x0 = (W - s * bw) / 2, y0 = (H - s * bh) / 2;           // box corner, px from the left and bottom
    const n = lab.count();
    const data = n ? new Float32Array(M.HEAPF32.buffer, lab.particlesPointer(), 4 * n) : new Float32Array(0);
    // colour scale: the fastest speed, smoothed so the colours do not flicker
    let top = 0;
    for (let i = 3; i < data.length; i += 4) top = Math.max(top, data[i]);
    vmax = vmax > 0 ? 0.95 * vmax + 0.05 * top : top;
    if (!(vmax > 0)) vmax = 1;
    if (gl) {
      gl.viewport(0, 0, W, H);
      gl.clearColor(1, 1, 1, 1);
      gl.clear(gl.COLOR_BUFFER_BIT);
      gl.useProgram(program);
      gl.uniform2f(uniforms.scale, (2 * s) / W, (2 * s) / H);
      gl.uniform2f(uniforms.offset, (2 * x0) / W - 1, (2 * y0) / H - 1);
      gl.uniform1f(uniforms.vmax, vmax);
      gl.bindVertexArray(vao);
      gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
      gl.bufferData(gl.ARRAY_BUFFER, data, gl.STREAM_DRAW);
      gl.drawArraysInstanced(gl.TRIANGLE_STRIP, 0, 4, n);
    } else {
      // the shader's disks, pixel by pixel: centres of pixels inside the
      // disk, the same colour map, the rim (r > 0.82) darker
      if (!image || image.width !== W || image.height !== H) {
        image = ctx2d.createImageData(W, H);
        pixels = new Uint32Array(image.data.buffer);
      }
      pixels.fill(0xffffffff);
      for (let i = 0; i < n; ++i) {
        const level = Math.min(255, Math.max(0, Math.round(255 * data[4 * i + 3] / vmax)));
        const fill = palette[level], rim = palette[256 + level];
        const cx = x0 + s * data[4 * i], cy = H - y0 - s * data[4 * i + 1], r = Math.max(0.5, s * data[4 * i + 2]);
        const rim2 = 0.82 * 0.82 * r * r;
        const ya = Math.max(0, Math.floor(cy - r)), yb = Math.min(H - 1, Math.ceil(cy + r));
        for (let y = ya; y <= yb; ++y) {
          const dy = y + 0.5 - cy, h = r * r - dy * dy;
          if (h < 0) continue;
          const w = Math.sqrt(h);
          const xa = Math.max(0, Math.ceil(cx - w - 0.5)), xb = Math.min(W - 1, Math.floor(cx + w - 0.5));
          for (let x = xa, row = y * W; x <= xb; ++x) {
            const dx = x + 0.5 - cx;
            pixels[row + x] = dx * dx + dy * dy > rim2 ? rim : fill;
          }
        }
      }
      ctx2d.putImageData(image, 0, 0);
    }
    // the box and the obstacles, on the overlay: a canvas redrawn costs a
    // frame's compositing, so only when they moved (a vibrated floor, a belt)
    const segs = lab.segmentsPointer(), count = lab.segmentCount();
    const seg = count ? new Float32Array(M.HEAPF32.buffer, segs, 5 * count) : new Float32Array(0);
    const key = `${W} ${H} ${s} ${x0} ${y0} ${bw} ${bh} ${seg.join(" ")}`;
    if (key === outline) return data;
    outline = key;
    octx.clearRect(0, 0, W, H);
    octx.strokeStyle = "#333"; octx.lineWidth = 2;
    octx.strokeRect(x0, H - y0 - s * bh, s * bw, s * bh);
    if (count) {
      octx.strokeStyle = "#666"; octx.lineCap = "round";
      for (let k = 0; k < count; ++k) {
        octx.lineWidth = Math.max(2, 2 * s * seg[5 * k + 4]);
        octx.beginPath();
        octx.moveTo(x0 + s * seg[5 * k], H - y0 - s * seg[5 * k + 1]);
        octx.lineTo(x0 + s * seg[5 * k + 2], H - y0 - s * seg[5 * k + 3]);
        octx.stroke();
      }
    }
    return data;
  }
  return { draw, webgl: !!gl, software };
})();
state.webgl = view.webgl;
state.software = view.software;  // a software GL: the page draws the disks itself

// ---- sliders ---------------------------------------------------------------

// slider position <-> scene value (as --set text)
const scales = {
  linear: { toValue: (p) => p, fromValue: (v) => v },
  log: { toValue: (p) => Math.pow(10, p), fromValue: (v) => Math.log10(v) },
  // fluid density: the left end is no fluid (0)
  log0: { toValue: (p, input) => (p <= Number(input.min) ? 0 : Math.pow(10, p)),
          fromValue: (v, input) => (v > 0 ? Math.log10(v) : Number(input.min)) },
};

function sliderText(input, value) {
  const key = input.dataset.key;
  if (key === "forces.gravity") return `${Number(value.toPrecision(4))} m/s²`;
  if (key === "fluid.density") return value === 0 ? "0 (no fluid)" : `${Number(value.toPrecision(3))} kg/m³`;
  if (key === "integrator.dt") return `${value.toExponential(2)} s`;
  if (key === "particles.count") return String(value);
  return value.toFixed(2);
}

function gravityVector() {
  const text = state.lab.value("forces.gravity");
  const g = JSON.parse(text);
  return g;
}

function sliderValue(input) {
  const p = Number(input.value);
  if (input.dataset.scale === "gravity") return p;
  return (scales[input.dataset.scale] || scales.linear).toValue(p, input);
}

function assignment(input, value) {
  const key = input.dataset.key;
  if (key === "forces.gravity") {
    const [gx, gy] = gravityVector();
    const norm = Math.hypot(gx, gy);
    const dir = norm > 0 ? [gx / norm, gy / norm] : [0, -1];
    return `${key}=[${dir[0] * value},${dir[1] * value}]`;
  }
  return `${key}=${value}`;
}

function syncSliders() {
  for (const input of document.querySelectorAll("#sliders input")) {
    const key = input.dataset.key;
    let value;
    if (key === "forces.gravity") {
      const [gx, gy] = gravityVector();
      value = Math.hypot(gx, gy);
      input.value = value;
    } else {
      value = Number(state.lab.value(key));
      input.value = (scales[input.dataset.scale] || scales.linear).fromValue(value, input);
    }
    $(input.id + "-out").textContent = sliderText(input, value);
  }
}

function applySlider(input) {
  const value = sliderValue(input);
  const error = state.lab.set(assignment(input, value));
  if (error) { message(error); syncSliders(); return; }
  message("");
  if (input.dataset.restart) { restart(false); return; }
  $(input.id + "-out").textContent = sliderText(input, value);
}

for (const input of document.querySelectorAll("#sliders input")) {
  // a restarting slider (N) acts when released, the others while they move
  input.addEventListener(input.dataset.restart ? "change" : "input", () => applySlider(input));
  if (input.dataset.restart)
    input.addEventListener("input", () => { $(input.id + "-out").textContent = sliderText(input, sliderValue(input)); });
}

// ---- the run ---------------------------------------------------------------

function clearHistory() {
  state.history = { t: [], ubar: [], ke: [], pe: [] };
}

function record() {
  const lab = state.lab, h = state.history;
  const t = lab.time();
  if (h.t.length && h.t[h.t.length - 1] === t) return;
  h.t.push(t); h.ubar.push(lab.ubar()); h.ke.push(lab.kineticEnergy()); h.pe.push(lab.potentialEnergy());
  if (h.t.length > 4000)  // keep every other point: the plots stay cheap on long runs
    for (const k of Object.keys(h)) h[k] = h[k].filter((_, i) => i % 2 === 0 || i === h[k].length - 1);
}

function restart(reload) {
  const lab = state.lab;
  const error = reload ? lab.load($("scene").value, (params.getAll("set") || []).join("\n")) : lab.reset();
  if (error) { message(error); return false; }
  clearHistory();
  record();
  syncSliders();
  $("description").textContent = lab.description();
  return true;
}

function setPlaying(on) {
  state.playing = on;
  $("play").textContent = on ? "pause" : "play";
  state.window = { since: performance.now(), sim: 0, frames: 0 };
}

function advance(wallSeconds) {
  const lab = state.lab;
  const dt = lab.dt();
  // stepping gets what drawing leaves of a 60 Hz frame (16.7 ms), at least 2 ms
  const ms = state.stats.ms || { draw: 0, plots: 0 };
  const budgetMs = Math.max(2, 14 - ms.draw - ms.plots);
  let want = Number.isFinite(state.speed) ? state.speed * wallSeconds : Infinity;
  let steps = Math.floor(want / dt + state.speedScale);
  if (Number.isFinite(want)) state.speedScale = want / dt + state.speedScale - steps;  // the fraction carries over
  const start = performance.now();
  let taken = 0;
  while (steps > 0) {
    const chunk = Math.max(1, Math.min(steps, Math.floor(2 / state.msPerStep)));  // about 2 ms at a time
    const t0 = performance.now();
    const done = lab.step(chunk);
    const ms = performance.now() - t0;
    if (done > 0) state.msPerStep = 0.8 * state.msPerStep + 0.2 * Math.max(1e-4, ms / done);
    taken += done; steps -= chunk;
    if (done < chunk) { setPlaying(false); message(`t_max = ${lab.tMax()} s reached: reset, or raise it in the scene`); break; }
    if (performance.now() - start > budgetMs) { state.speedScale = 0; break; }  // behind: drop what is left
  }
  return taken * dt;
}

// "slower than real time" below this many simulated seconds per second: 1,
// less what a second's count of frames can mismeasure (a frame in 60)
const kSlow = 0.97;

function formatTime(t) { return t < 10 ? t.toFixed(3) : t.toFixed(2); }

function drawPlots(data) {
  const lab = state.lab, h = state.history;
  const tau = lab.tau();
  Plots.line($("ubar-plot"), [{ xs: h.t, ys: h.ubar, color: "#1f77b4" }],
             { xlabel: "t (s)", ymin: 0, ymax: Math.max(1.05, ...h.ubar.filter(Number.isFinite)), hline: lab.threshold(), vline: tau,
               vlabel: Number.isFinite(tau) ? `τ = ${tau.toPrecision(4)} s` : "" });
  const series = [{ xs: h.t, ys: h.ke, color: "#2ca02c", name: "kinetic (J)" }];
  if (lab.hasGravity()) {
    series.push({ xs: h.t, ys: h.pe, color: "#9467bd", name: "potential" });
    series.push({ xs: h.t, ys: h.ke.map((k, i) => k + h.pe[i]), color: "#444", name: "total" });
  }
  Plots.line($("energy-plot"), series, { xlabel: "t (s)" });
  const speeds = [];
  for (let i = 3; i < data.length; i += 4) speeds.push(data[i]);
  Plots.histogram($("histogram"), speeds, 30, "speed (m/s)");
}

function frame(now) {
  const lab = state.lab;
  const wall = state.lastFrame ? Math.min(0.1, (now - state.lastFrame) / 1000) : 0;
  state.lastFrame = now;
  const t0 = performance.now();
  if (state.playing) state.window.sim += advance(wall);
  const t1 = performance.now();
  record();
  const data = view.draw(lab, Module);
  const t2 = performance.now();
  // the plots at 10 per second: enough for the eye, and a tenth of the cost
  if (now - state.plotted >= 100) { drawPlots(data); state.plotted = now; }
  const t3 = performance.now();
  // where a frame's time goes (ms, smoothed): for the benchmark in tests/web
  const ms = state.stats.ms || (state.stats.ms = { step: 0, draw: 0, plots: 0 });
  ms.step = 0.9 * ms.step + 0.1 * (t1 - t0);
  ms.draw = 0.9 * ms.draw + 0.1 * (t2 - t1);
  ms.plots = 0.9 * ms.plots + 0.1 * (t3 - t2);

  const w = state.window;
  w.frames++;
  state.stats.frames++;
  if (now - w.since >= 1000) {
    state.stats.fps = (1000 * w.frames) / (now - w.since);
    state.stats.rate = state.playing ? w.sim / ((now - w.since) / 1000) : NaN;
    state.window = { since: now, sim: 0, frames: 0 };
    $("fps").textContent = state.stats.fps.toFixed(0);
    const rate = state.stats.rate;
    $("rate").textContent = Number.isFinite(rate) ? `${rate.toPrecision(3)} simulated s per s` : "paused";
    $("slow").hidden = !(rate < kSlow);
    if (rate < kSlow) $("slow").textContent = `slower than real time (${rate.toPrecision(2)}×)`;
  }
  $("t").textContent = formatTime(lab.time());
  $("n").textContent = lab.count();
  const ubar = lab.ubar(), tau = lab.tau();
  $("ubar").textContent = Number.isFinite(ubar) ? ubar.toFixed(3) : "–";
  $("tau").textContent = Number.isFinite(tau) ? `${tau.toPrecision(4)} s` : "–";
  requestAnimationFrame(frame);
}

let Module = null;
createParticlebox().then((M) => {
  Module = M;
  state.lab = new M.Lab();
  const names = M.builtinSceneNames().split("\n").filter(Boolean);
  for (const name of names) $("scene").add(new Option(name, name));
  $("scene").value = names.includes(params.get("scene")) ? params.get("scene") : "friction";
  const speed = params.get("speed");
  if (speed) $("speed").value = speed;
  state.speed = Number($("speed").value);
  if (!restart(true)) { $("scene").value = "friction"; restart(true); }
  setPlaying(state.playing);

  $("scene").addEventListener("change", () => { params.delete("set"); restart(true); message(""); });
  $("play").addEventListener("click", () => setPlaying(!state.playing));
  $("step").addEventListener("click", () => { setPlaying(false); state.lab.step(1); });
  $("reset").addEventListener("click", () => { restart(false); message(""); });
  $("speed").addEventListener("change", () => { state.speed = Number($("speed").value); state.speedScale = 0; });
  $("download").addEventListener("click", () => {
    const blob = new Blob([state.lab.sceneToml()], { type: "application/toml" });
    const a = document.createElement("a");
    a.href = URL.createObjectURL(blob);
    a.download = `${state.lab.sceneName()}.toml`;
    a.click();
    URL.revokeObjectURL(a.href);
  });
  window.pbReady = true;
  requestAnimationFrame(frame);
});
