// SwingKnee explorer: the canvas line plots (axes, ticks, curves, legend),
// hand-drawn so the page needs no library. Loaded before explore.js, which
// calls plot() and setupCanvas().

function niceTicks(lo, hi, n) {
  const span = hi - lo || 1;
  const raw = span / n;
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const r = raw / mag;
  const step = (r < 1.5 ? 1 : r < 3 ? 2 : r < 7 ? 5 : 10) * mag;
  const out = [];
  for (let v = Math.ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) {
    out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  }
  const digits = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  return { ticks: out, digits };
}

function setupCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const w = canvas.clientWidth || canvas.width;
  const aspect = Number(canvas.getAttribute("height")) / Number(canvas.getAttribute("width"));
  const h = Math.round(w * aspect);
  if (canvas.width !== Math.round(w * dpr)) {
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
  }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, w, h);
  ctx.fillStyle = "#fff";
  ctx.fillRect(0, 0, w, h);
  return { ctx, w, h };
}

function plot(canvas, o) {
  const { ctx, w, h } = setupCanvas(canvas);
  const m = { left: 64, right: 14, top: 40, bottom: 42 };
  const pw = w - m.left - m.right;
  const ph = h - m.top - m.bottom;
  let ylo = Infinity;
  let yhi = -Infinity;
  for (const s of o.series) {
    for (const v of s.y) {
      if (v !== null && Number.isFinite(v)) {
        ylo = Math.min(ylo, v);
        yhi = Math.max(yhi, v);
      }
    }
  }
  if (o.zero) {
    ylo = Math.min(ylo, 0);
    yhi = Math.max(yhi, 0);
  }
  if (!(yhi > ylo)) {
    ylo -= 1;
    yhi += 1;
  }
  const pad = 0.06 * (yhi - ylo);
  ylo -= pad;
  yhi += pad;
  const xmax = o.xmax;
  const X = (x) => m.left + (x / xmax) * pw;
  const Y = (y) => m.top + (1 - (y - ylo) / (yhi - ylo)) * ph;

  // grid and ticks
  ctx.font = "12px system-ui, 'DejaVu Sans', sans-serif";
  ctx.strokeStyle = "#e6e8eb";
  ctx.fillStyle = "#333";
  ctx.lineWidth = 1;
  const xt = niceTicks(0, xmax, 8);
  ctx.textAlign = "center";
  ctx.textBaseline = "top";
  for (const t of xt.ticks) {
    const x = X(t);
    ctx.beginPath();
    ctx.moveTo(x, m.top);
    ctx.lineTo(x, m.top + ph);
    ctx.stroke();
    ctx.fillText(t.toFixed(xt.digits), x, m.top + ph + 5);
  }
  const yt = niceTicks(ylo, yhi, 6);
  ctx.textAlign = "right";
  ctx.textBaseline = "middle";
  for (const t of yt.ticks) {
    const y = Y(t);
    ctx.strokeStyle = t === 0 ? "#9aa0a8" : "#e6e8eb";
    ctx.beginPath();
    ctx.moveTo(m.left, y);
    ctx.lineTo(m.left + pw, y);
    ctx.stroke();
    ctx.fillText(t.toFixed(yt.digits), m.left - 6, y);
  }
  ctx.strokeStyle = "#555";
  ctx.strokeRect(m.left, m.top, pw, ph);

  // axis labels and title
  ctx.fillStyle = "#111";
  ctx.textAlign = "center";
  ctx.textBaseline = "bottom";
  ctx.fillText(o.xlabel, m.left + pw / 2, h - 4);
  ctx.save();
  ctx.translate(14, m.top + ph / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textBaseline = "middle";
  ctx.fillText(o.ylabel, 0, 0);
  ctx.restore();
  ctx.font = "600 13px system-ui, 'DejaVu Sans', sans-serif";
  ctx.textAlign = "left";
  ctx.textBaseline = "top";
  ctx.fillText(o.title, m.left, 6);

  // vertical marks
  ctx.save();
  ctx.beginPath();
  ctx.rect(m.left, m.top, pw, ph);
  ctx.clip();
  for (const k of o.marks || []) {
    if (!(k.x >= 0 && k.x <= xmax)) continue;
    ctx.strokeStyle = k.color;
    ctx.setLineDash(k.dash);
    ctx.lineWidth = 1.2;
    ctx.beginPath();
    ctx.moveTo(X(k.x), m.top);
    ctx.lineTo(X(k.x), m.top + ph);
    ctx.stroke();
  }
  // series
  for (const s of o.series) {
    ctx.strokeStyle = s.color;
    ctx.lineWidth = s.width;
    ctx.setLineDash(s.dash);
    ctx.beginPath();
    let pen = false;
    for (let i = 0; i < s.x.length; i++) {
      const v = s.y[i];
      if (v === null || !Number.isFinite(v)) {
        pen = false;
        continue;
      }
      if (pen) ctx.lineTo(X(s.x[i]), Y(v));
      else ctx.moveTo(X(s.x[i]), Y(v));
      pen = true;
    }
    ctx.stroke();
  }
  ctx.restore();
  ctx.setLineDash([]);

  // legend (series and marks), in the top margin, right-aligned
  const entries = [...o.series.map((s) => ({ ...s, line: true })), ...(o.marks || []).map((k) => ({ ...k, width: 1.2 }))];
  ctx.font = "12px system-ui, 'DejaVu Sans', sans-serif";
  ctx.textBaseline = "middle";
  ctx.textAlign = "left";
  let x = m.left + pw;
  const y = m.top - 11;
  for (const e of entries.reverse()) {
    const tw = ctx.measureText(e.label).width;
    x -= tw;
    ctx.fillStyle = "#222";
    ctx.fillText(e.label, x, y);
    x -= 30;
    ctx.strokeStyle = e.color;
    ctx.lineWidth = e.width;
    ctx.setLineDash(e.dash);
    ctx.beginPath();
    ctx.moveTo(x, y);
    ctx.lineTo(x + 24, y);
    ctx.stroke();
    ctx.setLineDash([]);
    x -= 16;
  }
}
