// Plots on 2D canvases: line plots with axes and ticks, the threshold line
// and a marked time (tau), and a histogram. No state of their own.
"use strict";

const Plots = (() => {
  const margin = { left: 58, right: 12, top: 10, bottom: 30 };

  // 1-2-5 tick spacing giving about `count` ticks over [lo, hi].
  function ticks(lo, hi, count) {
    const span = hi - lo;
    if (!(span > 0)) return [lo];
    const raw = span / count;
    const base = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 5, 10].map((m) => m * base).find((s) => s >= raw);
    const out = [];
    for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) out.push(v);
    return out;
  }

  function label(v) {
    if (v === 0) return "0";
    const a = Math.abs(v);
    return a >= 1e4 || a < 1e-3 ? v.toExponential(1) : String(Number(v.toPrecision(4)));
  }

  function frame(ctx, w, h, xr, yr, xlabel) {
    ctx.clearRect(0, 0, w, h);
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, w, h);
    const pw = w - margin.left - margin.right, ph = h - margin.top - margin.bottom;
    const X = (x) => margin.left + ((x - xr[0]) / (xr[1] - xr[0])) * pw;
    const Y = (y) => margin.top + ph - ((y - yr[0]) / (yr[1] - yr[0])) * ph;
    ctx.strokeStyle = "#ddd";
    ctx.fillStyle = "#444";
    ctx.font = "11px DejaVu Sans, sans-serif";
    ctx.lineWidth = 1;
    ctx.textAlign = "center";
    for (const x of ticks(xr[0], xr[1], 5)) {
      ctx.beginPath(); ctx.moveTo(X(x), margin.top); ctx.lineTo(X(x), margin.top + ph); ctx.stroke();
      ctx.fillText(label(x), X(x), h - margin.bottom + 14);
    }
    ctx.textAlign = "right";
    for (const y of ticks(yr[0], yr[1], 4)) {
      ctx.beginPath(); ctx.moveTo(margin.left, Y(y)); ctx.lineTo(margin.left + pw, Y(y)); ctx.stroke();
      ctx.fillText(label(y), margin.left - 4, Y(y) + 4);
    }
    ctx.strokeStyle = "#888";
    ctx.strokeRect(margin.left, margin.top, pw, ph);
    ctx.textAlign = "center";
    ctx.fillText(xlabel, margin.left + pw / 2, h - 3);
    return { X, Y, pw, ph };
  }

  // series: [{ xs, ys, color, name }]; options: { xlabel, ymin, ymax, hline, vline, vlabel }
  function line(canvas, series, options) {
    const ctx = canvas.getContext("2d");
    const w = canvas.width, h = canvas.height;
    let xmax = 0, ymin = options.ymin ?? Infinity, ymax = options.ymax ?? -Infinity;
    for (const s of series) {
      if (s.xs.length) xmax = Math.max(xmax, s.xs[s.xs.length - 1]);
      if (options.ymin === undefined || options.ymax === undefined)
        for (const y of s.ys) if (Number.isFinite(y)) { ymin = Math.min(ymin, y); ymax = Math.max(ymax, y); }
    }
    if (!(xmax > 0)) xmax = 1;
    if (!Number.isFinite(ymin)) { ymin = 0; ymax = 1; }
    if (!(ymax > ymin)) ymax = ymin + (Math.abs(ymin) || 1);
    const pad = options.ymax === undefined ? 0.05 * (ymax - ymin) : 0;
    const { X, Y } = frame(ctx, w, h, [0, xmax], [ymin - (options.ymin === undefined ? pad : 0), ymax + pad],
                           options.xlabel);
    ctx.save();
    ctx.beginPath();
    ctx.rect(margin.left, margin.top, w - margin.left - margin.right, h - margin.top - margin.bottom);
    ctx.clip();
    if (options.hline !== undefined) {
      ctx.strokeStyle = "#777"; ctx.setLineDash([5, 4]);
      ctx.beginPath(); ctx.moveTo(X(0), Y(options.hline)); ctx.lineTo(X(xmax), Y(options.hline)); ctx.stroke();
      ctx.setLineDash([]);
    }
    for (const s of series) {
      ctx.strokeStyle = s.color; ctx.lineWidth = 2;
      ctx.beginPath();
      let pen = false;
      for (let i = 0; i < s.xs.length; ++i) {
        if (!Number.isFinite(s.ys[i])) { pen = false; continue; }
        if (pen) ctx.lineTo(X(s.xs[i]), Y(s.ys[i])); else ctx.moveTo(X(s.xs[i]), Y(s.ys[i]));
        pen = true;
      }
      ctx.stroke();
    }
    if (Number.isFinite(options.vline)) {
      ctx.strokeStyle = "#d62728"; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.moveTo(X(options.vline), margin.top); ctx.lineTo(X(options.vline), h - margin.bottom); ctx.stroke();
      ctx.fillStyle = "#d62728"; ctx.textAlign = "left"; ctx.font = "bold 12px DejaVu Sans, sans-serif";
      ctx.fillText(options.vlabel, X(options.vline) + 4, margin.top + 14);
    }
    ctx.restore();
    let ly = margin.top + 14;
    ctx.textAlign = "right"; ctx.font = "11px DejaVu Sans, sans-serif";
    for (const s of series) {
      if (!s.name) continue;
      ctx.fillStyle = s.color;
      ctx.fillText(s.name, w - margin.right - 4, ly);
      ly += 14;
    }
  }

  function histogram(canvas, values, bins, xlabel) {
    const ctx = canvas.getContext("2d");
    let hi = 0;
    for (const v of values) hi = Math.max(hi, v);
    if (!(hi > 0)) hi = 1;
    const counts = new Array(bins).fill(0);
    for (const v of values) counts[Math.min(bins - 1, Math.floor((v / hi) * bins))]++;
    const top = Math.max(1, ...counts);
    const { X, Y } = frame(ctx, canvas.width, canvas.height, [0, hi], [0, top], xlabel);
    ctx.fillStyle = "#4c72b0";
    for (let b = 0; b < bins; ++b) {
      const x0 = X((b / bins) * hi), x1 = X(((b + 1) / bins) * hi);
      ctx.fillRect(x0 + 0.5, Y(counts[b]), x1 - x0 - 1, Y(0) - Y(counts[b]));
    }
  }

  return { line, histogram };
})();
